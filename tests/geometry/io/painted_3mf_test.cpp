#include "shotpaint/geometry/io/painted_3mf.h"

#include <gtest/gtest.h>
#include <zip.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>

#include "geometry/test_meshes.h"
#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/io/colored_ply.h"
#include "shotpaint/geometry/paint/leaf_mesh.h"

namespace shotpaint {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) { return fs::path(SHOTPAINT_TEST_TMP) / name; }

// Two cubes with awkward coordinates (not short decimals). The first is
// refined here and there with propagation and painted with several materials;
// of the second only triangle 14 is painted, with the last material that has
// a PrusaSlicer state (14, state 15).
SubdivisionForest painted_cube() {
  SubdivisionForest forest(
      test::concatenate(test::make_cube(Vec3(0.1, -2.0 / 3.0, 1e-3), 10.0 / 3.0),
                        test::make_cube(Vec3(7.0, 1.0 / 7.0, 0.0), 2.2)));
  std::mt19937 rng(11);
  for (int round = 0; round < 30; ++round) {
    std::vector<NodeId> leaves;
    forest.for_each_leaf(static_cast<NodeId>(round % 2), [&](NodeId l) { leaves.push_back(l); });
    forest.refine_leaf(leaves[rng() % leaves.size()]);
  }
  for (NodeId root = 0; root < 6; ++root) {
    forest.for_each_leaf(
        root, [&](NodeId l) { forest.set_material(l, static_cast<Material>(rng() % 5)); });
  }
  forest.set_material(14, 14);
  return forest;
}

void expect_same_leaves(const SubdivisionForest& a, const SubdivisionForest& b) {
  const LeafMesh la = extract_leaf_mesh(a), lb = extract_leaf_mesh(b);
  ASSERT_EQ(la.mesh.triangles.size(), lb.mesh.triangles.size());
  EXPECT_EQ(la.mesh.triangles, lb.mesh.triangles);
  EXPECT_EQ(la.materials, lb.materials);
  ASSERT_EQ(la.mesh.positions.size(), lb.mesh.positions.size());
  for (std::size_t i = 0; i < la.mesh.positions.size(); ++i) {
    ASSERT_EQ(la.mesh.positions[i], lb.mesh.positions[i]) << "vertex " << i;
  }
}

// A ZIP with the given entries, written with libzip directly.
void write_zip(const fs::path& path,
               const std::vector<std::pair<std::string, std::string>>& entries) {
  int code = 0;
  zip_t* zip = zip_open(path.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &code);
  ASSERT_NE(zip, nullptr);
  for (const auto& [name, data] : entries) {
    zip_source_t* src = zip_source_buffer(zip, data.data(), data.size(), 0);
    ASSERT_GE(zip_file_add(zip, name.c_str(), src, ZIP_FL_OVERWRITE), 0);
  }
  ASSERT_EQ(zip_close(zip), 0);
}

std::string read_entry(const fs::path& path, const std::string& name) {
  int code = 0;
  zip_t* zip = zip_open(path.c_str(), ZIP_RDONLY, &code);
  if (!zip) return "<no zip>";
  zip_file_t* f = zip_fopen(zip, name.c_str(), 0);
  std::string out;
  if (f) {
    char buf[4096];
    zip_int64_t n;
    while ((n = zip_fread(f, buf, sizeof buf)) > 0) out.append(buf, static_cast<std::size_t>(n));
    zip_fclose(f);
  } else {
    out = "<no entry>";
  }
  zip_discard(zip);
  return out;
}

const std::string kContentTypes =
    "<?xml version=\"1.0\"?><Types "
    "xmlns=\"http://schemas.openxmlformats.org/package/2006/content-types\">"
    "<Default Extension=\"model\" "
    "ContentType=\"application/vnd.ms-package.3dmanufacturing-3dmodel+xml\"/>"
    "</Types>";

