// PLY goes through OpenMesh's reader, which handles ASCII and both binary
// byte orders and every property type. We hand it our own importer instead of
// an OpenMesh mesh: a half-edge mesh drops triangles with repeated corners and
// splits non-manifold ones, and the report must see the file as written.
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/IO/importer/BaseImporter.hh>
#include <cmath>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include "mesh_reader_support.h"
#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/io/mesh_io.h"

namespace shotpaint {
namespace {

using namespace mesh_reading;
namespace om = OpenMesh;

// Records vertices and faces exactly as the reader delivers them; all the
// attribute setters are no-ops because only positions and corners matter.
class RecordingImporter : public om::IO::BaseImporter {
 public:
  om::VertexHandle add_vertex(const om::Vec3f& p) override {
    return add_vertex(om::Vec3d(p[0], p[1], p[2]));
  }
  om::VertexHandle add_vertex(const om::Vec3d& p) override {
    positions.emplace_back(p[0], p[1], p[2]);
    return om::VertexHandle(static_cast<int>(positions.size() - 1));
  }
  om::VertexHandle add_vertex() override { return add_vertex(om::Vec3d(0.0, 0.0, 0.0)); }
  void set_point(om::VertexHandle vh, const om::Vec3f& p) override {
    if (vh.is_valid() && static_cast<std::size_t>(vh.idx()) < positions.size()) {
      positions[static_cast<std::size_t>(vh.idx())] = Vec3(p[0], p[1], p[2]);
    }
  }
  om::FaceHandle add_face(const VHandles& corners) override {
    faces.emplace_back();
    for (const om::VertexHandle& vh : corners) faces.back().push_back(vh.idx());
    return om::FaceHandle(static_cast<int>(faces.size() - 1));
  }
  om::FaceHandle add_face(om::HalfedgeHandle) override { return om::FaceHandle(); }
  om::HalfedgeHandle add_edge(om::VertexHandle, om::VertexHandle) override {
    return om::HalfedgeHandle();
  }
  std::size_t n_vertices() const override { return positions.size(); }
  std::size_t n_faces() const override { return faces.size(); }
  std::size_t n_edges() const override { return 0; }
  bool is_triangle_mesh() const override { return false; }

  void add_face_texcoords(om::FaceHandle, om::VertexHandle,
                          const std::vector<om::Vec2f>&) override {}
  void add_face_texcoords(om::FaceHandle, om::VertexHandle,
                          const std::vector<om::Vec3f>&) override {}
  void set_face_texindex(om::FaceHandle, int) override {}
  void set_halfedge(om::VertexHandle, om::HalfedgeHandle) override {}
  void set_normal(om::VertexHandle, const om::Vec3f&) override {}
  void set_normal(om::VertexHandle, const om::Vec3d&) override {}
  void set_color(om::VertexHandle, const om::Vec3uc&) override {}
  void set_color(om::VertexHandle, const om::Vec4uc&) override {}
  void set_color(om::VertexHandle, const om::Vec3f&) override {}
  void set_color(om::VertexHandle, const om::Vec4f&) override {}
  void set_texcoord(om::VertexHandle, const om::Vec2f&) override {}
  void set_status(om::VertexHandle, const om::Attributes::StatusInfo&) override {}
  void set_next(om::HalfedgeHandle, om::HalfedgeHandle) override {}
  void set_face(om::HalfedgeHandle, om::FaceHandle) override {}
  void request_face_texcoords2D() override {}
  void set_texcoord(om::HalfedgeHandle, const om::Vec2f&) override {}
  void set_texcoord(om::VertexHandle, const om::Vec3f&) override {}
  void set_texcoord(om::HalfedgeHandle, const om::Vec3f&) override {}
  void set_status(om::HalfedgeHandle, const om::Attributes::StatusInfo&) override {}
  void set_color(om::EdgeHandle, const om::Vec3uc&) override {}
  void set_color(om::EdgeHandle, const om::Vec4uc&) override {}
  void set_color(om::EdgeHandle, const om::Vec3f&) override {}
  void set_color(om::EdgeHandle, const om::Vec4f&) override {}
  void set_status(om::EdgeHandle, const om::Attributes::StatusInfo&) override {}
  void set_normal(om::FaceHandle, const om::Vec3f&) override {}
  void set_normal(om::FaceHandle, const om::Vec3d&) override {}
  void set_color(om::FaceHandle, const om::Vec3uc&) override {}
  void set_color(om::FaceHandle, const om::Vec4uc&) override {}
  void set_color(om::FaceHandle, const om::Vec3f&) override {}
  void set_color(om::FaceHandle, const om::Vec4f&) override {}
  void set_status(om::FaceHandle, const om::Attributes::StatusInfo&) override {}
  void add_texture_information(int, std::string) override {}

