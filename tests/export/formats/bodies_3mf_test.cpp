#include "shotpaint/export/formats/bodies_3mf.h"

#include <gtest/gtest.h>
#include <unistd.h>
#include <zip.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "export/export_test_support.h"
#include "shotpaint/geometry/errors.h"

namespace shotpaint {
namespace {

namespace fs = std::filesystem;

constexpr const char* kPrusaSlicer = "/usr/bin/prusa-slicer";

MeshBody body(const std::string& name, Material id, const std::string& material,
              std::array<std::uint8_t, 3> rgb, TriangleMesh mesh) {
  return MeshBody{name, MaterialInfo{id, material, rgb}, std::move(mesh)};
}

std::vector<MeshBody> two_bodies() {
  // The skin (material 3) first and the substrate (material 0) second, so that
  // the group's id order differs from the body order.
  return {body("TPE grip skin", 3, "TPE grip", {0x20, 0x60, 0xc0}, test::make_tetrahedron()),
          body("substrate", 0, "PP substrate", {0x80, 0x80, 0x80},
               test::make_box(Vec3(-1.5, 2.25, 1e3), Vec3(3.0, 1.0 / 3.0, 0.7)))};
}

// A 3MF package with the given entries, for the broken-file tests.
void write_zip(const fs::path& path,
               const std::vector<std::pair<std::string, std::string>>& entries) {
  int code = 0;
  zip_t* zip = zip_open(path.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &code);
  ASSERT_NE(zip, nullptr) << code;
  for (const auto& [name, data] : entries) {
    zip_source_t* source = zip_source_buffer(zip, data.data(), data.size(), 0);
    ASSERT_NE(source, nullptr);
    ASSERT_GE(zip_file_add(zip, name.c_str(), source, ZIP_FL_OVERWRITE), 0);
  }
  ASSERT_EQ(zip_close(zip), 0);
}

std::string read_entry(const fs::path& path, const std::string& name) {
  int code = 0;
  zip_t* zip = zip_open(path.c_str(), ZIP_RDONLY, &code);
  if (!zip) return "<no zip>";
  std::string data;
  if (zip_file_t* file = zip_fopen(zip, name.c_str(), 0)) {
    char buf[4096];
    zip_int64_t got = 0;
    while ((got = zip_fread(file, buf, sizeof buf)) > 0)
      data.append(buf, static_cast<std::size_t>(got));
    zip_fclose(file);
  } else {
    data = "<no entry>";
  }
  zip_discard(zip);
  return data;
}

// A core model with one tetrahedron object; `vertex`, `triangle` and `object`
// replace the third vertex, the second triangle and the object's attributes.
std::string tetra_model(
    const std::string& vertex = R"(<vertex x="0" y="1" z="0"/>)",
    const std::string& triangle = R"(<triangle v1="0" v2="1" v3="3"/>)",
    const std::string& object = R"(id="2" type="model" name="tet" pid="1" pindex="1")",
    const std::string& model_attributes = R"(unit="millimeter")",
    const std::string& item = R"(<item objectid="2"/>)") {
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<model " + model_attributes +
         " xmlns=\"http://schemas.microsoft.com/3dmanufacturing/core/2015/02\">\n"
         "<resources>\n<basematerials id=\"1\"><base name=\"A\" displaycolor=\"#102030\"/>"
         "<base name=\"B\" displaycolor=\"#A0b0C0FF\"/></basematerials>\n"
         "<object " +
         object +
         "><mesh><vertices>\n"
         "<vertex x=\"0\" y=\"0\" z=\"0\"/><vertex x=\"1\" y=\"0\" z=\"0\"/>\n" +
         vertex +
         "\n<vertex x=\"0\" y=\"0\" z=\"1\"/></vertices><triangles>\n"
         "<triangle v1=\"0\" v2=\"2\" v3=\"1\"/>" +
         triangle +
         "<triangle v1=\"1\" v2=\"2\" v3=\"3\"/><triangle v1=\"2\" v2=\"0\" v3=\"3\"/>\n"
         "</triangles></mesh></object>\n</resources>\n<build>" +
         item + "</build>\n</model>\n";
}

fs::path package_with_model(const std::string& name, const std::string& model) {
  const fs::path path = test::fresh_folder("bodies_3mf_" + name) / "in.3mf";
  write_zip(path, {{"3D/3dmodel.model", model}});
  return path;
}

// Runs the reader expecting a ParseError; returns it for the caller's checks.
ParseError expect_parse_error(const fs::path& path) {
  try {
    read_bodies_3mf(path);
  } catch (const ParseError& e) {
    EXPECT_EQ(e.file(), path.string());
    return e;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected ParseError, got: " << e.what();
    return ParseError(path.string(), "", "");
  }
  ADD_FAILURE() << "expected ParseError, read " << path << " fine";
  return ParseError(path.string(), "", "");
}

void expect_refused(const std::vector<MeshBody>& bodies, const std::string& needle,
                    const std::string& name) {
  const fs::path folder = test::fresh_folder("bodies_3mf_" + name);
  try {
    write_bodies_3mf(folder / "out.3mf", bodies);
    ADD_FAILURE() << "expected InvalidInputError (" << needle << ")";
  } catch (const InvalidInputError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
  EXPECT_EQ(test::entry_count(folder), 0u) << "nothing may be written";
}

TEST(Bodies3mf, RoundTripKeepsNamesMaterialsAndExactPositions) {
  const fs::path path = test::fresh_folder("bodies_3mf_round_trip") / "bodies.3mf";
  const std::vector<MeshBody> bodies = two_bodies();
  write_bodies_3mf(path, bodies);
  const std::vector<MeshBody> back = read_bodies_3mf(path);
  ASSERT_EQ(back.size(), bodies.size());
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    SCOPED_TRACE(bodies[i].name);
    EXPECT_EQ(back[i].name, bodies[i].name);
    EXPECT_EQ(back[i].material.name, bodies[i].material.name);
    EXPECT_EQ(back[i].material.rgb, bodies[i].material.rgb);
    ASSERT_EQ(back[i].mesh.positions.size(), bodies[i].mesh.positions.size());
    for (std::size_t v = 0; v < bodies[i].mesh.positions.size(); ++v) {
      for (int k = 0; k < 3; ++k)
        EXPECT_EQ(back[i].mesh.positions[v][k], bodies[i].mesh.positions[v][k]);
    }
    EXPECT_EQ(back[i].mesh.triangles, bodies[i].mesh.triangles);
  }
  // Group in id order (0 then 3), read back as index + 1.
  EXPECT_EQ(back[1].material.id, 1);
  EXPECT_EQ(back[0].material.id, 2);
}

TEST(Bodies3mf, PackageHasCorePartsOneGroupAndOneObjectPerBody) {
  const fs::path path = test::fresh_folder("bodies_3mf_package") / "bodies.3mf";
  std::vector<MeshBody> bodies = two_bodies();
  // A third body sharing the skin's material adds no base material.
  bodies.push_back(body("second skin", 3, "TPE grip", {0x20, 0x60, 0xc0},
                        test::make_box(Vec3(5, 5, 5), Vec3(1, 2, 3))));
  write_bodies_3mf(path, bodies);
  EXPECT_NE(read_entry(path, "[Content_Types].xml").find("3dmanufacturing-3dmodel+xml"),
            std::string::npos);
  EXPECT_NE(read_entry(path, "_rels/.rels").find("Target=\"/3D/3dmodel.model\""),
            std::string::npos);
  const std::string model = read_entry(path, "3D/3dmodel.model");
  EXPECT_NE(model.find("unit=\"millimeter\""), std::string::npos);
  EXPECT_NE(model.find("<base name=\"PP substrate\" displaycolor=\"#808080\""), std::string::npos)
      << model.substr(0, 800);
  EXPECT_NE(model.find("<base name=\"TPE grip\" displaycolor=\"#2060C0\""), std::string::npos);
  std::size_t bases = 0, objects = 0;
  for (std::size_t at = 0; (at = model.find("<base ", at)) != std::string::npos; ++at) ++bases;
  for (std::size_t at = 0; (at = model.find("<object ", at)) != std::string::npos; ++at) ++objects;
  EXPECT_EQ(bases, 2u);
  EXPECT_EQ(objects, 3u);
  EXPECT_NE(model.find("name=\"second skin\" pid=\"1\" pindex=\"1\""), std::string::npos);
  EXPECT_LT(model.find("</resources>"), model.find("<build>"));

  const std::vector<MeshBody> back = read_bodies_3mf(path);
  ASSERT_EQ(back.size(), 3u);
  EXPECT_EQ(back[2].material.id, back[0].material.id);
  EXPECT_EQ(back[2].mesh.triangles.size(), 12u);
}

TEST(Bodies3mf, RefusesBodiesThatAreNotClosedOutwardSolids) {
  const MeshBody good = two_bodies()[1];
  expect_refused({}, "no bodies", "empty_list");

  MeshBody empty = good;
  empty.name = "empty one";
  empty.mesh.triangles.clear();
  expect_refused({good, empty}, "body 1 \"empty one\" has no triangles", "empty_body");

  MeshBody open = good;
  open.name = "open box";
  open.mesh.triangles.pop_back();
  expect_refused({open}, "\"open box\": edge", "open");

  // Every triangle with its own three vertices: the corners overlap but the
  // surface is not welded, so no edge has an opposite.
  MeshBody soup = good;
  soup.name = "soup";
  soup.mesh.positions.clear();
  for (Tri& t : soup.mesh.triangles) {
    for (std::uint32_t& v : t) {
      soup.mesh.positions.push_back(good.mesh.positions[v]);
      v = static_cast<std::uint32_t>(soup.mesh.positions.size() - 1);
    }
  }
  expect_refused({good, soup}, "\"soup\": edge 0->1 has no opposite triangle", "soup");

  MeshBody inside_out = good;
  inside_out.name = "inside out";
  for (Tri& t : inside_out.mesh.triangles) std::swap(t[1], t[2]);
  expect_refused({inside_out}, "\"inside out\": signed volume -0.7", "inside_out");

  MeshBody one_flipped = good;
  one_flipped.name = "one flipped";
  std::swap(one_flipped.mesh.triangles[3][1], one_flipped.mesh.triangles[3][2]);
  expect_refused({one_flipped}, "used twice in the same direction", "one_flipped");

  MeshBody nan = good;
  nan.name = "nan";
  nan.mesh.positions[4].y() = std::numeric_limits<double>::quiet_NaN();
  expect_refused({nan}, "\"nan\": vertex 4 is not finite", "nan");

  MeshBody bad_index = good;
  bad_index.name = "bad index";
  bad_index.mesh.triangles[5][2] = 8;
  expect_refused({bad_index}, "triangle 5 refers to vertex 8 of 8", "bad_index");

  MeshBody degenerate = good;
  degenerate.name = "degenerate";
  degenerate.mesh.triangles[0][1] = degenerate.mesh.triangles[0][0];
  expect_refused({degenerate}, "triangle 0 uses vertex 0 twice", "degenerate");

  MeshBody other = good;
  other.name = "other";
  other.material.name = "PP natural";  // same id 0, another name
  expect_refused({good, other}, "give material 0 different names or colours", "material_clash");
}

TEST(Bodies3mf, FailedWriteLeavesTheOldFileAlone) {
  const fs::path folder = test::fresh_folder("bodies_3mf_keep_old");
  const fs::path path = folder / "bodies.3mf";
  write_bodies_3mf(path, two_bodies());
  const std::string before = test::read_text(path);
  std::vector<MeshBody> broken = two_bodies();
  broken[0].mesh.triangles.pop_back();
  EXPECT_THROW(write_bodies_3mf(path, broken), InvalidInputError);
  EXPECT_EQ(test::read_text(path), before);
  EXPECT_EQ(test::entry_count(folder), 1u);
  EXPECT_THROW(write_bodies_3mf(folder / "no" / "such" / "x.3mf", two_bodies()), IoError);
}

TEST(Bodies3mf, ReadsTransformsUnitsAndRelationshipTarget) {
  // A package whose model part lives elsewhere (named by _rels/.rels), in
  // centimetres, with an item transform that scales x by 2 and shifts by (1,2,3).
  const fs::path path = test::fresh_folder("bodies_3mf_transform") / "in.3mf";
  const std::string rels =
      "<?xml version=\"1.0\"?><Relationships "
      "xmlns=\"http://schemas.openxmlformats.org/package/2006/relationships\"><Relationship "
      "Target=\"/3D/other.model\" Id=\"r\" "
      "Type=\"http://schemas.microsoft.com/3dmanufacturing/2013/01/3dmodel\"/></Relationships>";
  write_zip(path,
            {{"_rels/.rels", rels},
             {"3D/other.model",
              tetra_model(R"(<vertex x="0" y="1" z="0"/>)", R"(<triangle v1="0" v2="1" v3="3"/>)",
                          R"(id="2" type="model" name="tet")", R"(unit="centimeter")",
                          R"(<item objectid="2" transform="2 0 0 0 1 0 0 0 1 1 2 3"/>)")}});
  const std::vector<MeshBody> back = read_bodies_3mf(path);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].name, "tet");
  EXPECT_EQ(back[0].material.id, 0);  // no pid: the base material
  EXPECT_EQ(back[0].material.name, "");
  ASSERT_EQ(back[0].mesh.positions.size(), 4u);
  EXPECT_EQ(back[0].mesh.positions[1], Vec3(30, 20, 30));  // (1,0,0) -> (2+1, 2, 3) cm
  EXPECT_EQ(back[0].mesh.positions[3], Vec3(10, 20, 40));
}

