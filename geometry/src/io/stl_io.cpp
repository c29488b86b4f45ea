#include <Eigen/Geometry>
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>

#include "mesh_reader_support.h"
#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/io/atomic_file.h"
#include "shotpaint/geometry/io/mesh_io.h"

namespace shotpaint {
namespace {

using namespace mesh_reading;

constexpr std::size_t kHeaderBytes = 80;
constexpr std::size_t kPreambleBytes = 84;  // header + triangle count
constexpr std::size_t kFacetBytes = 50;     // normal, three corners, attribute word

struct PointHash {
  std::size_t operator()(const Vec3& p) const {
    std::uint64_t h = 0x9e3779b97f4a7c15ull;
    for (int k = 0; k < 3; ++k) {
      h ^= std::bit_cast<std::uint64_t>(p[k]) + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
    }
    return static_cast<std::size_t>(h);
  }
};

// STL repeats every corner in each facet; welding by exact position recovers
// the connectivity the rest of the kernel needs.
class VertexWelder {
 public:
  std::uint32_t add(Vec3 p) {
    // -0.0 and 0.0 are the same position but hash differently.
    p = p + Vec3::Zero();
    const auto [it, inserted] =
        index_.try_emplace(p, static_cast<std::uint32_t>(mesh_.positions.size()));
    if (inserted) mesh_.positions.push_back(p);
    return it->second;
  }
  void add_triangle(const Vec3& a, const Vec3& b, const Vec3& c) {
    mesh_.triangles.push_back({add(a), add(b), add(c)});
  }
  void reserve(std::size_t triangles) {
    mesh_.triangles.reserve(triangles);
    index_.reserve(triangles / 2 + 3);
  }
  TriangleMesh take() { return std::move(mesh_); }