  std::vector<Vec3> positions;
  std::vector<std::vector<int>> faces;
};

struct PlyProperty {
  std::string name;
  bool is_list = false;
};

struct PlyElement {
  std::string name;
  std::size_t count = 0;
  std::vector<PlyProperty> properties;
};

// What the header announces, read by us because OpenMesh reports failure
// only as `false`, and reads a malformed ASCII body without complaint.
struct PlyHeader {
  bool ascii = false;
  std::vector<PlyElement> elements;
  std::size_t vertices = 0;
  std::size_t faces = 0;
  std::size_t end_line = 0;  // line of end_header
};

PlyHeader read_header(const std::string& file, LineCursor& cursor) {
  if (!cursor.next_line() || cursor.next_word() != "ply") {
    throw ParseError(file, "line 1", "not a PLY file (the first line is not 'ply')");
  }
  PlyHeader header;
  bool saw_format = false;
  while (cursor.next_line()) {
    const std::string_view keyword = cursor.next_word();
    if (keyword == "end_header") {
      if (!saw_format) throw ParseError(file, cursor.where(), "header has no 'format' line");
      header.end_line = cursor.line_number();
      return header;
    }
    if (keyword == "format") {
      const std::string_view format = cursor.next_word();
      if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian") {
        throw ParseError(file, cursor.where(), "unknown PLY format " + quoted(format));
      }
      header.ascii = format == "ascii";
      saw_format = true;
    } else if (keyword == "element") {
      PlyElement element;
      element.name = std::string(cursor.next_word());
      const std::string_view count_text = cursor.next_word();
      long long count = 0;
      if (!parse_long(count_text, count) || count < 0) {
        throw ParseError(file, cursor.where(),
                         "expected an element count, found " + quoted(count_text));
      }
      element.count = static_cast<std::size_t>(count);
      if (element.name == "vertex") header.vertices = element.count;
      if (element.name == "face") header.faces = element.count;
      header.elements.push_back(std::move(element));
    } else if (keyword == "property") {
      if (header.elements.empty()) {
        throw ParseError(file, cursor.where(), "property before any element");
      }
      PlyProperty property;
      property.is_list = cursor.next_word() == "list";
      if (property.is_list) {
        cursor.next_word();  // count type
        cursor.next_word();  // item type
      }
      property.name = std::string(cursor.next_word());
      header.elements.back().properties.push_back(std::move(property));
    }
    // comment, obj_info: nothing to check.
  }
  throw ParseError(file, "header", "not a readable PLY file (no 'end_header' line)");
}

// Walks an ASCII body word by word, the way readers consume it, so an error
// can name its line: non-numbers, non-finite coordinates, out-of-range
// corners, and a body shorter than the header announces.
void check_ascii_body(const std::string& file, const PlyHeader& header, LineCursor& cursor) {
  const auto next = [&cursor]() {
    std::string_view word = cursor.next_word();
    while (word.empty() && cursor.next_line()) word = cursor.next_word();
    return word;
  };
  const auto number = [&](const PlyElement& element, std::size_t index, const PlyProperty& property,
                          bool list_length) {
    const std::string_view word = next();
    double value = 0.0;
    if (word.empty()) {
      throw ParseError(file, line_where(cursor.line_number() + 1),
                       "file ends in " + element.name + " " + std::to_string(index) + " of " +
                           std::to_string(element.count));
    }
    if (!parse_double(word, value)) {
      throw ParseError(file, cursor.where(),
                       std::string(list_length ? "expected the length of " : "expected the ") +
                           property.name + (list_length ? "" : " value") + ", found " +
                           quoted(word));
    }
    return value;
  };
  for (const PlyElement& element : header.elements) {
    const bool is_vertex = element.name == "vertex";
    const bool is_face = element.name == "face";
    for (std::size_t i = 0; i < element.count; ++i) {
      for (const PlyProperty& property : element.properties) {
        if (!property.is_list) {
          const double value = number(element, i, property, false);
          const bool coordinate =
              property.name == "x" || property.name == "y" || property.name == "z";
          if (is_vertex && coordinate && !std::isfinite(value)) {
            throw ParseError(file, cursor.where(),
                             "vertex " + std::to_string(i) + " has a non-finite coordinate");
          }
          continue;
        }
        const double length = number(element, i, property, true);
        if (length < 0 || length != std::floor(length)) {
          throw ParseError(file, cursor.where(), "invalid list length for " + property.name);
        }
        const bool corners =
            is_face && (property.name == "vertex_indices" || property.name == "vertex_index");
        for (std::size_t k = 0; k < static_cast<std::size_t>(length); ++k) {
          const double item = number(element, i, property, false);
          if (corners && (item < 0 || item >= static_cast<double>(header.vertices) ||
                          item != std::floor(item))) {
            throw ParseError(file, cursor.where(),
                             "face " + std::to_string(i) + " refers to vertex " +
                                 std::to_string(static_cast<long long>(item)) + " (valid: 0.." +
                                 std::to_string(header.vertices == 0 ? 0 : header.vertices - 1) +
                                 ")");
          }
        }
      }
    }
  }
  const std::string_view extra = next();
  if (!extra.empty()) {
    throw ParseError(
        file, cursor.where(),
        "unexpected " + quoted(extra) + " after the last element the header announces");
  }
}

}  // namespace

