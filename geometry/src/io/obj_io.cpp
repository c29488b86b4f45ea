#include <string>
#include <string_view>
#include <vector>

#include "mesh_reader_support.h"
#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/io/mesh_io.h"

namespace shotpaint {
namespace {

using namespace mesh_reading;

// One corner of an `f` line: "7", "7/3", "7/3/2" or "7//2". Only the vertex
// index matters to us; a negative one counts back from the last vertex read.
std::uint32_t parse_corner(std::string_view word, std::size_t vertex_count, LineCursor& cursor,
                           const std::string& file) {
  const std::string_view index_text = word.substr(0, word.find('/'));
  long long index = 0;
  if (!parse_long(index_text, index)) {
    throw ParseError(file, cursor.where(), "expected a vertex index, found " + quoted(word));
  }
  const long long count = static_cast<long long>(vertex_count);
  const long long zero_based = index > 0 ? index - 1 : count + index;
  if (index == 0 || zero_based < 0 || zero_based >= count) {
    throw ParseError(file, cursor.where(),
                     "vertex index " + std::to_string(index) + " is out of range (" +
                         std::to_string(vertex_count) + " vertices defined so far)");
  }
  return static_cast<std::uint32_t>(zero_based);
}

}  // namespace

TriangleMesh read_obj(const std::filesystem::path& path) {
  const std::string file = display_name(path);
  const std::string text = load_file(path);
  LineCursor cursor(text);
  TriangleMesh mesh;
  std::vector<std::uint32_t> polygon;
  while (cursor.next_line()) {
    const std::string_view keyword = cursor.next_word();
    if (keyword == "v") {
      // Extra values (w, or the vertex colours some scanners write) are ignored.
      mesh.positions.push_back(read_point(cursor, file));
    } else if (keyword == "f") {
      polygon.clear();
      for (std::string_view word = cursor.next_word(); !word.empty(); word = cursor.next_word()) {
        polygon.push_back(parse_corner(word, mesh.positions.size(), cursor, file));
      }
      if (polygon.size() < 3) {
        throw ParseError(file, cursor.where(),
                         "face has " + std::to_string(polygon.size()) + " vertices, needs 3");
      }
      add_fan(polygon, mesh.triangles);
    }
    // Everything else (vt, vn, usemtl, mtllib, o, g, s, l, comments) carries
    // nothing a painted solid needs.
  }
  require_triangles(path, mesh);
  return mesh;
}

}  // namespace shotpaint