// A 3MF package holding `model` as its default model part.
fs::path package(const std::string& name, const std::string& model) {
  const fs::path p = scratch(name);
  write_zip(p, {{"[Content_Types].xml", kContentTypes}, {"3D/3dmodel.model", model}});
  return p;
}

std::string model_with(const std::string& resources, const std::string& build) {
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
         "<model unit=\"millimeter\" "
         "xmlns=\"http://schemas.microsoft.com/3dmanufacturing/core/2015/02\"\n"
         "       xmlns:slic3rpe=\"http://schemas.slic3r.org/3mf/2017/06\">\n"
         "<resources>\n" +
         resources + "</resources>\n<build>" + build + "</build>\n</model>\n";
}

// A right triangle in z = 0 plus a second one sharing its hypotenuse.
const std::string kSquareObject =
    "<object id=\"1\" type=\"model\"><mesh><vertices>"
    "<vertex x=\"0\" y=\"0\" z=\"0\"/><vertex x=\"4\" y=\"0\" z=\"0\"/>"
    "<vertex x=\"0\" y=\"4\" z=\"0\"/><vertex x=\"4\" y=\"4\" z=\"0\"/>"
    "</vertices><triangles>"
    "<triangle v1=\"0\" v2=\"1\" v3=\"2\" slic3rpe:mmu_segmentation=\"80C1C43\"/>"
    "<triangle v1=\"1\" v2=\"3\" v3=\"2\"/>"
    "</triangles></mesh></object>\n";

TEST(Painted3mf, RoundTripRebuildsTheSameLeavesAndMaterials) {
  const SubdivisionForest forest = painted_cube();
  MaterialTable table;
  table.set({2, "TPE grip", {0x20, 0x60, 0xc0}});
  table.set({15, "Last & <odd> \"name\"", {1, 2, 3}});
  const fs::path path = scratch("roundtrip.3mf");
  write_painted_3mf(path, forest, table);

  const Painted3mf read = read_painted_3mf(path);
  ASSERT_EQ(read.base.triangles.size(), forest.base_triangle_count());
  ASSERT_EQ(read.base.positions.size(), forest.base_vertex_count());
  for (VertexId v = 0; v < forest.base_vertex_count(); ++v) {
    EXPECT_EQ(read.base.positions[v], forest.position(v)) << "vertex " << v;  // bit-exact
  }
  ASSERT_EQ(read.trees.size(), forest.base_triangle_count());
  std::size_t without = 0, fifteen = 0;
  for (NodeId r = 0; r < forest.base_triangle_count(); ++r) {
    // Unsplit and unpainted triangles carry no attribute.
    EXPECT_EQ(read.trees[r].empty(), mmu_segmentation_of(forest, r).empty()) << "triangle " << r;
    without += r >= 12 && read.trees[r].empty();
    fifteen += read.trees[r].size() == 1 && read.trees[r][0].state == 15;
  }
  EXPECT_EQ(without, 11u);  // the second cube but triangle 14
  EXPECT_EQ(fifteen, 1u);
  EXPECT_EQ(read.trees[14].size(), 1u);
  EXPECT_EQ(read.materials.at(2).name, "TPE grip");
  EXPECT_EQ(read.materials.at(2).rgb, (std::array<std::uint8_t, 3>{0x20, 0x60, 0xc0}));
  EXPECT_EQ(read.materials.at(15).name, "Last & <odd> \"name\"");
  EXPECT_EQ(read.materials.at(15).rgb, (std::array<std::uint8_t, 3>{1, 2, 3}));

  SubdivisionForest rebuilt(read.base);
  EXPECT_EQ(apply_paint_trees(rebuilt, read.trees), 0u);
  expect_same_leaves(forest, rebuilt);
  EXPECT_EQ(read_3mf_mesh(path).triangles, read.base.triangles);
}