TEST(Bodies3mf, ReadsColorWithAlphaAndPindex) {
  const std::vector<MeshBody> back = read_bodies_3mf(package_with_model("alpha", tetra_model()));
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].material.id, 2);
  EXPECT_EQ(back[0].material.name, "B");
  EXPECT_EQ(back[0].material.rgb, (std::array<std::uint8_t, 3>{0xA0, 0xB0, 0xC0}));
  EXPECT_EQ(back[0].mesh.triangles.size(), 4u);
}

TEST(Bodies3mf, BrokenFilesGiveTypedErrorsNamingThePlace) {
  const fs::path folder = test::fresh_folder("bodies_3mf_broken");
  EXPECT_THROW(read_bodies_3mf(folder / "missing.3mf"), IoError);

  const fs::path text = folder / "text.3mf";
  std::ofstream(text) << "solid not a zip\n";
  EXPECT_EQ(expect_parse_error(text).where(), "byte 0");

  const fs::path no_model = folder / "no_model.3mf";
  write_zip(no_model, {{"[Content_Types].xml", "<Types/>"}});
  const ParseError missing_part = expect_parse_error(no_model);
  EXPECT_EQ(missing_part.where(), "3D/3dmodel.model");
  EXPECT_NE(std::string(missing_part.what()).find("no 3D model part"), std::string::npos);

  const std::string good = tetra_model();
  const std::string truncated = good.substr(0, good.find("<build>"));
  const ParseError malformed = expect_parse_error(package_with_model("malformed", truncated));
  EXPECT_NE(malformed.where().find("3D/3dmodel.model line "), std::string::npos)
      << malformed.what();
  EXPECT_NE(std::string(malformed.what()).find("malformed XML"), std::string::npos);

  const ParseError index = expect_parse_error(package_with_model(
      "index",
      tetra_model(R"(<vertex x="0" y="1" z="0"/>)", R"(<triangle v1="0" v2="7" v3="3"/>)")));
  EXPECT_EQ(index.where(), "3D/3dmodel.model, object 2, triangle 1");
  EXPECT_NE(std::string(index.what()).find("v2 = 7 is out of range (the object has 4 vertices)"),
            std::string::npos)
      << index.what();

  const ParseError coordinate = expect_parse_error(
      package_with_model("coordinate", tetra_model(R"(<vertex x="0" y="one" z="0"/>)")));
  EXPECT_EQ(coordinate.where(), "3D/3dmodel.model, object 2, vertex 2");
  EXPECT_NE(std::string(coordinate.what()).find("coordinate y = \"one\""), std::string::npos);

  const ParseError pindex = expect_parse_error(package_with_model(
      "pindex", tetra_model(R"(<vertex x="0" y="1" z="0"/>)", R"(<triangle v1="0" v2="1" v3="3"/>)",
                            R"(id="2" type="model" name="tet" pid="1" pindex="2")")));
  EXPECT_EQ(pindex.where(), "3D/3dmodel.model, object 2");
  EXPECT_NE(
      std::string(pindex.what()).find("pindex 2 is out of range (basematerials 1 has 2 entries)"),
      std::string::npos)
      << pindex.what();

  const ParseError no_object = expect_parse_error(package_with_model(
      "no_object",
      tetra_model(R"(<vertex x="0" y="1" z="0"/>)", R"(<triangle v1="0" v2="1" v3="3"/>)",
                  R"(id="2" type="model")", R"(unit="millimeter")", R"(<item objectid="9"/>)")));
  EXPECT_EQ(no_object.where(), "3D/3dmodel.model, build item 0");

  const ParseError unit = expect_parse_error(package_with_model(
      "unit", tetra_model(R"(<vertex x="0" y="1" z="0"/>)", R"(<triangle v1="0" v2="1" v3="3"/>)",
                          R"(id="2" type="model")", R"(unit="furlong")")));
  EXPECT_NE(std::string(unit.what()).find("unknown unit \"furlong\""), std::string::npos);

  std::string bad_color = good;
  bad_color.replace(bad_color.find("#A0b0C0FF"), 9, "blue");
  const ParseError color = expect_parse_error(package_with_model("colour", bad_color));
  EXPECT_EQ(color.where(), "3D/3dmodel.model, basematerials 1 base 1");

  std::string no_build = good;
  no_build.replace(no_build.find("<item objectid=\"2\"/>"), 20, "");
  EXPECT_NE(std::string(expect_parse_error(package_with_model("no_build", no_build)).what())
                .find("no <build> items"),
            std::string::npos);
}

