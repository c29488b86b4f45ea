#include "shotpaint/geometry/io/mesh_io.h"

#include <gtest/gtest.h>

#include <bit>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <string>

#include "geometry/test_meshes.h"
#include "shotpaint/geometry/errors.h"

namespace shotpaint {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  return fs::path(SHOTPAINT_TEST_TMP) / ("mesh_io_" + name);
}

fs::path write_bytes(const std::string& name, const std::string& bytes) {
  const fs::path path = scratch(name);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return path;
}

std::string read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void put_float(std::string& bytes, std::size_t offset, float value) {
  const auto bits = std::bit_cast<std::uint32_t>(value);
  for (int k = 0; k < 4; ++k) bytes[offset + k] = static_cast<char>((bits >> (8 * k)) & 0xffu);
}

// Runs `read` and checks it throws ParseError naming the file, at `where`,
// with `what` in the message.
void expect_parse_error(const std::function<void()>& read, const fs::path& path,
                        const std::string& where, const std::string& what) {
  try {
    read();
    ADD_FAILURE() << "no ParseError for " << path;
  } catch (const ParseError& e) {
    EXPECT_EQ(e.file(), path.string());
    EXPECT_EQ(e.where(), where) << e.what();
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

// The same triangles over the same positions, whatever the vertex numbering.
void expect_same_geometry(const TriangleMesh& expected, const TriangleMesh& actual) {
  ASSERT_EQ(expected.triangles.size(), actual.triangles.size());
  for (std::size_t t = 0; t < expected.triangles.size(); ++t) {
    for (int c = 0; c < 3; ++c) {
      EXPECT_EQ(expected.positions[expected.triangles[t][c]],
                actual.positions[actual.triangles[t][c]])
          << "triangle " << t << " corner " << c;
    }
  }
}

// ---- STL ----

TEST(MeshIoStl, BinaryRoundTripWeldsCorners) {
  const TriangleMesh cube = test::make_cube(Vec3(1.0, -2.0, 0.5), 2.0);
  const fs::path path = scratch("cube.stl");
  write_stl(path, cube);
  EXPECT_EQ(fs::file_size(path), 84u + 50u * 12u);
  const TriangleMesh back = read_stl(path);
  EXPECT_EQ(back.positions.size(), 8u);
  expect_same_geometry(cube, back);
}

TEST(MeshIoStl, BinaryWhoseHeaderSaysSolidIsStillBinary) {
  const fs::path path = scratch("solid_header.stl");
  write_stl(path, test::make_cube());
  std::string bytes = read_bytes(path);
  const std::string header = "solid cube exported by a CAD system";
  std::memcpy(bytes.data(), header.data(), header.size());
  write_bytes("solid_header.stl", bytes);
  EXPECT_EQ(read_stl(path).triangles.size(), 12u);
}

TEST(MeshIoStl, AsciiWithTwoSolidsAndCrlf) {
  const std::string facet_a =
      "  facet normal 0 0 1\r\n    outer loop\r\n      vertex 0 0 0\r\n      vertex 1 0 0\r\n"
      "      vertex 0 1 0\r\n    endloop\r\n  endfacet\r\n";
  const std::string facet_b =
      "facet normal 0 0 1\nouter loop\nvertex 1 0 0\nvertex 1 1 0\nvertex 0 1 "
      "0\nendloop\nendfacet\n";
  const fs::path path =
      write_bytes("ascii.stl", "solid first\r\n" + facet_a + "endsolid first\r\nsolid second\n" +
                                   facet_b + "endsolid second\n");
  const TriangleMesh mesh = read_stl(path);
  ASSERT_EQ(mesh.triangles.size(), 2u);
  EXPECT_EQ(mesh.positions.size(), 4u);  // the shared edge is welded
  EXPECT_EQ(mesh.positions[mesh.triangles[1][1]], Vec3(1, 1, 0));
  EXPECT_EQ(mesh.triangles[0][1], mesh.triangles[1][0]);
}

TEST(MeshIoStl, AsciiErrorsNameTheLine) {
  const std::string head = "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n";
  const fs::path bad_number = write_bytes("bad_number.stl", head + "vertex 1 x 0\n");
  expect_parse_error([&] { read_stl(bad_number); }, bad_number, "line 5", "'x'");
  const fs::path infinite = write_bytes("inf.stl", head + "vertex 1 inf 0\n");
  expect_parse_error([&] { read_stl(infinite); }, infinite, "line 5", "not finite");
  const fs::path not_a_number = write_bytes("nan.stl", head + "vertex nan 0 0\n");
  expect_parse_error([&] { read_stl(not_a_number); }, not_a_number, "line 5", "not finite");
  const fs::path unterminated = write_bytes("open.stl", head);
  expect_parse_error([&] { read_stl(unterminated); }, unterminated, "line 4", "endsolid");
  const fs::path garbage = write_bytes("garbage.stl", "\n  hello world\n");
  expect_parse_error([&] { read_stl(garbage); }, garbage, "line 2", "'hello'");
}

TEST(MeshIoStl, TruncatedBinaryNamesBytes) {
  const fs::path path = scratch("truncated.stl");
  write_stl(path, test::make_cube());
  const std::string bytes = read_bytes(path).substr(0, 84 + 50 * 5 + 10);
  write_bytes("truncated.stl", bytes);
  expect_parse_error([&] { read_stl(path); }, path, "byte 344",
                     "file is 344 bytes but its header announces 12 triangles (684 bytes)");
  const fs::path tiny = write_bytes("tiny.stl", std::string(40, '\0'));
  expect_parse_error([&] { read_stl(tiny); }, tiny, "byte 40", "shorter than the 84-byte");
}

TEST(MeshIoStl, NonFiniteBinaryCoordinateNamesItsByte) {
  const fs::path path = scratch("nan_binary.stl");
  write_stl(path, test::make_cube());
  std::string bytes = read_bytes(path);
  // Triangle 2, corner 1, y: 84 + 2*50 + 12 (normal) + 12 + 4.
  put_float(bytes, 212, std::numeric_limits<float>::quiet_NaN());
  write_bytes("nan_binary.stl", bytes);
  expect_parse_error([&] { read_stl(path); }, path, "byte 212", "triangle 2 corner 1");
  put_float(bytes, 212, 1.0f);
  put_float(bytes, 96, -std::numeric_limits<float>::infinity());
  write_bytes("nan_binary.stl", bytes);
  expect_parse_error([&] { read_stl(path); }, path, "byte 96", "triangle 0 corner 0");
}

TEST(MeshIoStl, EmptyMeshIsATopologyError) {
  const fs::path binary = write_bytes("empty.stl", std::string(84, '\0'));
  EXPECT_THROW(read_stl(binary), TopologyError);
  const fs::path ascii = write_bytes("empty_ascii.stl", "solid nothing\nendsolid nothing\n");
  try {
    read_stl(ascii);
    ADD_FAILURE() << "empty ASCII STL accepted";
  } catch (const TopologyError& e) {
    EXPECT_NE(std::string(e.what()).find("the mesh has no triangles"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find(ascii.string()), std::string::npos);
  }
}

TEST(MeshIoStl, KeepsTrianglesWithRepeatedCorners) {
  TriangleMesh mesh = test::make_cube();
  mesh.triangles.push_back({0, 0, 1});
  const fs::path path = scratch("repeated.stl");
  write_stl(path, mesh);
  const TriangleMesh back = read_stl(path);
  ASSERT_EQ(back.triangles.size(), 13u);
  EXPECT_EQ(back.triangles[12][0], back.triangles[12][1]);
}

// ---- OBJ ----

TEST(MeshIoObj, ReadsEveryFaceFormAndFansPolygons) {
  const fs::path path =
      write_bytes("forms.obj",
                  "# comment\nmtllib x.mtl\no part\ng group\ns 1\nusemtl red\n"
                  "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0 0.5 0.5 0.5\n"
                  "vt 0 0\nvn 0 0 1\n"
                  "f 1 2 3\nf 1/1 3/1 4/1\nf 1/1/1 2/1/1 3/1/1\nf 1//1 3//1 4//1\n"
                  "f 1 2 3 4\nf -4 -3 -2\n");
  const TriangleMesh mesh = read_obj(path);
  ASSERT_EQ(mesh.positions.size(), 4u);
  EXPECT_EQ(mesh.positions[3], Vec3(0, 1, 0));
  const std::vector<Tri> expected = {{0, 1, 2}, {0, 2, 3}, {0, 1, 2}, {0, 2, 3},
                                     {0, 1, 2}, {0, 2, 3}, {0, 1, 2}};
  EXPECT_EQ(mesh.triangles, expected);
}

TEST(MeshIoObj, ErrorsNameTheLineAndIndex) {
  const std::string vertices = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  const fs::path range = write_bytes("range.obj", vertices + "\nf 1 2 9\n");
  expect_parse_error([&] { read_obj(range); }, range, "line 5", "vertex index 9 is out of range");
  const fs::path negative = write_bytes("negative.obj", vertices + "f -1 -2 -4\n");
  expect_parse_error([&] { read_obj(negative); }, negative, "line 4", "vertex index -4");
  const fs::path zero = write_bytes("zero.obj", vertices + "f 0 1 2\n");
  expect_parse_error([&] { read_obj(zero); }, zero, "line 4", "vertex index 0");
  const fs::path number = write_bytes("number.obj", "v 0 0 0\nv 1 0.5.2 0\n");
  expect_parse_error([&] { read_obj(number); }, number, "line 2", "'0.5.2'");
  const fs::path index = write_bytes("index.obj", vertices + "f 1 two 3\n");
  expect_parse_error([&] { read_obj(index); }, index, "line 4", "'two'");
  const fs::path short_face = write_bytes("short.obj", vertices + "f 1 2\n");
  expect_parse_error([&] { read_obj(short_face); }, short_face, "line 4", "needs 3");
  const fs::path nan = write_bytes("nan.obj", "v 0 0 0\nv 0 NaN 0\n");
  expect_parse_error([&] { read_obj(nan); }, nan, "line 2", "not finite");
  const fs::path inf = write_bytes("inf.obj", "v 0 0 0\nv 1 0 0\nv 0 0 -inf\n");
  expect_parse_error([&] { read_obj(inf); }, inf, "line 3", "not finite");
  const fs::path missing = write_bytes("missing.obj", "v 0 0\n");
  expect_parse_error([&] { read_obj(missing); }, missing, "line 1", "expected a coordinate");
}

TEST(MeshIoObj, NoFacesIsATopologyError) {
  const fs::path path = write_bytes("points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
  EXPECT_THROW(read_obj(path), TopologyError);
}

// ---- OFF ----

TEST(MeshIoOff, ReadsCommentsPolygonsAndFaceColors) {
  const fs::path path = write_bytes("quad.off",
                                    "OFF\n# a unit square and a triangle\n5 2 0\n"
                                    "0 0 0\n1 0 0\n1 1 0\n0 1 0\n\n0.5 0.5 1\n"
                                    "4 0 1 2 3 255 0 0\n3 0 1 4\n");
  const TriangleMesh mesh = read_off(path);
  ASSERT_EQ(mesh.positions.size(), 5u);
  EXPECT_EQ(mesh.positions[4], Vec3(0.5, 0.5, 1.0));
  const std::vector<Tri> expected = {{0, 1, 2}, {0, 2, 3}, {0, 1, 4}};
  EXPECT_EQ(mesh.triangles, expected);
}

TEST(MeshIoOff, CountsOnTheHeaderLine) {
  const fs::path path = write_bytes("inline.off", "OFF 3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 2 1 0\n");
  const TriangleMesh mesh = read_off(path);
  ASSERT_EQ(mesh.triangles.size(), 1u);
  EXPECT_EQ(mesh.triangles[0], (Tri{2, 1, 0}));
}

TEST(MeshIoOff, ErrorsNameTheLine) {
  const std::string head = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n";
  const fs::path range = write_bytes("range.off", head + "3 0 1 3\n");
  expect_parse_error([&] { read_off(range); }, range, "line 6", "vertex index 3 is out of range");
  const fs::path truncated = write_bytes("truncated.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n");
  expect_parse_error([&] { read_off(truncated); }, truncated, "line 5", "after 2 of 3 vertices");
  const fs::path no_faces = write_bytes("no_face_lines.off", head);
  expect_parse_error([&] { read_off(no_faces); }, no_faces, "line 6", "after 0 of 1 faces");
  const fs::path garbage = write_bytes("garbage.off", "PLY\n3 1 0\n");
  expect_parse_error([&] { read_off(garbage); }, garbage, "line 1", "'OFF' header");
  const fs::path nan = write_bytes("nan.off", "OFF\n3 1 0\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n");
  expect_parse_error([&] { read_off(nan); }, nan, "line 4", "not finite");
  const fs::path inf = write_bytes("inf.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 inf\n3 0 1 2\n");
  expect_parse_error([&] { read_off(inf); }, inf, "line 5", "not finite");
  const fs::path count = write_bytes("count.off", "OFF\nthree 1 0\n");
  expect_parse_error([&] { read_off(count); }, count, "line 2", "'three'");
}

TEST(MeshIoOff, NoFacesIsATopologyError) {
  const fs::path path = write_bytes("points.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n");
  EXPECT_THROW(read_off(path), TopologyError);
}

// ---- PLY ----

std::string ascii_ply(const std::string& vertices, int vertex_count, const std::string& faces,
                      int face_count) {
  return "ply\nformat ascii 1.0\ncomment made by hand\nelement vertex " +
         std::to_string(vertex_count) +
         "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
         std::to_string(face_count) + "\nproperty list uchar int vertex_indices\nend_header\n" +
         vertices + faces;
}

TEST(MeshIoPly, ReadsAsciiWithPolygonsAndRepeatedCorners) {
  const fs::path path = write_bytes(
      "quad.ply", ascii_ply("0 0 0\n1 0 0\n1 1 0\n0 1 0.25\n", 4, "4 0 1 2 3\n3 0 0 1\n", 2));
  const TriangleMesh mesh = read_ply(path);
  ASSERT_EQ(mesh.positions.size(), 4u);
  EXPECT_EQ(mesh.positions[3], Vec3(0, 1, 0.25));
  const std::vector<Tri> expected = {{0, 1, 2}, {0, 2, 3}, {0, 0, 1}};
  EXPECT_EQ(mesh.triangles, expected);
}

std::string binary_ply(const std::vector<float>& xyz, const std::vector<std::int32_t>& triangles) {
  std::string bytes = "ply\nformat binary_little_endian 1.0\nelement vertex " +
                      std::to_string(xyz.size() / 3) +
                      "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
                      std::to_string(triangles.size() / 3) +
                      "\nproperty list uchar int vertex_indices\nend_header\n";
  const auto put = [&bytes](std::uint32_t bits) {
    for (int k = 0; k < 4; ++k) bytes.push_back(static_cast<char>((bits >> (8 * k)) & 0xffu));
  };
  for (const float value : xyz) put(std::bit_cast<std::uint32_t>(value));
  for (std::size_t t = 0; t < triangles.size(); t += 3) {
    bytes.push_back(3);
    for (int c = 0; c < 3; ++c) put(static_cast<std::uint32_t>(triangles[t + c]));
  }
  return bytes;
}

TEST(MeshIoPly, ReadsBinaryLittleEndian) {
  const fs::path path = write_bytes(
      "binary.ply", binary_ply({0, 0, 0, 2, 0, 0, 0, 3, 0, 0, 0, 4.5f}, {0, 1, 2, 0, 2, 3}));
  const TriangleMesh mesh = read_ply(path);
  ASSERT_EQ(mesh.positions.size(), 4u);
  EXPECT_EQ(mesh.positions[1], Vec3(2, 0, 0));
  EXPECT_EQ(mesh.positions[3], Vec3(0, 0, 4.5));
  const std::vector<Tri> expected = {{0, 1, 2}, {0, 2, 3}};
  EXPECT_EQ(mesh.triangles, expected);
}

TEST(MeshIoPly, BrokenFiles) {
  const fs::path garbage = write_bytes("garbage.ply", "solid x\nendsolid x\n");
  expect_parse_error([&] { read_ply(garbage); }, garbage, "line 1", "not a PLY file");
  const fs::path no_end = write_bytes("no_end.ply", "ply\nformat ascii 1.0\nelement vertex 3\n");
  expect_parse_error([&] { read_ply(no_end); }, no_end, "header", "not a readable PLY file");
  const fs::path format = write_bytes("format.ply", "ply\nformat text 1.0\nend_header\n");
  expect_parse_error([&] { read_ply(format); }, format, "line 2", "'text'");
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const fs::path nan_file =
      write_bytes("nan.ply", binary_ply({0, 0, 0, 1, nan, 0, 0, 1, 0}, {0, 1, 2}));
  expect_parse_error([&] { read_ply(nan_file); }, nan_file, "vertex 1", "not finite");
  const float inf = std::numeric_limits<float>::infinity();
  const fs::path inf_file =
      write_bytes("inf.ply", binary_ply({0, 0, 0, 1, 0, 0, 0, 1, inf}, {0, 1, 2}));
  expect_parse_error([&] { read_ply(inf_file); }, inf_file, "vertex 2", "not finite");
  const fs::path binary_range =
      write_bytes("binary_range.ply", binary_ply({0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 1, 2, 2, 1, 5}));
  expect_parse_error([&] { read_ply(binary_range); }, binary_range, "face 1",
                     "vertex index 5 is out of range (0..2)");
  const fs::path truncated = scratch("truncated.ply");
  const std::string whole = binary_ply({0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 1, 2});
  write_bytes("truncated.ply", whole.substr(0, whole.size() - 20));
  expect_parse_error([&] { read_ply(truncated); }, truncated, "after the header (line 9)",
                     "not a readable PLY file");
}

// OpenMesh reads a broken ASCII body without complaint; our own pass over it
// names the line. The header takes lines 1-10, so vertex k is on line 11 + k.
TEST(MeshIoPly, AsciiErrorsNameTheLine) {
  const std::string corners = "3 0 1 2\n";
  const fs::path nan =
      write_bytes("nan_ascii.ply", ascii_ply("0 0 0\n1 nan 0\n0 1 0\n", 3, corners, 1));
  expect_parse_error([&] { read_ply(nan); }, nan, "line 12",
                     "vertex 1 has a non-finite coordinate");
  const fs::path inf =
      write_bytes("inf_ascii.ply", ascii_ply("0 0 0\n1 0 0\n0 1 -inf\n", 3, corners, 1));
  expect_parse_error([&] { read_ply(inf); }, inf, "line 13",
                     "vertex 2 has a non-finite coordinate");
  const fs::path word =
      write_bytes("word_ascii.ply", ascii_ply("0 0 0\n1 abc 0\n0 1 0\n", 3, corners, 1));
  expect_parse_error([&] { read_ply(word); }, word, "line 12", "expected the y value, found 'abc'");
  const fs::path range =
      write_bytes("range.ply", ascii_ply("0 0 0\n1 0 0\n0 1 0\n", 3, "3 0 1 7\n", 1));
  expect_parse_error([&] { read_ply(range); }, range, "line 14",
                     "face 0 refers to vertex 7 (valid: 0..2)");
  const fs::path short_body = write_bytes("short_ascii.ply", ascii_ply("0 0 0\n1 0 0\n", 3, "", 1));
  expect_parse_error([&] { read_ply(short_body); }, short_body, "line 13",
                     "file ends in vertex 2 of 3");
  const fs::path missing_corner =
      write_bytes("corner_ascii.ply", ascii_ply("0 0 0\n1 0 0\n0 1 0\n", 3, "3 0 1\n", 1));
  expect_parse_error([&] { read_ply(missing_corner); }, missing_corner, "line 15",
                     "file ends in face 0 of 1");
  const fs::path extra =
      write_bytes("extra_ascii.ply", ascii_ply("0 0 0\n1 0 0\n0 1 0\n", 3, "3 0 1 2 9\n", 1));
  expect_parse_error([&] { read_ply(extra); }, extra, "line 14", "unexpected '9'");
}

TEST(MeshIoPly, NoFacesIsATopologyError) {
  const fs::path path = write_bytes("points.ply", ascii_ply("0 0 0\n1 0 0\n0 1 0\n", 3, "", 0));
  EXPECT_THROW(read_ply(path), TopologyError);
}

// ---- read_mesh ----

TEST(MeshIoDispatch, ChoosesTheReaderByExtensionIgnoringCase) {
  const std::string obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  EXPECT_EQ(read_mesh(write_bytes("upper.OBJ", obj)).triangles.size(), 1u);
  EXPECT_EQ(read_mesh(write_bytes("tri.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"))
                .triangles.size(),
            1u);
  const fs::path stl = scratch("dispatch.Stl");
  write_stl(stl, test::make_cube());
  EXPECT_EQ(read_mesh(stl).triangles.size(), 12u);
  const fs::path ply =
      write_bytes("dispatch.PLY", binary_ply({0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 1, 2}));
  EXPECT_EQ(read_mesh(ply).triangles.size(), 1u);
  // The OBJ text in a file named .off goes to the OFF reader, which rejects it.
  const fs::path wrong = write_bytes("really_obj.off", obj);
  EXPECT_THROW(read_mesh(wrong), ParseError);
}

TEST(MeshIoDispatch, UnknownExtensionNamesFileAndFormats) {
  const fs::path path = write_bytes("mesh.xyz", "0 0 0\n");
  try {
    read_mesh(path);
    ADD_FAILURE() << "unknown extension accepted";
  } catch (const InvalidInputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(path.string()), std::string::npos) << message;
    EXPECT_NE(message.find(".stl .obj .off .ply .3mf"), std::string::npos) << message;
  }
  EXPECT_THROW(read_mesh(scratch("no_extension")), InvalidInputError);
}

TEST(MeshIoDispatch, MissingFileIsAnIoErrorForEveryFormat) {
  for (const char* name : {"absent.stl", "absent.obj", "absent.off", "absent.ply"}) {
    const fs::path path = scratch(name);
    fs::remove(path);
    try {
      read_mesh(path);
      ADD_FAILURE() << "no error for " << path;
    } catch (const IoError& e) {
      EXPECT_EQ(std::string(e.what()), path.string() + ": cannot open: No such file or directory");
    }
  }
  // .3mf is handed to the 3MF reader (not rejected as unknown), which words
  // its own message.
  const fs::path absent_3mf = scratch("absent.3mf");
  fs::remove(absent_3mf);
  try {
    read_mesh(absent_3mf);
    ADD_FAILURE() << "no error for " << absent_3mf;
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(absent_3mf.string() + ": cannot open"), std::string::npos)
        << e.what();
  }
}

TEST(MeshIoDispatch, ReadsTheStanfordBunny) {
  const TriangleMesh bunny = read_mesh(SHOTPAINT_MESH_DIR "/stanford-bunny.obj");
  EXPECT_EQ(bunny.triangles.size(), 69451u);
  EXPECT_EQ(bunny.positions.size(), 35947u);
  for (const Tri& t : bunny.triangles) {
    for (const std::uint32_t v : t) ASSERT_LT(v, bunny.positions.size());
  }
}

}  // namespace
}  // namespace shotpaint
