// Private to the mesh readers (stl_io, obj_io, off_io, ply_io, mesh_io): loading
// a file into memory, walking text line by line, and the checks every reader
// makes, so the readers share one wording for their errors.
#pragma once

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/triangle_mesh.h"

namespace shotpaint::mesh_reading {

inline std::string display_name(const std::filesystem::path& path) { return path.string(); }

// Whole file as bytes. Throws IoError "<file>: cannot open: <reason>".
inline std::string load_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw IoError(display_name(path) + ": cannot open: it is a folder");
  }
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int code = errno;
    throw IoError(display_name(path) +
                  ": cannot open: " + (code != 0 ? std::strerror(code) : "unknown error"));
  }
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw IoError(display_name(path) + ": cannot read: input error");
  return bytes;
}

inline std::string line_where(std::size_t line) { return "line " + std::to_string(line); }

// Splits text into lines (LF or CRLF) and lines into whitespace-separated
// words, counting lines from 1 for error messages.
class LineCursor {
 public:
  explicit LineCursor(std::string_view text) : text_(text) {}

  // Advances to the next line; false at the end of the text.
  bool next_line() {
    if (pos_ >= text_.size()) return false;
    const std::size_t end = text_.find('\n', pos_);
    const std::size_t stop = end == std::string_view::npos ? text_.size() : end;
    line_ = text_.substr(pos_, stop - pos_);
    if (!line_.empty() && line_.back() == '\r') line_.remove_suffix(1);
    pos_ = stop + 1;
    ++line_number_;
    word_pos_ = 0;
    return true;
  }

  // Next word of the current line; empty at the end of the line.
  std::string_view next_word() {
    while (word_pos_ < line_.size() && is_space(line_[word_pos_])) ++word_pos_;
    const std::size_t start = word_pos_;
    while (word_pos_ < line_.size() && !is_space(line_[word_pos_])) ++word_pos_;
    return line_.substr(start, word_pos_ - start);
  }

  // Back to the first word of the current line.
  void rewind_line() { word_pos_ = 0; }

  std::size_t line_number() const { return line_number_; }
  std::string where() const { return line_where(line_number_); }

 private:
  static bool is_space(char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
  }

  std::string_view text_;
  std::string_view line_;
  std::size_t pos_ = 0;
  std::size_t word_pos_ = 0;
  std::size_t line_number_ = 0;
};

// A decimal number occupying the whole word ("nan" and "inf" parse, and are
// rejected by require_finite so the message can say what is wrong).
inline bool parse_double(std::string_view word, double& value) {
  if (!word.empty() && word.front() == '+') word.remove_prefix(1);
  if (word.empty()) return false;
  const auto [end, ec] = std::from_chars(word.data(), word.data() + word.size(), value);
  return ec == std::errc() && end == word.data() + word.size();
}

inline bool parse_long(std::string_view word, long long& value) {
  if (!word.empty() && word.front() == '+') word.remove_prefix(1);
  if (word.empty()) return false;
  const auto [end, ec] = std::from_chars(word.data(), word.data() + word.size(), value);
  return ec == std::errc() && end == word.data() + word.size();
}

inline std::string quoted(std::string_view word) {
  return word.empty() ? std::string("nothing") : "'" + std::string(word) + "'";
}

// Reads three coordinates from the cursor's line; ParseError at that line when
// one is missing, not a number, or not finite.
inline Vec3 read_point(LineCursor& cursor, const std::string& file) {
  Vec3 p;
  for (int k = 0; k < 3; ++k) {
    const std::string_view word = cursor.next_word();
    double value = 0.0;
    if (!parse_double(word, value)) {
      throw ParseError(file, cursor.where(), "expected a coordinate, found " + quoted(word));
    }
    if (!std::isfinite(value)) {
      throw ParseError(file, cursor.where(), "coordinate " + quoted(word) + " is not finite");
    }
    p[k] = value;
  }
  return p;
}

// Every reader ends with this: a file with no triangle is not a mesh.
inline void require_triangles(const std::filesystem::path& path, const TriangleMesh& mesh) {
  if (mesh.triangles.empty()) {
    throw TopologyError(display_name(path) + ": the mesh has no triangles");
  }
}

// Fan triangulation of a polygon given as vertex indices.
inline void add_fan(const std::vector<std::uint32_t>& polygon, std::vector<Tri>& triangles) {
  for (std::size_t k = 1; k + 1 < polygon.size(); ++k) {
    triangles.push_back({polygon[0], polygon[k], polygon[k + 1]});
  }
}

}  // namespace shotpaint::mesh_reading