TEST(Painted3mf, WritesPrusaSlicerAttributesAndCoreMaterials) {
  SubdivisionForest forest(test::make_cube());
  ASSERT_TRUE(forest.refine_leaf(2));
  forest.set_material(forest.node(2).first_child, 3);
  forest.set_material(5, 1);
  const fs::path path = scratch("attributes.3mf");
  write_painted_3mf(path, forest, MaterialTable());
  const std::string model = read_entry(path, "3D/3dmodel.model");
  // PrusaSlicer's expat rejects a second XML declaration.
  EXPECT_EQ(model.rfind("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<model ", 0), 0u);
  EXPECT_EQ(model.find("<?xml", 1), std::string::npos);
  EXPECT_NE(model.find("xmlns:slic3rpe=\"http://schemas.slic3r.org/3mf/2017/06\""),
            std::string::npos);
  EXPECT_NE(model.find("<metadata name=\"slic3rpe:MmPaintingVersion\">1</metadata>"),
            std::string::npos);
  EXPECT_NE(model.find("slic3rpe:mmu_segmentation=\"" + mmu_segmentation_of(forest, 2) + "\""),
            std::string::npos);
  // Material 1 prints with extruder 2: state 2.
  EXPECT_NE(model.find("pid=\"1\" p1=\"1\" slic3rpe:mmu_segmentation=\"8\""), std::string::npos);
  std::size_t bases = 0;
  for (std::size_t at = model.find("<base "); at != std::string::npos;
       at = model.find("<base ", at + 1))
    ++bases;
  EXPECT_EQ(bases, 16u);
  EXPECT_NE(read_entry(path, "_rels/.rels").find("Target=\"/3D/3dmodel.model\""),
            std::string::npos);
  EXPECT_NE(read_entry(path, "[Content_Types].xml").find("Extension=\"model\""), std::string::npos);
}

TEST(Painted3mf, ForeignPrusaSlicerTreeIsReadAndResampled) {
  const fs::path path = package("foreign.3mf", model_with(kSquareObject, "<item objectid=\"1\"/>"));
  const Painted3mf read = read_painted_3mf(path);
  ASSERT_EQ(read.trees.size(), 2u);
  ASSERT_EQ(read.trees[0].size(), 5u);
  EXPECT_EQ(read.trees[0][0].split_sides, 3);
  EXPECT_TRUE(read.trees[1].empty());
  SubdivisionForest forest(read.base);
  EXPECT_EQ(apply_paint_trees(forest, read.trees), 1u);
  // States 2, 3, 4 at the corners are materials 1, 2, 3.
  EXPECT_EQ(forest.node(forest.locate_leaf(0, Vec3(0.5, 0.5, 0))).material, 1);
  EXPECT_EQ(forest.node(forest.locate_leaf(0, Vec3(3.2, 0.3, 0))).material, 2);
  EXPECT_EQ(forest.node(forest.locate_leaf(0, Vec3(0.3, 3.2, 0))).material, 3);
  EXPECT_EQ(forest.node(forest.locate_leaf(0, Vec3(1.4, 1.4, 0))).material, 0);
  EXPECT_EQ(forest.node(forest.locate_leaf(1, Vec3(3.5, 3.5, 0))).material, 0);
}

TEST(Painted3mf, BuildItemsComponentsAndTransformsAreApplied) {
  // Object 2 holds object 1 twice through components; the item rotates a
  // quarter turn about z (row vector times matrix: x' = -y, y' = x) and shifts.
  const std::string components =
      "<object id=\"2\" type=\"model\"><components>"
      "<component objectid=\"1\"/>"
      "<component objectid=\"1\" transform=\"1 0 0 0 1 0 0 0 1 0 0 5\"/>"
      "</components></object>\n";
  const fs::path path =
      package("components.3mf",
              model_with(kSquareObject + components,
                         "<item objectid=\"2\" transform=\"0 1 0 -1 0 0 0 0 1 10 20 30\"/>"
                         "<item objectid=\"1\" transform=\"+1 0 0 0 1 0 0 0 1 100 0 0\"/>"));
  const Painted3mf read = read_painted_3mf(path);
  ASSERT_EQ(read.base.positions.size(), 12u);
  ASSERT_EQ(read.base.triangles.size(), 6u);
  ASSERT_EQ(read.trees.size(), 6u);
  // Vertex 1 (4, 0, 0) of the first copy: rotated to (0, 4, 0), shifted.
  EXPECT_EQ(read.base.positions[1], Vec3(10, 24, 30));
  // Second copy is lifted by 5 before the item's transform.
  EXPECT_EQ(read.base.positions[4 + 2], Vec3(10 - 4, 20, 35));
  EXPECT_EQ(read.base.positions[8 + 3], Vec3(104, 4, 0));
  EXPECT_EQ(read.base.triangles[2], (Tri{4, 5, 6}));
  EXPECT_EQ(read.trees[2].size(), 5u);  // each copy keeps its painting
  EXPECT_EQ(read.trees[4].size(), 5u);
}

