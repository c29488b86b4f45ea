#include "shotpaint/geometry/io/zip_package.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "shotpaint/geometry/errors.h"

namespace shotpaint {
namespace {

namespace fs = std::filesystem;

fs::path fresh_folder(const std::string& name) {
  const fs::path folder = fs::path(SHOTPAINT_TEST_TMP) / ("zip_package_" + name);
  fs::remove_all(folder);
  fs::create_directories(folder);
  return folder;
}

std::string read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

void write_bytes(const fs::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

// Little-endian fields of a ZIP local file header.
std::uint32_t field(const std::string& bytes, std::size_t at, int size) {
  std::uint32_t value = 0;
  for (int k = size - 1; k >= 0; --k)
    value = value << 8 | static_cast<unsigned char>(bytes[at + k]);
  return value;
}

// Text that deflates well but not to nothing, larger than the reader's buffer.
std::string numbered_lines(int count) {
  std::string text;
  for (int i = 0; i < count; ++i) text += "<vertex x=\"" + std::to_string(i * 7 % 1000) + "\"/>\n";
  return text;
}

// Runs `f` expecting a ParseError; returns it for the caller's checks.
template <class F>
ParseError expect_parse_error(F&& f) {
  try {
    f();
  } catch (const ParseError& e) {
    return e;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected ParseError, got: " << e.what();
    return ParseError("", "", "");
  }
  ADD_FAILURE() << "expected ParseError, got none";
  return ParseError("", "", "");
}

template <class F>
std::string io_error_of(F&& f) {
  try {
    f();
  } catch (const IoError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("wrong type: ") + e.what();
  }
  return "(no error)";
}

bool contains(const std::string& text, const std::string& needle) {
  return text.find(needle) != std::string::npos;
}

// ---- ZIP ---------------------------------------------------------------------

TEST(ZipPackage, WrittenPartsReadBackByteForByte) {
  const fs::path path = fresh_folder("round_trip") / "parts.zip";
  std::string binary = std::string("a\0b\xff", 4) + std::string(3, '\0');
  const std::string large = numbered_lines(20000);  // several reads of 64 KiB
  ASSERT_GT(large.size(), 3u << 16);
  write_zip(path, {{"3D/3dmodel.model", large},
                   {"bin/data.bin", binary},
                   {"empty", ""},
                   {"Grün/ü.txt", "utf-8 name"}});
  EXPECT_EQ(read_bytes(path).substr(0, 4), "PK\x03\x04");
  EXPECT_LT(fs::file_size(path), large.size() / 4) << "the model part is compressed";

  const ZipReader zip(path);
  EXPECT_EQ(zip.read("3D/3dmodel.model"), large);
  EXPECT_EQ(zip.read("bin/data.bin"), binary);
  EXPECT_EQ(zip.read("empty"), "");
  EXPECT_EQ(zip.read("Grün/ü.txt"), "utf-8 name");
  // Part names are matched case-insensitively, as OPC names are.
  EXPECT_TRUE(zip.has("3d/3DMODEL.model"));
  EXPECT_EQ(zip.read("BIN/Data.BIN"), binary);
  EXPECT_FALSE(zip.has("3D/3dmodel"));
  EXPECT_FALSE(zip.has("bin"));
}

TEST(ZipPackage, WritingReplacesAnOldFile) {
  const fs::path path = fresh_folder("replace") / "parts.zip";
  write_zip(path, {{"old", "old part"}});
  write_zip(path, {{"new", "new part"}});
  const ZipReader zip(path);
  EXPECT_FALSE(zip.has("old"));
  EXPECT_EQ(zip.read("new"), "new part");
}

TEST(ZipPackage, UnwritableTargetsAreIoErrorsNamingThePath) {
  const fs::path folder = fresh_folder("unwritable");
  const fs::path missing = folder / "no" / "such" / "parts.zip";
  const std::string in_missing = io_error_of([&] { write_zip(missing, {{"a", "b"}}); });
  EXPECT_TRUE(contains(in_missing, missing.string() + ": cannot ")) << in_missing;
  const fs::path sub = folder / "sub";
  fs::create_directory(sub);
  const std::string on_folder = io_error_of([&] { write_zip(sub, {{"a", "b"}}); });
  EXPECT_TRUE(contains(on_folder, sub.string() + ": cannot ")) << on_folder;
  EXPECT_TRUE(fs::is_directory(sub));
  EXPECT_TRUE(fs::is_empty(sub));
  EXPECT_EQ(std::distance(fs::directory_iterator(folder), fs::directory_iterator()), 1)
      << "no temporary left beside it";
}

TEST(ZipPackage, MissingOrNonRegularFilesAreIoErrors) {
  const fs::path folder = fresh_folder("missing");
  const std::string missing = io_error_of([&] { ZipReader zip(folder / "missing.3mf"); });
  EXPECT_TRUE(contains(missing, "missing.3mf: cannot open: no such file")) << missing;
  const std::string directory = io_error_of([&] { ZipReader zip(folder); });
  EXPECT_TRUE(contains(directory, folder.string() + ": cannot open: not a regular file"))
      << directory;
}

TEST(ZipPackage, BrokenArchivesAreParseErrorsAtByteZero) {
  const fs::path folder = fresh_folder("broken");
  const fs::path good = folder / "good.zip";
  write_zip(good, {{"part", numbered_lines(500)}});
  const std::string bytes = read_bytes(good);

  const fs::path text = folder / "text.3mf";
  write_bytes(text, "solid not a zip\n");
  // Cut off before the central directory, which libzip reads first.
  const fs::path truncated = folder / "truncated.3mf";
  write_bytes(truncated, bytes.substr(0, bytes.size() / 2));
  for (const fs::path& path : {text, truncated}) {
    SCOPED_TRACE(path.filename().string());
    const ParseError e = expect_parse_error([&] { ZipReader zip(path); });
    EXPECT_EQ(e.file(), path.string());
    EXPECT_EQ(e.where(), "byte 0");
    EXPECT_TRUE(contains(e.what(), "not a ZIP archive")) << e.what();
  }
}

TEST(ZipPackage, DamagedOrMissingPartsAreParseErrorsNamingThePart) {
  const fs::path folder = fresh_folder("damaged");
  const fs::path path = folder / "damaged.zip";
  write_zip(path, {{"part", numbered_lines(2000)}, {"other", "intact"}});
  std::string bytes = read_bytes(path);
  // The first local header: its compressed data follows the name and extra field.
  ASSERT_EQ(bytes.substr(0, 4), "PK\x03\x04");
  const std::size_t data = 30 + field(bytes, 26, 2) + field(bytes, 28, 2);
  const std::size_t size = field(bytes, 18, 4);
  ASSERT_GT(size, 64u);
  for (std::size_t k = data + size / 2; k < data + size / 2 + 16; ++k) bytes[k] ^= 0x5a;
  write_bytes(path, bytes);

  const ZipReader zip(path);  // the directory is intact
  EXPECT_TRUE(zip.has("part"));
  const ParseError damaged = expect_parse_error([&] { zip.read("part"); });
  EXPECT_EQ(damaged.file(), path.string());
  EXPECT_EQ(damaged.where(), "part");
  EXPECT_TRUE(contains(damaged.what(), "cannot decompress")) << damaged.what();
  EXPECT_EQ(zip.read("other"), "intact");

  const ParseError missing = expect_parse_error([&] { zip.read("absent"); });
  EXPECT_EQ(missing.where(), "absent");
  EXPECT_TRUE(contains(missing.what(), "cannot read")) << missing.what();
}

// ---- XML parts ---------------------------------------------------------------

TEST(ZipPackage, MalformedXmlNamesThePartLineAndByte) {
  pugi::xml_document doc;
  const std::string text = "<model>\n <resources>\n  <object id=\"1\">\n </resources>\n</model>\n";
  const ParseError e =
      expect_parse_error([&] { parse_xml_part(text, "in.3mf", "3D/3dmodel.model", &doc); });
  EXPECT_EQ(e.file(), "in.3mf");
  // The mismatched </resources> is on line 4; the byte offset lies on that line.
  const std::string prefix = "3D/3dmodel.model line 4 (byte ";
  ASSERT_EQ(e.where().rfind(prefix, 0), 0u) << e.where();
  const std::size_t byte = std::stoul(e.where().substr(prefix.size()));
  EXPECT_GE(byte, text.find(" </resources>"));
  EXPECT_LT(byte, text.find("</model>"));
  EXPECT_EQ(e.where().back(), ')');
  EXPECT_TRUE(contains(e.what(), "malformed XML: ")) << e.what();

  const std::string good = "<model unit=\"inch\"><build/></model>";
  parse_xml_part(good, "in.3mf", "3D/3dmodel.model", &doc);
  EXPECT_STREQ(doc.child("model").attribute("unit").value(), "inch");
}

TEST(ZipPackage, NamesAreComparedWithoutTheirPrefix) {
  pugi::xml_document doc;
  ASSERT_TRUE(
      doc.load_string("<m:model xmlns:m=\"urn:core\" xmlns:unit=\"urn:x\" m:unit=\"inch\" id=\"7\">"
                      "<!-- build --><p:build xmlns:p=\"urn:p\"/><build id=\"second\"/></m:model>",
                      pugi::parse_default | pugi::parse_comments));
  const pugi::xml_node model = child_element(doc, "model");
  ASSERT_TRUE(model);
  EXPECT_TRUE(is_element(model, "model"));
  EXPECT_FALSE(is_element(model, "m:model"));
  EXPECT_FALSE(is_element(model.first_child(), "build")) << "a comment is no element";
  EXPECT_STREQ(child_element(model, "build").name(), "p:build");  // the first one
  EXPECT_FALSE(child_element(model, "resources"));
  // xmlns:unit declares a prefix; it is not the unit.
  EXPECT_STREQ(attribute_named(model, "unit").value(), "inch");
  EXPECT_STREQ(attribute_named(model, "id").value(), "7");
  EXPECT_FALSE(attribute_named(model, "m")) << "xmlns:m declares a prefix";
}

TEST(ZipPackage, XmlTextHasADeclarationAndReadsBack) {
  pugi::xml_document doc;
  pugi::xml_node model = doc.append_child("model");
  model.append_attribute("unit") = "millimeter";
  model.append_child("build").append_child("item").append_attribute("objectid") = "2";
  const std::string text = xml_text(doc);
  EXPECT_EQ(
      text.rfind("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<model unit=\"millimeter\">\n", 0),
      0u)
      << text;
  EXPECT_TRUE(contains(text, "\n  <item objectid=\"2\" />")) << text;  // one space a level
  pugi::xml_document back;
  parse_xml_part(text, "f", "e", &back);
  EXPECT_STREQ(back.child("model").child("build").child("item").attribute("objectid").value(), "2");
}

// ---- 3MF ---------------------------------------------------------------------

TEST(ZipPackage, A3mfPackageHasItsCorePartsAndNamesItsModel) {
  const fs::path folder = fresh_folder("package");
  const fs::path path = folder / "model.3mf";
  const std::string model = "<?xml version=\"1.0\"?>\n<model/>\n";
  write_3mf_package(path, model);
  const ZipReader zip(path);
  EXPECT_TRUE(contains(zip.read("[Content_Types].xml"), "3dmanufacturing-3dmodel+xml"));
  EXPECT_TRUE(contains(zip.read("_rels/.rels"), "Target=\"/3D/3dmodel.model\""));
  EXPECT_EQ(model_part_of(zip), "3D/3dmodel.model");
  EXPECT_EQ(zip.read(model_part_of(zip)), model);

  // Atomic: a target in a missing folder is an IoError and leaves nothing.
  EXPECT_THROW(write_3mf_package(folder / "no" / "such.3mf", model), IoError);
  EXPECT_EQ(std::distance(fs::directory_iterator(folder), fs::directory_iterator()), 1);
}

TEST(ZipPackage, ModelRootAndBaseMaterials) {
  pugi::xml_document doc;
  const pugi::xml_node model = append_3mf_model(doc);
  EXPECT_EQ(doc.first_child(), model);
  EXPECT_STREQ(model.name(), "model");
  EXPECT_STREQ(model.attribute("unit").value(), "millimeter");
  EXPECT_STREQ(model.attribute("xml:lang").value(), "en-US");
  EXPECT_STREQ(model.attribute("xmlns").value(), k3mfCoreNamespace);

  pugi::xml_node resources = doc.child("model").append_child("resources");
  const std::vector<MaterialInfo> materials = {{3, "TPE grip", {0x20, 0x60, 0xc0}},
                                               {0, "PP & <natural>", {0, 255, 10}}};
  const pugi::xml_node plain = append_3mf_base_materials(resources, "7", materials, false);
  const pugi::xml_node alpha = append_3mf_base_materials(resources, "8", materials, true);
  EXPECT_EQ(resources.first_child(), plain);
  EXPECT_EQ(plain.next_sibling(), alpha);
  EXPECT_STREQ(plain.name(), "basematerials");
  EXPECT_STREQ(plain.attribute("id").value(), "7");
  EXPECT_STREQ(alpha.attribute("id").value(), "8");
  const std::vector<std::string> plain_colors = {"#2060C0", "#00FF0A"};
  const std::vector<std::string> alpha_colors = {"#2060C0FF", "#00FF0AFF"};
  // Names survive the XML text (escaped there), in the materials' order.
  pugi::xml_document back;
  parse_xml_part(xml_text(doc), "f", "e", &back);
  for (const auto& [id, colors] : {std::pair{"7", plain_colors}, std::pair{"8", alpha_colors}}) {
    const pugi::xml_node group =
        back.child("model").child("resources").find_child_by_attribute("id", id);
    ASSERT_TRUE(group) << id;
    std::size_t k = 0;
    for (pugi::xml_node base : group.children("base")) {
      ASSERT_LT(k, materials.size());
      EXPECT_EQ(base.attribute("name").value(), materials[k].name);
      EXPECT_EQ(base.attribute("displaycolor").value(), colors[k]);
      ++k;
    }
    EXPECT_EQ(k, materials.size());
  }
}

TEST(ZipPackage, VerticesAreWrittenAsTheShortestExactDecimals) {
  pugi::xml_document doc;
  pugi::xml_node mesh = doc.append_child("mesh");
  pugi::xml_node vertices = mesh.append_child("vertices");
  const Vec3 awkward(1.0 / 3.0, -2.0e-300, std::sqrt(2.0) * 1e7);
  append_3mf_vertex(vertices, Vec3(0.1, -2.5, 1e21));
  append_3mf_vertex(vertices, awkward);
  const pugi::xml_node first = vertices.child("vertex");
  EXPECT_STREQ(first.attribute("x").value(), "0.1");
  EXPECT_STREQ(first.attribute("y").value(), "-2.5");
  EXPECT_STREQ(first.attribute("z").value(), "1e+21");
  const pugi::xml_node second = first.next_sibling("vertex");
  ASSERT_TRUE(second);
  for (int k = 0; k < 3; ++k) {
    const char* name = k == 0 ? "x" : k == 1 ? "y" : "z";
    double back = 0.0;
    ASSERT_TRUE(parse_3mf_number(second.attribute(name).value(), &back)) << name;
    EXPECT_EQ(back, awkward[k]) << name;
  }
  EXPECT_LE(std::string(second.attribute("x").value()).size(), 18u);  // 0.3333333333333333

  pugi::xml_node triangles = mesh.append_child("triangles");
  pugi::xml_node triangle = append_3mf_triangle(triangles, Tri{0, 1, 4294967295u});
  triangle.append_attribute("pid") = "1";
  EXPECT_EQ(triangles.first_child(), triangle);
  EXPECT_STREQ(triangle.name(), "triangle");
  EXPECT_STREQ(triangle.attribute("v1").value(), "0");
  EXPECT_STREQ(triangle.attribute("v2").value(), "1");
  EXPECT_STREQ(triangle.attribute("v3").value(), "4294967295");
  EXPECT_STREQ(triangle.attribute("pid").value(), "1");
}

TEST(ZipPackage, TheModelPartComesFromTheRelationships) {
  const fs::path folder = fresh_folder("relationships");
  const auto rels = [](const std::string& relationships) {
    return "<?xml version=\"1.0\"?><Relationships "
           "xmlns=\"http://schemas.openxmlformats.org/package/2006/relationships\">" +
           relationships + "</Relationships>";
  };
  const std::string thumbnail =
      "<Relationship Target=\"/Metadata/thumbnail.png\" Id=\"t\" "
      "Type=\"http://schemas.openxmlformats.org/package/2006/relationships/metadata/thumbnail\"/>";
  const std::string other_model =
      "<Relationship Target=\"/3D/Other.model\" Id=\"m\" "
      "Type=\"http://schemas.microsoft.com/3dmanufacturing/2013/01/3dmodel\"/>";
  const std::vector<std::pair<std::string, std::vector<ZipPart>>> cases = {
      {"3D/Other.model", {{"_rels/.rels", rels(thumbnail + other_model)}}},
      {"3D/3dmodel.model", {{"_rels/.rels", rels(thumbnail)}}},
      {"3D/3dmodel.model", {{"_rels/.rels", "<Relationships><Relationship"}}},  // broken
      {"3D/3dmodel.model", {{"[Content_Types].xml", "<Types/>"}}},              // none
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    SCOPED_TRACE(i);
    const fs::path path = folder / (std::to_string(i) + ".3mf");
    write_zip(path, cases[i].second);
    EXPECT_EQ(model_part_of(ZipReader(path)), cases[i].first);
  }
}

TEST(ZipPackage, NumbersAndIndices) {
  double x = 0.0;
  EXPECT_TRUE(parse_3mf_number(" +1.5\t", &x));
  EXPECT_EQ(x, 1.5);
  EXPECT_TRUE(parse_3mf_number("-2.5e-3", &x));
  EXPECT_EQ(x, -2.5e-3);
  EXPECT_TRUE(parse_3mf_number("0.1", &x));
  EXPECT_EQ(x, 0.1);  // correctly rounded
  EXPECT_TRUE(parse_3mf_number("inf", &x));
  EXPECT_FALSE(std::isfinite(x));
  for (const char* bad : {"", "  ", "one", "1.5x", "1 2", "++1", "0x10"}) {
    EXPECT_FALSE(parse_3mf_number(bad, &x)) << '"' << bad << '"';
  }
  std::uint64_t i = 0;
  EXPECT_TRUE(parse_3mf_index(" 42 ", &i));
  EXPECT_EQ(i, 42u);
  EXPECT_TRUE(parse_3mf_index("18446744073709551615", &i));
  EXPECT_EQ(i, UINT64_MAX);
  for (const char* bad : {"", "-1", "+1", "4.2", "1e3", "18446744073709551616", "seven"}) {
    EXPECT_FALSE(parse_3mf_index(bad, &i)) << '"' << bad << '"';
  }
}

TEST(ZipPackage, TransformsAreRowVectorMatrices) {
  pugi::xml_document doc;
  ASSERT_TRUE(doc.load_string(
      "<item transform=\" 2 0 0  0 1 0\n0 0 1 1 2 3 \"/><outer transform=\"0 1 0 -1 0 0 0 0 1 0 0 "
      "10\"/><plain/>"));
  const Placement inner = parse_3mf_transform(doc.child("item").attribute("transform"), "f", "w");
  EXPECT_EQ(inner.a * Vec3(1, 0, 0) + inner.t, Vec3(3, 2, 3));  // x scaled by 2, then shifted
  EXPECT_EQ(inner.a * Vec3(0, 1, 1) + inner.t, Vec3(1, 3, 4));
  // The outer turns x into y and y into -x, then lifts by 10.
  const Placement outer = parse_3mf_transform(doc.child("outer").attribute("transform"), "f", "w");
  const Placement both = inner.then(outer);
  EXPECT_EQ(both.a * Vec3(1, 0, 0) + both.t, Vec3(-2, 3, 13));
  const Placement none = parse_3mf_transform(doc.child("plain").attribute("transform"), "f", "w");
  EXPECT_EQ(none.a, Eigen::Matrix3d::Identity());
  EXPECT_EQ(none.t, Vec3::Zero());

  for (const auto& [text, what] : std::vector<std::pair<std::string, std::string>>{
           {"1 0 0 0 1 0 0 0 1", "is not 12 numbers"},
           {"1 0 0 0 1 0 0 0 1 0 0 nan", "is not 12 numbers"},
           {"1 0 0 0 1 0 0 0 1 0 0 zero", "is not 12 numbers"},
           {"1 0 0 0 1 0 0 0 1 0 0 0 1", "has more than 12 numbers"}}) {
    pugi::xml_document bad;
    bad.append_child("item").append_attribute("transform") = text.c_str();
    const ParseError e = expect_parse_error([&] {
      parse_3mf_transform(bad.child("item").attribute("transform"), "in.3mf", "3D/3dmodel.model");
    });
    EXPECT_EQ(e.file(), "in.3mf");
    EXPECT_EQ(e.where(), "3D/3dmodel.model");
    EXPECT_TRUE(contains(e.what(), "transform \"" + text + "\" " + what)) << e.what();
  }
}

TEST(ZipPackage, UnitsInMillimetres) {
  EXPECT_EQ(millimetres_per_unit("", "f", "w"), 1.0);
  EXPECT_EQ(millimetres_per_unit("millimeter", "f", "w"), 1.0);
  EXPECT_EQ(millimetres_per_unit("micron", "f", "w"), 0.001);
  EXPECT_EQ(millimetres_per_unit("centimeter", "f", "w"), 10.0);
  EXPECT_EQ(millimetres_per_unit("inch", "f", "w"), 25.4);
  EXPECT_EQ(millimetres_per_unit("foot", "f", "w"), 304.8);
  EXPECT_EQ(millimetres_per_unit("meter", "f", "w"), 1000.0);
  const ParseError e = expect_parse_error([] { millimetres_per_unit("Inch", "in.3mf", "part"); });
  EXPECT_EQ(e.where(), "part");
  EXPECT_TRUE(contains(e.what(), "unknown unit \"Inch\"")) << e.what();
}

}  // namespace
}  // namespace shotpaint