 private:
  TriangleMesh mesh_;
  std::unordered_map<Vec3, std::uint32_t, PointHash> index_;
};

std::uint32_t load_u32_le(const unsigned char* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}

float load_f32_le(const unsigned char* p) { return std::bit_cast<float>(load_u32_le(p)); }

void store_u32_le(std::uint32_t v, char* out) {
  for (int k = 0; k < 4; ++k) out[k] = static_cast<char>((v >> (8 * k)) & 0xffu);
}

std::size_t binary_size_for(std::uint64_t count) { return kPreambleBytes + kFacetBytes * count; }

TriangleMesh parse_binary(const std::string& file, const std::string& bytes) {
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
  const std::uint32_t count = load_u32_le(data + kHeaderBytes);
  VertexWelder welder;
  welder.reserve(count);
  for (std::uint32_t t = 0; t < count; ++t) {
    const std::size_t facet = kPreambleBytes + kFacetBytes * std::size_t{t};
    Vec3 corner[3];
    for (int c = 0; c < 3; ++c) {
      for (int k = 0; k < 3; ++k) {
        // Corners follow the 12-byte normal, which we recompute and never read.
        const std::size_t offset = facet + 12 + 12 * static_cast<std::size_t>(c) + 4 * k;
        const float value = load_f32_le(data + offset);
        if (!std::isfinite(value)) {
          throw ParseError(file, "byte " + std::to_string(offset),
                           "triangle " + std::to_string(t) + " corner " + std::to_string(c) +
                               " has a non-finite coordinate");
        }
        corner[c][k] = value;
      }
    }
    welder.add_triangle(corner[0], corner[1], corner[2]);
  }
  return welder.take();
}

// Reads `solid` ... `endsolid` blocks; several solids in one file are merged.
TriangleMesh parse_ascii(const std::string& file, std::string_view text) {
  LineCursor cursor(text);
  VertexWelder welder;
  enum class State { kOutside, kInSolid, kInFacet, kInLoop, kAfterLoop };
  State state = State::kOutside;
  std::vector<Vec3> loop;
  bool saw_solid = false;

  const auto expect_word = [&](std::string_view expected) {
    const std::string_view word = cursor.next_word();
    if (word != expected) {
      throw ParseError(file, cursor.where(),
                       "expected '" + std::string(expected) + "', found " + quoted(word));
    }
  };
  const auto unexpected = [&](std::string_view word, const char* expected) {
    throw ParseError(file, cursor.where(),
                     std::string("expected ") + expected + ", found " + quoted(word));
  };

  while (cursor.next_line()) {
    const std::string_view keyword = cursor.next_word();
    if (keyword.empty()) continue;
    switch (state) {
      case State::kOutside:
        if (keyword != "solid") {
          unexpected(keyword, saw_solid ? "'solid' or the end of the file"
                                        : "'solid' (the file is neither binary nor ASCII STL)");
        }
        saw_solid = true;
        state = State::kInSolid;
        continue;  // the rest of the line is the solid's name
      case State::kInSolid:
        if (keyword == "endsolid") {
          state = State::kOutside;
          continue;  // optional name follows
        }
        if (keyword != "facet") unexpected(keyword, "'facet' or 'endsolid'");
        expect_word("normal");
        for (int k = 0; k < 3; ++k) {
          double ignored = 0.0;
          const std::string_view word = cursor.next_word();
          if (!parse_double(word, ignored)) {
            throw ParseError(file, cursor.where(),
                             "expected a normal component, found " + quoted(word));
          }
        }
        state = State::kInFacet;
        break;
      case State::kInFacet:
        if (keyword != "outer") unexpected(keyword, "'outer loop'");
        expect_word("loop");
        loop.clear();
        state = State::kInLoop;
        break;
      case State::kInLoop:
        if (keyword == "vertex") {
          loop.push_back(read_point(cursor, file));
          break;
        }
        if (keyword != "endloop") unexpected(keyword, "'vertex' or 'endloop'");
        if (loop.size() < 3) {
          throw ParseError(file, cursor.where(),
                           "facet has " + std::to_string(loop.size()) + " vertices, needs 3");
        }
        // Longer loops are not standard STL; fanning them keeps the file usable.
        for (std::size_t k = 1; k + 1 < loop.size(); ++k) {
          welder.add_triangle(loop[0], loop[k], loop[k + 1]);
        }
        state = State::kAfterLoop;
        break;
      case State::kAfterLoop:
        if (keyword != "endfacet") unexpected(keyword, "'endfacet'");
        state = State::kInSolid;
        break;
    }
    const std::string_view extra = cursor.next_word();
    if (!extra.empty()) {
      throw ParseError(file, cursor.where(), "unexpected " + quoted(extra) + " at end of line");
    }
  }
  if (state != State::kOutside) {
    throw ParseError(file, line_where(cursor.line_number()),
                     "file ends inside a solid (missing 'endsolid')");
  }
  return welder.take();
}

// Binary STL is full of control bytes no text file holds (its triangle count
// alone has a zero byte below 16M triangles); a look at the start is enough to
// decide which format's error the user should see. UTF-8 names stay text.
bool looks_like_text(std::string_view bytes) {
  const std::size_t n = std::min<std::size_t>(bytes.size(), 4096);
  for (std::size_t k = 0; k < n; ++k) {
    const auto c = static_cast<unsigned char>(bytes[k]);
    if (c < 0x20 && c != '\n' && c != '\r' && c != '\t' && c != '\f' && c != '\v') return false;
    if (c == 0x7f) return false;
  }
  return true;
}

}  // namespace

TriangleMesh read_stl(const std::filesystem::path& path) {
  const std::string file = display_name(path);
  const std::string bytes = load_file(path);

  std::optional<std::uint64_t> announced;
  if (bytes.size() >= kPreambleBytes) {
    announced = load_u32_le(reinterpret_cast<const unsigned char*>(bytes.data()) + kHeaderBytes);
  }
  // The size test alone decides: binary headers may well begin with "solid".
  if (announced && bytes.size() == binary_size_for(*announced)) {
    TriangleMesh mesh = parse_binary(file, bytes);
    require_triangles(path, mesh);
    return mesh;
  }

  if (looks_like_text(bytes)) {
    TriangleMesh mesh = parse_ascii(file, bytes);
    require_triangles(path, mesh);
    return mesh;
  }
  if (!announced) {
    throw ParseError(file, "byte " + std::to_string(bytes.size()),
                     "file is " + std::to_string(bytes.size()) +
                         " bytes, shorter than the 84-byte binary STL header");
  }
  const std::size_t expected = binary_size_for(*announced);
  throw ParseError(file, "byte " + std::to_string(std::min(bytes.size(), expected)),
                   "file is " + std::to_string(bytes.size()) + " bytes but its header announces " +
                       std::to_string(*announced) + " triangles (" + std::to_string(expected) +
                       " bytes)");
}

void write_stl(const std::filesystem::path& path, const TriangleMesh& mesh) {
  if (mesh.triangles.size() > 0xffffffffull) {
    throw InvalidInputError(path.string() + ": too many triangles for binary STL");
  }
  for (const Tri& t : mesh.triangles) {
    for (const std::uint32_t v : t) {
      if (v >= mesh.positions.size()) {
        throw InvalidInputError(path.string() + ": triangle refers to vertex " + std::to_string(v) +
                                " of " + std::to_string(mesh.positions.size()));
      }
    }
  }
  write_file_atomically(path, [&](const std::filesystem::path& temporary) {
    std::string buffer(binary_size_for(mesh.triangles.size()), '\0');
    const std::string_view title = "binary STL written by Shotpaint";
    std::memcpy(buffer.data(), title.data(), title.size());
    store_u32_le(static_cast<std::uint32_t>(mesh.triangles.size()), buffer.data() + kHeaderBytes);
    char* out = buffer.data() + kPreambleBytes;
    const auto put = [&out](double value) {
      store_u32_le(std::bit_cast<std::uint32_t>(static_cast<float>(value)), out);
      out += 4;
    };
    for (const Tri& t : mesh.triangles) {
      const Vec3& a = mesh.positions[t[0]];
      const Vec3& b = mesh.positions[t[1]];
      const Vec3& c = mesh.positions[t[2]];
      Vec3 n = (b - a).cross(c - a);
      const double length = n.norm();
      n = length > 0.0 ? Vec3(n / length) : Vec3::Zero();
      const Vec3* const fields[] = {&n, &a, &b, &c};
      for (const Vec3* p : fields) {
        for (int k = 0; k < 3; ++k) put((*p)[k]);
      }
      out += 2;  // attribute byte count, zero
    }
    std::ofstream stream(temporary, std::ios::binary | std::ios::trunc);
    if (!stream) throw IoError(path.string() + ": cannot write: " + std::strerror(errno));
    stream.write(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    stream.close();
    if (!stream) throw IoError(path.string() + ": cannot write: " + std::strerror(errno));
  });
}

}  // namespace shotpaint