TEST(Painted3mf, UnitsAreConvertedToMillimetres) {
  std::string model = model_with(kSquareObject, "<item objectid=\"1\"/>");
  model.replace(model.find("millimeter"), 10, "inch");
  const TriangleMesh mesh = read_3mf_mesh(package("inch.3mf", model));
  EXPECT_EQ(mesh.positions[1], Vec3(4 * 25.4, 0, 0));
}

// The error a reader throws for `path`, as "kind: message".
std::string error_of(const fs::path& path) {
  try {
    read_painted_3mf(path);
  } catch (const ParseError& e) {
    return std::string("ParseError: ") + e.what();
  } catch (const IoError& e) {
    return std::string("IoError: ") + e.what();
  }
  return "no error";
}

void expect_parse_error(const fs::path& path, const std::vector<std::string>& words) {
  const std::string error = error_of(path);
  EXPECT_EQ(error.rfind("ParseError: " + path.string(), 0), 0u) << error;
  for (const std::string& w : words) EXPECT_NE(error.find(w), std::string::npos) << error;
}

TEST(Painted3mf, BrokenFilesGiveOneClearError) {
  EXPECT_EQ(error_of(scratch("does-not-exist.3mf")).rfind("IoError: ", 0), 0u);

  const fs::path text = scratch("not-a-zip.3mf");
  std::ofstream(text) << "solid cube\nendsolid\n";
  expect_parse_error(text, {"byte 0", "not a ZIP"});

  const fs::path no_model = scratch("no-model.3mf");
  write_zip(no_model, {{"[Content_Types].xml", kContentTypes}});
  expect_parse_error(no_model, {"3D/3dmodel.model", "no such 3D model part"});

  const std::string good = model_with(kSquareObject, "<item objectid=\"1\"/>");
  expect_parse_error(package("truncated.3mf", good.substr(0, good.size() / 2)),
                     {"3D/3dmodel.model line", "malformed XML"});

  std::string out_of_range = good;
  out_of_range.replace(out_of_range.find("v1=\"1\" v2=\"3\""), 13, "v1=\"1\" v2=\"4\"");
  expect_parse_error(package("range.3mf", out_of_range),
                     {"object 1, triangle 1", "v2 = 4 is out of range", "4 vertices"});

  std::string nan = good;
  nan.replace(nan.find("y=\"4\" z"), 7, "y=\"nan\" z");
  expect_parse_error(package("nan.3mf", nan), {"vertex 2", "not finite"});

  std::string bad_number = good;
  bad_number.replace(bad_number.find("x=\"4\""), 5, "x=\"4,5\"");
  expect_parse_error(package("comma.3mf", bad_number), {"vertex 1", "not a number"});

  expect_parse_error(
      package("empty.3mf",
              model_with("<object id=\"1\"><mesh><vertices/><triangles/></mesh></object>",
                         "<item objectid=\"1\"/>")),
      {"no triangles"});
  expect_parse_error(package("no-build.3mf", model_with(kSquareObject, "")), {"no <build> items"});
  expect_parse_error(package("bad-ref.3mf", model_with(kSquareObject, "<item objectid=\"7\"/>")),
                     {"no object with id 7"});

  std::string bad_paint = good;
  bad_paint.replace(bad_paint.find("80C1C43"), 7, "80c1C43");
  const fs::path paint_path = package("bad-paint.3mf", bad_paint);
  expect_parse_error(paint_path, {"triangle 0", "slic3rpe:mmu_segmentation", "upper-case"});
  EXPECT_EQ(read_3mf_mesh(paint_path).triangles.size(), 2u);  // geometry alone ignores paint
}

