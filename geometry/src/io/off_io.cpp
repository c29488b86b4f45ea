#include <algorithm>
#include <string>
#include <string_view>
#include <vector>

#include "mesh_reader_support.h"
#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/io/mesh_io.h"

namespace shotpaint {
namespace {

using namespace mesh_reading;

// Moves to the next line holding data: OFF allows blank lines and '#' comments
// anywhere. Returns the line's first word, empty at the end of the file.
std::string_view next_data_line(LineCursor& cursor) {
  while (cursor.next_line()) {
    const std::string_view first = cursor.next_word();
    if (!first.empty() && first.front() != '#') return first;
  }
  return {};
}

std::size_t parse_count(std::string_view word, LineCursor& cursor, const std::string& file,
                        const char* what) {
  long long value = 0;
  if (!parse_long(word, value) || value < 0) {
    throw ParseError(file, cursor.where(),
                     std::string("expected the number of ") + what + ", found " + quoted(word));
  }
  return static_cast<std::size_t>(value);
}

}  // namespace

TriangleMesh read_off(const std::filesystem::path& path) {
  const std::string file = display_name(path);
  const std::string text = load_file(path);
  LineCursor cursor(text);

  // Header keyword: the optional prefixes (C, N, ST, 4, n) only add values
  // after x y z on each vertex line, which the vertex loop ignores.
  std::string_view word = next_data_line(cursor);
  const bool is_off = word.size() >= 3 && word.substr(word.size() - 3) == "OFF";
  if (!is_off) {
    throw ParseError(file, cursor.line_number() == 0 ? "line 1" : cursor.where(),
                     "expected the 'OFF' header, found " + quoted(word));
  }
  if (word.find('4') != std::string_view::npos || word.find('n') != std::string_view::npos) {
    throw ParseError(file, cursor.where(), "only 3D OFF files are supported");
  }
  // Counts may follow the keyword on the same line or stand on the next one.
  word = cursor.next_word();
  if (word == "BINARY") throw ParseError(file, cursor.where(), "binary OFF is not supported");
  if (word.empty()) word = next_data_line(cursor);
  if (word.empty()) {
    throw ParseError(file, line_where(cursor.line_number() + 1),
                     "file ends before the vertex and face counts");
  }
  const std::size_t vertex_count = parse_count(word, cursor, file, "vertices");
  const std::size_t face_count = parse_count(cursor.next_word(), cursor, file, "faces");

  TriangleMesh mesh;
  // A corrupt count must not turn into a huge allocation: each entry needs a line.
  mesh.positions.reserve(std::min(vertex_count, text.size() / 2));
  mesh.triangles.reserve(std::min(face_count, text.size() / 2));
  for (std::size_t v = 0; v < vertex_count; ++v) {
    if (next_data_line(cursor).empty()) {
      throw ParseError(file, line_where(cursor.line_number() + 1),
                       "file ends after " + std::to_string(v) + " of " +
                           std::to_string(vertex_count) + " vertices");
    }
    cursor.rewind_line();
    mesh.positions.push_back(read_point(cursor, file));
  }
  std::vector<std::uint32_t> polygon;
  for (std::size_t f = 0; f < face_count; ++f) {
    word = next_data_line(cursor);
    if (word.empty()) {
      throw ParseError(
          file, line_where(cursor.line_number() + 1),
          "file ends after " + std::to_string(f) + " of " + std::to_string(face_count) + " faces");
    }
    const std::size_t corners = parse_count(word, cursor, file, "face corners");
    if (corners < 3) {
      throw ParseError(file, cursor.where(),
                       "face has " + std::to_string(corners) + " vertices, needs 3");
    }
    polygon.clear();
    for (std::size_t c = 0; c < corners; ++c) {
      const std::string_view index_text = cursor.next_word();
      long long index = 0;
      if (!parse_long(index_text, index)) {
        throw ParseError(file, cursor.where(),
                         "expected a vertex index, found " + quoted(index_text));
      }
      if (index < 0 || static_cast<std::size_t>(index) >= vertex_count) {
        throw ParseError(file, cursor.where(),
                         "vertex index " + std::to_string(index) + " is out of range (0.." +
                             std::to_string(vertex_count - 1) + ")");
      }
      polygon.push_back(static_cast<std::uint32_t>(index));
    }
    // Anything after the indices is a face colour.
    add_fan(polygon, mesh.triangles);
  }
  require_triangles(path, mesh);
  return mesh;
}

}  // namespace shotpaint
