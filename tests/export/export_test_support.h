// Helpers the export tests share: scratch folders and files under
// SHOTPAINT_TEST_TMP, small meshes built in code, and our own measures of a
// mesh (independent of OCCT's and CGAL's), so that no test trusts the code it
// tests to check itself. Plain C++: no OCCT or CGAL headers here.
#pragma once

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <string>
#include <utility>

#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/paint/leaf_mesh.h"
#include "shotpaint/geometry/triangle_mesh.h"

namespace shotpaint::test {

// ---- Scratch files -----------------------------------------------------------

// SHOTPAINT_TEST_TMP/name, for a file the test writes.
inline std::filesystem::path scratch(const std::string& name) {
  return std::filesystem::path(SHOTPAINT_TEST_TMP) / name;
}

// An empty folder SHOTPAINT_TEST_TMP/name (emptied if it was there). Start
// `name` with the test file's name: ctest may run tests side by side.
inline std::filesystem::path fresh_folder(const std::string& name) {
  const std::filesystem::path folder = scratch(name);
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder);
  return folder;
}

// How many files and folders `folder` holds (not counting deeper ones).
inline std::size_t entry_count(const std::filesystem::path& folder) {
  return static_cast<std::size_t>(std::distance(std::filesystem::directory_iterator(folder),
                                                std::filesystem::directory_iterator()));
}

// The bytes of `path`; empty when it cannot be read.
inline std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

// The message of the E (a shotpaint::Error) that `f` throws, or "(no
// error)"; any other exception goes on up and fails the test.
template <class E = Error, class F>
std::string message_of(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  return "(no error)";
}

// ---- Meshes ------------------------------------------------------------------

// Axis-aligned box [origin, origin + size], outward: corner k has x = bit 0,
// y = bit 1, z = bit 2.
inline TriangleMesh make_box(const Vec3& origin, const Vec3& size) {
  TriangleMesh mesh;
  for (int k = 0; k < 8; ++k) {
    mesh.positions.push_back(origin + Vec3(k & 1, (k >> 1) & 1, (k >> 2) & 1).cwiseProduct(size));
  }
  mesh.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                    {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return mesh;
}

// A tetrahedron with coordinates that have no short decimal form, outward.
inline TriangleMesh make_tetrahedron() {
  TriangleMesh mesh;
  mesh.positions = {Vec3(0.1, 1.0 / 3.0, -2.0 / 7.0), Vec3(std::sqrt(2.0), 0.2, 0.0),
                    Vec3(0.3, std::sqrt(3.0), 1e-7), Vec3(0.5, 0.6, std::acos(-1.0))};
  mesh.triangles = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {2, 0, 3}};
  return mesh;
}

// ---- Measures ----------------------------------------------------------------

// How many directed edges break "closed and consistently oriented": each
// directed edge once, its reverse once. 0 for a closed, oriented mesh.
inline std::size_t unpaired_edges(const TriangleMesh& m) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  for (const Tri& t : m.triangles) {
    for (int j = 0; j < 3; ++j) ++directed[{t[j], t[(j + 1) % 3]}];
  }
  std::size_t bad = 0;
  for (const auto& [e, n] : directed) {
    const auto back = directed.find({e.second, e.first});
    if (n != 1 || back == directed.end() || back->second != 1) ++bad;
  }
  return bad;
}

// The volume enclosed, positive when the triangles face outward.
inline double signed_volume(const TriangleMesh& m) {
  double v = 0.0;
  for (const Tri& t : m.triangles) {
    v += m.positions[t[0]].dot(m.positions[t[1]].cross(m.positions[t[2]])) / 6.0;
  }
  return v;
}

// The area of the leaves painted with material `m`.
inline double painted_area(const LeafMesh& leaves, Material m) {
  double area = 0.0;
  for (std::size_t i = 0; i < leaves.mesh.triangles.size(); ++i) {
    if (leaves.materials[i] != m) continue;
    const Tri& t = leaves.mesh.triangles[i];
    const auto& p = leaves.mesh.positions;
    area += 0.5 * (p[t[1]] - p[t[0]]).cross(p[t[2]] - p[t[0]]).norm();
  }
  return area;
}

}  // namespace shotpaint::test