TEST(Painted3mf, FailedWriteLeavesNothingBehind) {
  const SubdivisionForest forest = painted_cube();
  EXPECT_THROW(write_painted_3mf(scratch("no-such-folder/x.3mf"), forest, MaterialTable()),
               IoError);
  SubdivisionForest beyond(test::make_cube());
  beyond.set_material(0, 20);
  const fs::path path = scratch("beyond.3mf");
  fs::remove(path);
  EXPECT_THROW(write_painted_3mf(path, beyond, MaterialTable()), InvalidInputError);
  beyond.set_material(0, 15);  // in the table, but no PrusaSlicer state
  EXPECT_THROW(write_painted_3mf(path, beyond, MaterialTable()), InvalidInputError);
  EXPECT_FALSE(fs::exists(path));
}

// Kept here with the other painted-model writer; mirrors colored_ply.cpp.
TEST(ColoredPly, HeaderCountsAndSizeMatchTheLeafMesh) {
  SubdivisionForest forest = painted_cube();
  forest.for_each_leaf(10, [&](NodeId l) { forest.set_material(l, 2); });
  const LeafMesh leaves = extract_leaf_mesh(forest);
  MaterialTable table;
  table.set({2, "Red", {200, 10, 20}});
  const fs::path path = scratch("painted.ply");
  write_colored_ply(path, leaves, table);

  std::ifstream in(path, std::ios::binary);
  std::string line, header;
  std::size_t vertices = 0, faces = 0;
  std::vector<std::string> properties;
  while (std::getline(in, line)) {
    header += line + "\n";
    std::istringstream words(line);
    std::string w, kind;
    words >> w;
    if (w == "element") {
      std::size_t n = 0;
      words >> kind >> n;
      (kind == "vertex" ? vertices : faces) = n;
    } else if (w == "property") {
      properties.push_back(line);
    } else if (w == "format") {
      EXPECT_EQ(line, "format binary_little_endian 1.0");
    }
    if (line == "end_header") break;
  }
  EXPECT_EQ(header.rfind("ply\n", 0), 0u);
  EXPECT_EQ(vertices, leaves.mesh.positions.size());
  EXPECT_EQ(faces, leaves.mesh.triangles.size());
  ASSERT_EQ(properties.size(), 8u);
  EXPECT_EQ(properties[3], "property list uchar int vertex_indices");
  EXPECT_EQ(properties[7], "property uchar material");
  EXPECT_EQ(fs::file_size(path), header.size() + 12 * vertices + 17 * faces);

  // Find the face of base triangle 10 and check its bytes.
  std::size_t face = 0;
  while (leaves.base_of[face] != 10) ++face;
  std::vector<char> body(12 * vertices + 17 * faces);
  in.read(body.data(), static_cast<std::streamsize>(body.size()));
  const char* f = body.data() + 12 * vertices + 17 * face;
  EXPECT_EQ(f[0], 3);
  std::uint32_t v0 = 0;
  std::memcpy(&v0, f + 1, 4);
  EXPECT_EQ(v0, leaves.mesh.triangles[face][0]);
  EXPECT_EQ(static_cast<unsigned char>(f[13]), 200);
  EXPECT_EQ(static_cast<unsigned char>(f[14]), 10);
  EXPECT_EQ(static_cast<unsigned char>(f[15]), 20);
  EXPECT_EQ(f[16], 2);
  float x = 0;
  std::memcpy(&x, body.data() + 12 * v0, 4);
  EXPECT_EQ(x, static_cast<float>(leaves.mesh.positions[v0].x()));
}

}  // namespace
}  // namespace shotpaint