// Runs the real slicer headless (its command-line actions open no window, so
// no display is needed) with its output in `log`; returns the exit status.
int run_prusa_slicer(const std::string& arguments, const fs::path& log) {
  const std::string command = std::string("env -u DISPLAY -u WAYLAND_DISPLAY ") + kPrusaSlicer +
                              " " + arguments + " > '" + log.string() + "' 2>&1";
  return std::system(command.c_str());
}

std::size_t count_of(const std::string& text, const std::string& needle) {
  std::size_t n = 0;
  for (std::size_t at = 0; (at = text.find(needle, at)) != std::string::npos; at += needle.size())
    ++n;
  return n;
}

// The real slicer must load and slice what we write: two boxes side by side,
// each its own object, where we put them.
TEST(Bodies3mf, PrusaSlicerLoadsAndSlicesTwoBodies) {
  if (::access(kPrusaSlicer, X_OK) != 0) GTEST_SKIP() << kPrusaSlicer << " is not installed";
  const fs::path folder = test::fresh_folder("bodies_3mf_prusaslicer");
  const fs::path model = folder / "two_boxes.3mf";
  const fs::path gcode = folder / "two_boxes.gcode";
  const fs::path log = folder / "prusa-slicer.log";
  write_bodies_3mf(model, {body("left box", 0, "PP substrate", {0x80, 0x80, 0x80},
                                test::make_box(Vec3(90, 95, 0), Vec3(10, 10, 5))),
                           body("right box", 1, "TPE grip", {0xd6, 0x27, 0x28},
                                test::make_box(Vec3(110, 95, 0), Vec3(10, 10, 5)))});

  ASSERT_EQ(run_prusa_slicer("--info '" + model.string() + "'", log), 0) << test::read_text(log);
  const std::string info = test::read_text(log);
  EXPECT_EQ(count_of(info, "number_of_facets = 12"), 2u) << info;
  EXPECT_EQ(count_of(info, "manifold = yes"), 2u) << info;
  EXPECT_NE(info.find("min_x = 90.000000"), std::string::npos) << info;
  EXPECT_NE(info.find("min_x = 110.000000"), std::string::npos) << info;

  ASSERT_EQ(run_prusa_slicer("--gcode-label-objects --export-gcode --output '" + gcode.string() +
                                 "' '" + model.string() + "'",
                             log),
            0)
      << test::read_text(log);
  const std::string text = test::read_text(gcode);
  ASSERT_GT(text.size(), 1000u) << test::read_text(log);
  // With labels on, PrusaSlicer marks each object's extrusions with its name.
  EXPECT_GT(count_of(text, "; printing object left box"), 0u);
  EXPECT_GT(count_of(text, "; printing object right box"), 0u);
}

}  // namespace
}  // namespace shotpaint