TriangleMesh read_ply(const std::filesystem::path& path) {
  const std::string file = display_name(path);
  const std::string bytes = load_file(path);
  LineCursor cursor(bytes);
  const PlyHeader header = read_header(file, cursor);
  if (header.ascii) check_ascii_body(file, header, cursor);

  std::ifstream stream(path, std::ios::binary);
  if (!stream) throw IoError(file + ": cannot open: " + std::strerror(errno));
  RecordingImporter importer;
  om::IO::Options options;
  // The stream overload lets us pick the reader ourselves, so "MESH.PLY" and
  // names without the extension work too.
  if (!om::IO::IOManager().read(stream, ".ply", importer, options)) {
    throw ParseError(file, "after the header (line " + std::to_string(header.end_line) + ")",
                     "not a readable PLY file (OpenMesh could not read its data)");
  }
  if (importer.positions.size() != header.vertices) {
    throw ParseError(file, "vertex " + std::to_string(importer.positions.size()),
                     "the header announces " + std::to_string(header.vertices) +
                         " vertices but only " + std::to_string(importer.positions.size()) +
                         " could be read");
  }
  if (importer.faces.size() != header.faces) {
    throw ParseError(file, "face " + std::to_string(importer.faces.size()),
                     "the header announces " + std::to_string(header.faces) + " faces but only " +
                         std::to_string(importer.faces.size()) + " could be read");
  }

  TriangleMesh mesh;
  mesh.positions = std::move(importer.positions);
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    if (!mesh.positions[v].allFinite()) {
      throw ParseError(file, "vertex " + std::to_string(v), "coordinate is not finite");
    }
  }
  std::vector<std::uint32_t> polygon;
  for (std::size_t f = 0; f < importer.faces.size(); ++f) {
    const std::vector<int>& corners = importer.faces[f];
    if (corners.size() < 3) {
      throw ParseError(file, "face " + std::to_string(f),
                       "face has " + std::to_string(corners.size()) + " vertices, needs 3");
    }
    polygon.clear();
    for (const int index : corners) {
      if (index < 0 || static_cast<std::size_t>(index) >= mesh.positions.size()) {
        throw ParseError(file, "face " + std::to_string(f),
                         "vertex index " + std::to_string(index) + " is out of range (0.." +
                             std::to_string(mesh.positions.size() - 1) + ")");
      }
      polygon.push_back(static_cast<std::uint32_t>(index));
    }
    add_fan(polygon, mesh.triangles);
  }
  require_triangles(path, mesh);
  return mesh;
}

}  // namespace shotpaint
