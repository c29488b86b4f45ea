#include "shotpaint/export/mesh_split/mesh_split.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <map>
#include <numbers>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include "export/export_test_support.h"
#include "shotpaint/geometry/boundary/curve_repaint.h"
#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/io/mesh_io.h"
#include "shotpaint/geometry/paint/painted_mesh.h"
#include "shotpaint/geometry/paint/triangle_bvh.h"

namespace shotpaint {
namespace {

LeafMesh as_leaf_mesh(TriangleMesh mesh) {
  LeafMesh leaves;
  leaves.materials.assign(mesh.triangles.size(), 0);
  leaves.base_of.resize(mesh.triangles.size());
  std::iota(leaves.base_of.begin(), leaves.base_of.end(), 0u);
  leaves.mesh = std::move(mesh);
  return leaves;
}

// The box [0, n * spacing] with grid squares on every face, welded, outward.
TriangleMesh make_grid_box(const std::array<int, 3>& n, const Vec3& origin = Vec3::Zero(),
                           double spacing = 1.0) {
  TriangleMesh mesh;
  std::map<std::array<int, 3>, std::uint32_t> index;
  auto vertex = [&](std::array<int, 3> c) {
    const auto [it, inserted] =
        index.try_emplace(c, static_cast<std::uint32_t>(mesh.positions.size()));
    if (inserted) mesh.positions.push_back(origin + spacing * Vec3(c[0], c[1], c[2]));
    return it->second;
  };
  for (int a = 0; a < 3; ++a) {
    const int b = (a + 1) % 3, c = (a + 2) % 3;
    for (int side : {0, n[a]}) {
      for (int i = 0; i < n[b]; ++i) {
        for (int j = 0; j < n[c]; ++j) {
          std::array<std::uint32_t, 4> q;
          const int corners[4][2] = {{i, j}, {i + 1, j}, {i + 1, j + 1}, {i, j + 1}};
          for (int k = 0; k < 4; ++k) {
            std::array<int, 3> p{};
            p[a] = side;
            p[b] = corners[k][0];
            p[c] = corners[k][1];
            q[k] = vertex(p);
          }
          // (b, c) counter-clockwise faces +a: right for the far side only.
          const bool far = side == n[a];
          mesh.triangles.push_back({q[0], q[far ? 1 : 2], q[far ? 2 : 1]});
          mesh.triangles.push_back({q[0], q[far ? 2 : 3], q[far ? 3 : 2]});
        }
      }
    }
  }
  return mesh;
}

// An icosahedron split `levels` times, on the sphere of `radius` around 0.
TriangleMesh make_icosphere(double radius, int levels) {
  const double g = (1.0 + std::sqrt(5.0)) / 2.0;
  TriangleMesh mesh;
  for (const Vec3& p : {Vec3(-1, g, 0), Vec3(1, g, 0), Vec3(-1, -g, 0), Vec3(1, -g, 0),
                        Vec3(0, -1, g), Vec3(0, 1, g), Vec3(0, -1, -g), Vec3(0, 1, -g),
                        Vec3(g, 0, -1), Vec3(g, 0, 1), Vec3(-g, 0, -1), Vec3(-g, 0, 1)})
    mesh.positions.push_back(radius * p.normalized());
  mesh.triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                    {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                    {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                    {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int level = 0; level < levels; ++level) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> middle;
    auto mid = [&](std::uint32_t a, std::uint32_t b) {
      const auto key = std::minmax(a, b);
      const auto [it, inserted] = middle.try_emplace({key.first, key.second}, 0u);
      if (inserted) {
        it->second = static_cast<std::uint32_t>(mesh.positions.size());
        mesh.positions.push_back(radius * (mesh.positions[a] + mesh.positions[b]).normalized());
      }
      return it->second;
    };
    std::vector<Tri> finer;
    for (const Tri& t : mesh.triangles) {
      const std::uint32_t ab = mid(t[0], t[1]), bc = mid(t[1], t[2]), ca = mid(t[2], t[0]);
      finer.insert(finer.end(), {{t[0], ab, ca}, {ab, t[1], bc}, {ca, bc, t[2]}, {ab, bc, ca}});
    }
    mesh.triangles = std::move(finer);
  }
  return mesh;
}

Vec3 centroid(const TriangleMesh& mesh, const Tri& t) {
  return (mesh.positions[t[0]] + mesh.positions[t[1]] + mesh.positions[t[2]]) / 3.0;
}

void paint_where(LeafMesh& leaves, Material m, const std::function<bool(const Vec3&)>& inside) {
  for (std::size_t i = 0; i < leaves.mesh.triangles.size(); ++i)
    if (inside(centroid(leaves.mesh, leaves.mesh.triangles[i]))) leaves.materials[i] = m;
}

// Our own measures, independent of CGAL's.
double signed_volume(const TriangleMesh& mesh) {
  double six = 0.0;
  for (const Tri& t : mesh.triangles)
    six += mesh.positions[t[0]].dot(mesh.positions[t[1]].cross(mesh.positions[t[2]]));
  return six / 6.0;
}

double painted_area(const LeafMesh& leaves, Material m) {
  double area = 0.0;
  for (std::size_t i = 0; i < leaves.mesh.triangles.size(); ++i) {
    if (leaves.materials[i] != m) continue;
    const Tri& t = leaves.mesh.triangles[i];
    const auto& p = leaves.mesh.positions;
    area += 0.5 * (p[t[1]] - p[t[0]]).cross(p[t[2]] - p[t[0]]).norm();
  }
  return area;
}

// Every directed edge has exactly one reverse: closed and consistently oriented.
bool edges_pair_up(const TriangleMesh& mesh) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> count;
  for (const Tri& t : mesh.triangles)
    for (int j = 0; j < 3; ++j) ++count[{t[j], t[(j + 1) % 3]}];
  for (const auto& [edge, n] : count) {
    if (n != 1) return false;
    const auto reverse = count.find({edge.second, edge.first});
    if (reverse == count.end() || reverse->second != 1) return false;
  }
  return !mesh.triangles.empty();
}

// What every split must satisfy; returns the bodies' volumes by name.
std::map<std::string, double> expect_sound(const MeshSplitResult& result, double input_volume) {
  std::map<std::string, double> volumes;
  EXPECT_EQ(result.bodies.size(), result.report.bodies.size());
  EXPECT_EQ(result.bodies.front().name, "substrate");
  EXPECT_EQ(result.bodies.front().material.id, 0);
  EXPECT_NEAR(result.report.input_volume, input_volume, 1e-9 * input_volume);
  double sum = 0.0;
  for (std::size_t i = 0; i < result.bodies.size() && i < result.report.bodies.size(); ++i) {
    const MeshBody& body = result.bodies[i];
    const BodyReport& report = result.report.bodies[i];
    EXPECT_EQ(report.name, body.name);
    EXPECT_TRUE(report.valid) << body.name;
    EXPECT_TRUE(report.closed) << body.name;
    EXPECT_TRUE(edges_pair_up(body.mesh)) << body.name;
    const double v = signed_volume(body.mesh);
    EXPECT_GT(v, 0.0) << body.name;
    EXPECT_NEAR(report.volume, v, 1e-9 * input_volume) << body.name;
    volumes[body.name] = v;
    sum += v;
  }
  EXPECT_LE(std::abs(sum - input_volume) / input_volume, 1e-4);
  EXPECT_LE(result.report.volume_sum_error, 1e-4);
  EXPECT_LE(result.report.overlap_volume, 1e-6 * input_volume);
  EXPECT_GE(result.report.overlap_volume, -1e-6 * input_volume);
  return volumes;
}

// The skin's vertices deep under the surface (the inner face's) lie at the
// thickness from the part's surface, within `tolerance` relative.
void expect_thickness(const MeshBody& skin_body, const TriangleMesh& part, double t,
                      double tolerance) {
  const TriangleBvh surface(part);
  std::size_t deep = 0;
  double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
  for (const Vec3& p : skin_body.mesh.positions) {
    const double d = surface.closest_point(p).distance;
    if (d < 0.5 * t) continue;
    ++deep;
    lo = std::min(lo, d);
    hi = std::max(hi, d);
  }
  EXPECT_GT(deep, 0u) << skin_body.name;
  EXPECT_GE(lo, (1.0 - tolerance) * t) << skin_body.name;
  EXPECT_LE(hi, (1.0 + tolerance) * t) << skin_body.name;
  std::printf("[ measured ] %s: %zu inner vertices at %.4f..%.4f t\n", skin_body.name.c_str(), deep,
              lo / t, hi / t);
}

SplitOptions skin(double t) {
  SplitOptions o;
  o.thickness = t;
  return o;
}
SplitOptions cut(const Vec3& d = Vec3::Zero()) {
  SplitOptions o;
  o.mode = SplitMode::kCut;
  o.direction = d;
  return o;
}

MaterialTable named_materials() {
  MaterialTable materials;
  materials.set({0, "PP substrate", {200, 200, 200}});
  materials.set({1, "TPE grip", {30, 90, 200}});
  materials.set({2, "S logo", {220, 40, 40}});
  return materials;
}

MeshSplitResult timed_split(const char* what, const LeafMesh& leaves,
                            const std::vector<SmoothBoundary>& curves,
                            const SplitOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  MeshSplitResult result = split_mesh(leaves, curves, named_materials(), options);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("[ measured ] %s: %zu triangles, %.3f s, volume error %.2e, overlap %.2e\n", what,
              leaves.mesh.triangles.size(), seconds, result.report.volume_sum_error,
              result.report.overlap_volume);
  return result;
}

// The top face's square [lo, hi]^2 at z = 4 as a closed curve, unit spaced,
// counter-clockwise seen from above (`clockwise` reverses it).
SmoothBoundary square_curve(int lo, int hi, Material left, Material right, bool clockwise = false) {
  SmoothBoundary curve;
  for (int x = lo; x < hi; ++x) curve.points.emplace_back(x, lo, 4);
  for (int y = lo; y < hi; ++y) curve.points.emplace_back(hi, y, 4);
  for (int x = hi; x > lo; --x) curve.points.emplace_back(x, hi, 4);
  for (int y = hi; y > lo; --y) curve.points.emplace_back(lo, y, 4);
  if (clockwise) std::reverse(curve.points.begin(), curve.points.end());
  curve.traced.closed = true;
  curve.traced.left = left;
  curve.traced.right = right;
  curve.traced.points = curve.points;
  return curve;
}

// On the top face (z = 4) within [x0, x1] x [y0, y1] (y as x when not given).
bool on_top_within(const Vec3& c, double x0, double x1, double y0 = -1, double y1 = -1) {
  if (y0 < 0) y0 = x0, y1 = x1;
  return c.z() > 3.99 && c.x() > x0 && c.x() < x1 && c.y() > y0 && c.y() < y1;
}

// The message of the InvalidInputError `f` throws.
template <class F>
std::string error_of(F&& f) {
  return test::message_of<InvalidInputError>(std::forward<F>(f));
}

TEST(MeshSplitSkin, SquarePatchOnBoxGivesAreaTimesThickness) {
  LeafMesh box = as_leaf_mesh(make_grid_box({10, 10, 4}));
  paint_where(box, 1, [](const Vec3& c) { return on_top_within(c, 3, 7); });
  const double area = painted_area(box, 1);
  ASSERT_NEAR(area, 16.0, 1e-12);
  const MeshSplitResult result = timed_split("box skin", box, {}, skin(0.5));
  ASSERT_EQ(result.bodies.size(), 2u);
  const auto volumes = expect_sound(result, 400.0);
  EXPECT_EQ(result.bodies[1].name, "TPE grip skin");
  EXPECT_EQ(result.bodies[1].material.id, 1);
  EXPECT_NEAR(result.report.bodies[1].volume, area * 0.5, 0.01 * area * 0.5);
  expect_thickness(result.bodies[1], box.mesh, 0.5, 1e-6);
  EXPECT_NEAR(volumes.at("substrate"), 400.0 - area * 0.5, 0.01 * area * 0.5);
  // The skin lies under the patch, its outer face on the part's surface.
  const Box3 skin_box = bounding_box(result.bodies[1].mesh);
  EXPECT_NEAR(skin_box.min.z(), 3.5, 1e-9);
  EXPECT_NEAR(skin_box.max.z(), 4.0, 1e-9);
  EXPECT_NEAR(skin_box.min.x(), 3.0, 1e-9);
  EXPECT_NEAR(skin_box.max.y(), 7.0, 1e-9);
}

TEST(MeshSplitSkin, NeighbouringMaterialsShareTheirWallWithoutOverlap) {
  LeafMesh box = as_leaf_mesh(make_grid_box({10, 10, 4}));
  paint_where(box, 1, [](const Vec3& c) { return on_top_within(c, 2, 5, 3, 7); });
  paint_where(box, 2, [](const Vec3& c) { return on_top_within(c, 5, 8, 3, 7); });
  const MeshSplitResult result = timed_split("box skin, two materials", box, {}, skin(0.5));
  ASSERT_EQ(result.bodies.size(), 3u);
  const auto volumes = expect_sound(result, 400.0);
  EXPECT_NEAR(volumes.at("TPE grip skin"), 6.0, 0.06);
  EXPECT_NEAR(volumes.at("S logo skin"), 6.0, 0.06);
  EXPECT_NEAR(bounding_box(result.bodies[1].mesh).max.x(), 5.0, 1e-9);
  EXPECT_NEAR(bounding_box(result.bodies[2].mesh).min.x(), 5.0, 1e-9);
}

TEST(MeshSplitSkin, PatchesOfOneMaterialMakeOneBody) {
  LeafMesh box = as_leaf_mesh(make_grid_box({10, 10, 4}));
  paint_where(box, 1,
              [](const Vec3& c) { return on_top_within(c, 1, 3) || on_top_within(c, 6, 9); });
  const MeshSplitResult result = timed_split("box skin, two patches", box, {}, skin(0.25));
  ASSERT_EQ(result.bodies.size(), 2u);
  const auto volumes = expect_sound(result, 400.0);
  EXPECT_NEAR(volumes.at("TPE grip skin"), (4.0 + 9.0) * 0.25, 0.01 * 13 * 0.25);
}

// Two patches near one edge whose skins would overlap under it: cut one
// after the other, the second only gets what the first left.
TEST(MeshSplitSkin, OverlappingPatchesOfOneMaterialAreCutInTurn) {
  LeafMesh box = as_leaf_mesh(make_grid_box({10, 10, 4}));
  paint_where(box, 1, [](const Vec3& c) {
    return c.y() > 3 && c.y() < 7 &&
           ((c.z() > 3.99 && c.x() > 7 && c.x() < 9) || (c.x() > 9.99 && c.z() > 1 && c.z() < 3));
  });
  const MeshSplitResult result = timed_split("box skin, overlapping patches", box, {}, skin(1.5));
  ASSERT_EQ(result.bodies.size(), 2u);
  const auto volumes = expect_sound(result, 400.0);
  // Two 2 x 4 x 1.5 slabs sharing a 0.5 x 0.5 x 4 prism.
  EXPECT_NEAR(volumes.at("TPE grip skin"), 2 * 12.0 - 1.0, 1e-6);
}

TEST(MeshSplitSkin, PatchAroundAConvexEdge) {
  LeafMesh box = as_leaf_mesh(make_grid_box({10, 10, 4}));
  paint_where(box, 1, [](const Vec3& c) {
    return c.y() > 3 && c.y() < 7 && ((c.z() > 3.99 && c.x() > 7) || (c.x() > 9.99 && c.z() > 2));
  });
  const MeshSplitResult result = timed_split("box skin around an edge", box, {}, skin(0.5));
  const auto volumes = expect_sound(result, 400.0);
  // The mitred offset keeps both faces at t: two slabs sharing a t x t
  // square prism along the 4-long edge.
  const double flat = painted_area(box, 1) * 0.5;
  EXPECT_NEAR(volumes.at("TPE grip skin"), flat - 0.5 * 0.5 * 4.0, 1e-6);
  expect_thickness(result.bodies[1], box.mesh, 0.5, 1e-6);
}

TEST(MeshSplitSkin, PatchAroundAConvexEdgeOfAFineMesh) {
  LeafMesh box = as_leaf_mesh(make_grid_box({40, 40, 16}, Vec3::Zero(), 0.25));
  paint_where(box, 1, [](const Vec3& c) {
    return c.y() > 3 && c.y() < 7 && ((c.z() > 3.99 && c.x() > 7) || (c.x() > 9.99 && c.z() > 2));
  });
  // Mitres would jump from the edge's vertices to their neighbours a quarter
  // apart and fold; the smoother mean normals thin the skin along the edge
  // (to cos 45 degrees at worst) but nowhere else.
  const MeshSplitResult result = timed_split("fine box skin around an edge", box, {}, skin(0.5));
  const auto volumes = expect_sound(result, 400.0);
  const double mitred = painted_area(box, 1) * 0.5 - 0.5 * 0.5 * 4.0;
  EXPECT_LT(volumes.at("TPE grip skin"), mitred);
  EXPECT_GT(volumes.at("TPE grip skin"), 0.9 * mitred);
  expect_thickness(result.bodies[1], box.mesh, 0.5, 0.3);
}

TEST(MeshSplitSkin, InsideOutMeshIsTurnedOutward) {
  TriangleMesh mesh = make_grid_box({10, 10, 4});
  for (Tri& t : mesh.triangles) std::swap(t[1], t[2]);
  LeafMesh box = as_leaf_mesh(mesh);
  paint_where(box, 1, [](const Vec3& c) { return on_top_within(c, 3, 7); });
  const MeshSplitResult result = split_mesh(box, {}, named_materials(), skin(0.5));
  const auto volumes = expect_sound(result, 400.0);
  EXPECT_NEAR(volumes.at("TPE grip skin"), 8.0, 0.08);
}

// A sphere's cap, offset along the (nearly radial) normals: the skin is the
// cone over the cap between radii R - t and R.
TEST(MeshSplitSkin, SphereCapMatchesTheShellSegment) {
  const double radius = 5.0, t = 0.5;
  LeafMesh sphere = as_leaf_mesh(make_icosphere(radius, 3));
  paint_where(sphere, 1, [](const Vec3& c) { return c.z() > 3.0; });
  double cone = 0.0;
  for (std::size_t i = 0; i < sphere.mesh.triangles.size(); ++i) {
    if (sphere.materials[i] != 1) continue;
    const Tri& tri = sphere.mesh.triangles[i];
    const auto& p = sphere.mesh.positions;
    cone += p[tri[0]].dot(p[tri[1]].cross(p[tri[2]])) / 6.0;
  }
  const double expected = cone * (1.0 - std::pow((radius - t) / radius, 3));
  const MeshSplitResult result = timed_split("icosphere skin", sphere, {}, skin(t));
  const auto volumes = expect_sound(result, signed_volume(sphere.mesh));
  EXPECT_NEAR(volumes.at("TPE grip skin"), expected, 0.01 * expected);
  expect_thickness(result.bodies[1], sphere.mesh, t, 0.02);
}

TEST(MeshSplitSkin, ThicknessBeyondTheCurvatureIsRefused) {
  LeafMesh sphere = as_leaf_mesh(make_icosphere(5.0, 2));
  paint_where(sphere, 1, [](const Vec3& c) { return c.z() > 0.0; });
  const std::string message =
      error_of([&] { split_mesh(sphere, {}, named_materials(), skin(6.0)); });
  EXPECT_NE(message.find("TPE grip"), std::string::npos) << message;
  EXPECT_NE(message.find("curvature"), std::string::npos) << message;
}

TEST(MeshSplitCut, SquareLoopCutsAPrismColumn) {
  LeafMesh box = as_leaf_mesh(make_grid_box({10, 10, 4}));
  paint_where(box, 1, [](const Vec3& c) { return on_top_within(c, 3, 7); });
  const MeshSplitResult result = timed_split("box cut", box, {square_curve(3, 7, 1, 0)}, cut());
  ASSERT_EQ(result.bodies.size(), 2u);
  const auto volumes = expect_sound(result, 400.0);
  EXPECT_EQ(result.bodies[1].name, "TPE grip (cut)");
  EXPECT_NEAR(volumes.at("TPE grip (cut)"), 64.0, 1e-9);
  const Box3 column = bounding_box(result.bodies[1].mesh);
  EXPECT_NEAR(column.min.z(), 0.0, 1e-9);
  EXPECT_NEAR(column.min.x(), 3.0, 1e-9);
  EXPECT_NEAR(column.max.x(), 7.0, 1e-9);
  // A given direction slants the column; by Cavalieri it holds as much.
  const MeshSplitResult slanted =
      split_mesh(box, {square_curve(3, 7, 1, 0)}, named_materials(), cut({0.3, 0, 1}));
  EXPECT_NEAR(expect_sound(slanted, 400.0).at("TPE grip (cut)"), 64.0, 1e-6);
  EXPECT_NEAR(bounding_box(slanted.bodies[1].mesh).min.x(), 3.0 - 0.3 * 4.0, 1e-6);
}

TEST(MeshSplitCut, HoleInARegionStaysSubstrate) {
  LeafMesh box = as_leaf_mesh(make_grid_box({10, 10, 4}));
  paint_where(box, 1,
              [](const Vec3& c) { return on_top_within(c, 2, 8) && !on_top_within(c, 4, 6); });
  // The hole's curve keeps the painted ring on its left: clockwise from above.
  const std::vector<SmoothBoundary> curves{square_curve(2, 8, 1, 0),
                                           square_curve(4, 6, 1, 0, true)};
  const MeshSplitResult result = timed_split("box cut with a hole", box, curves, cut());
  const auto volumes = expect_sound(result, 400.0);
  EXPECT_NEAR(volumes.at("TPE grip (cut)"), (36.0 - 4.0) * 4.0, 1e-6);
}

TEST(MeshSplitCut, RegionInsideARegionIsCutFirst) {
  LeafMesh box = as_leaf_mesh(make_grid_box({10, 10, 4}));
  paint_where(box, 1, [](const Vec3& c) { return on_top_within(c, 2, 8); });
  paint_where(box, 2, [](const Vec3& c) { return on_top_within(c, 4, 6); });
  const std::vector<SmoothBoundary> curves{square_curve(2, 8, 1, 0), square_curve(4, 6, 2, 1)};
  const MeshSplitResult result = timed_split("box cut, nested regions", box, curves, cut());
  ASSERT_EQ(result.bodies.size(), 3u);
  const auto volumes = expect_sound(result, 400.0);
  EXPECT_NEAR(volumes.at("TPE grip (cut)"), (36.0 - 4.0) * 4.0, 1e-6);
  EXPECT_NEAR(volumes.at("S logo (cut)"), 4.0 * 4.0, 1e-6);
}

TEST(MeshSplitCut, RegionAroundAnUnpaintedHoleTakesAllButItsColumn) {
  LeafMesh box = as_leaf_mesh(make_grid_box({10, 10, 4}));
  paint_where(box, 1, [](const Vec3& c) { return !on_top_within(c, 3, 7); });
  const MeshSplitResult result =
      split_mesh(box, {square_curve(3, 7, 1, 0, true)}, named_materials(), cut());
  const auto volumes = expect_sound(result, 400.0);
  EXPECT_NEAR(volumes.at("substrate"), 64.0, 1e-6);
  EXPECT_NEAR(volumes.at("TPE grip (cut)"), 400.0 - 64.0, 1e-6);
}

struct PaintedPart {
  LeafMesh painted;
  std::vector<SmoothBoundary> curves;
};

// One dab of `radius` at the surface point nearest `centre`, traced, smoothed
// and repainted to its curves: what the command line hands the split.
PaintedPart paint_dab(const TriangleMesh& mesh, const Vec3& centre, double radius) {
  PaintedMesh painter(mesh);
  StrokeSample dab;
  dab.position = painter.surface().closest_point(centre).point;
  dab.radius = radius;
  dab.material = 1;
  painter.paint_stroke(Stroke{0, {dab}});
  PaintedPart part;
  const LeafMesh leaves = extract_leaf_mesh(painter.forest());
  part.curves = smooth_boundaries(leaves, painter.surface());
  part.painted = repaint_to_curves(leaves, part.curves).mesh;
  return part;
}

TEST(MeshSplitCut, PaintedCapOnSphereThroughTheWholePipeline) {
  const double radius = 5.0;
  const PaintedPart part = paint_dab(make_icosphere(radius, 3), Vec3(0, 0, radius), 2.5);
  const std::vector<SmoothBoundary>& curves = part.curves;
  ASSERT_EQ(curves.size(), 1u);
  ASSERT_TRUE(curves[0].traced.closed);
  const LeafMesh& painted = part.painted;
  const double input = signed_volume(painted.mesh);

  const MeshSplitResult cut_result =
      timed_split("sphere cut (painted, repainted)", painted, curves, cut());
  const auto volumes = expect_sound(cut_result, input);
  // The column through a ball of radius R at radius a from the axis holds
  // 4/3 pi (R^3 - (R^2 - a^2)^(3/2)); the curve's radius varies a little.
  double a_min = std::numeric_limits<double>::infinity(), a_max = 0.0;
  for (const Vec3& p : curves[0].points) {
    a_min = std::min(a_min, std::hypot(p.x(), p.y()));
    a_max = std::max(a_max, std::hypot(p.x(), p.y()));
  }
  auto column = [&](double a) {
    return 4.0 / 3.0 * std::numbers::pi *
           (std::pow(radius, 3) - std::pow(radius * radius - a * a, 1.5));
  };
  EXPECT_GT(volumes.at("TPE grip (cut)"), 0.98 * column(a_min));
  EXPECT_LT(volumes.at("TPE grip (cut)"), column(a_max));

  const MeshSplitResult skin_result =
      timed_split("sphere skin (painted, repainted)", painted, curves, skin(0.3));
  const auto skin_volumes = expect_sound(skin_result, input);
  const double flat = painted_area(painted, 1) * 0.3;
  EXPECT_NEAR(skin_volumes.at("TPE grip skin"), flat * (1.0 - 0.3 / radius), 0.02 * flat);
  expect_thickness(skin_result.bodies[1], painted.mesh, 0.3, 0.02);
}

SplitOptions span() {
  SplitOptions o = cut();
  o.surface = CutSurface::kSpan;
  return o;
}

// The volume of the ball of `radius` above the plane at height h.
double cap_volume(double radius, double h) {
  const double depth = radius - h;
  return std::numbers::pi * depth * depth * (3.0 * radius - depth) / 3.0;
}

TEST(MeshSplitSpan, ASphereCapIsCutOffByTheSurfaceSpanningItsBorder) {
  const double radius = 5.0;
  const PaintedPart part = paint_dab(make_icosphere(radius, 4), Vec3(0, 0, radius), 4.0);
  ASSERT_EQ(part.curves.size(), 1u);
  const double input = signed_volume(part.painted.mesh);
  const MeshSplitResult result = timed_split("sphere span", part.painted, part.curves, span());
  const auto volumes = expect_sound(result, input);
  // The border is a circle at the height where the dab's sphere meets the
  // ball (within a leaf): the cap above its mean plane, as the span is
  // nearly that plane.
  double mean = 0.0;
  for (const Vec3& p : part.curves[0].points) mean += p.z();
  mean /= static_cast<double>(part.curves[0].points.size());
  EXPECT_NEAR(volumes.at("TPE grip (cut)"), cap_volume(radius, mean),
              0.03 * cap_volume(radius, mean));
  // The cut body holds the painted cap and the span below it, nothing else.
  EXPECT_NEAR(bounding_box(result.bodies[1].mesh).min.z(), mean, 0.3);
}

TEST(MeshSplitSpan, AutoSpansWhereNoSweepCuts) {
  // A cap reaching below the equator: seen along its mean normal (+z) the
  // painting reaches past its border, so the sweep took the border for a
  // hole and gave the region the ring outside the column (1.06 of 310). The
  // sweep's own check now finds the cap's top off the region's body, and
  // auto spans the border instead.
  const double radius = 5.0;
  const PaintedPart part = paint_dab(make_icosphere(radius, 4), Vec3(0, 0, radius), 8.0);
  ASSERT_EQ(part.curves.size(), 1u);
  std::vector<std::string> steps;
  SplitOptions o = cut();
  o.on_step = [&](const std::string& s) { steps.push_back(s); };
  const double input = signed_volume(part.painted.mesh);
  const MeshSplitResult result = split_mesh(part.painted, part.curves, named_materials(), o);
  const auto volumes = expect_sound(result, input);
  double mean = 0.0;
  for (const Vec3& p : part.curves[0].points) mean += p.z();
  mean /= static_cast<double>(part.curves[0].points.size());
  ASSERT_LT(mean, 0.0);
  EXPECT_NEAR(volumes.at("TPE grip (cut)"), cap_volume(radius, mean),
              0.03 * cap_volume(radius, mean));
  EXPECT_TRUE(std::any_of(steps.begin(), steps.end(), [](const std::string& s) {
    return s.find("spanning each region's border instead") != std::string::npos;
  }));
}

TEST(MeshSplitSpan, RegionsNoOneSurfaceClosesAreRefusedWithTheReason) {
  // A band round the box: two border loops.
  LeafMesh box = as_leaf_mesh(make_grid_box({10, 10, 4}));
  paint_where(box, 1, [](const Vec3& c) { return c.z() > 1.0 && c.z() < 3.0; });
  std::string m = error_of([&] { split_mesh(box, {}, named_materials(), span()); });
  EXPECT_NE(m.find("more than one border loop"), std::string::npos) << m;
  // Two regions that touch.
  LeafMesh two = as_leaf_mesh(make_grid_box({10, 10, 4}));
  paint_where(two, 1, [](const Vec3& c) { return on_top_within(c, 2, 5, 2, 8); });
  paint_where(two, 2, [](const Vec3& c) { return on_top_within(c, 5, 8, 2, 8); });
  m = error_of([&] { split_mesh(two, {}, named_materials(), span()); });
  EXPECT_NE(m.find("borders the S logo region"), std::string::npos) << m;
  // A square on the flat top is its own spanning surface.
  LeafMesh flat = as_leaf_mesh(make_grid_box({10, 10, 4}));
  paint_where(flat, 1, [](const Vec3& c) { return on_top_within(c, 3, 7); });
  m = error_of([&] { split_mesh(flat, {}, named_materials(), span()); });
  EXPECT_NE(m.find("cuts nothing off"), std::string::npos) << m;
}

TEST(MeshSplitInput, BadOptionsAreRefusedByName) {
  LeafMesh box = as_leaf_mesh(make_grid_box({10, 10, 4}));
  paint_where(box, 1, [](const Vec3& c) { return on_top_within(c, 3, 7); });
  for (double t : {0.0, -1.0, std::nan(""), std::numeric_limits<double>::infinity(), 4.0, 10.0}) {
    const std::string message = error_of([&] { split_mesh(box, {}, named_materials(), skin(t)); });
    EXPECT_NE(message.find("thickness"), std::string::npos) << t << ": " << message;
  }
  const std::string direction = error_of([&] {
    split_mesh(box, {square_curve(3, 7, 1, 0)}, named_materials(), cut({std::nan(""), 0, 1}));
  });
  EXPECT_NE(direction.find("direction"), std::string::npos) << direction;
  LeafMesh short_materials = box;
  short_materials.materials.pop_back();
  EXPECT_NE(error_of([&] {
              split_mesh(short_materials, {}, named_materials(), skin(0.5));
            }).find("materials"),
            std::string::npos);
}

TEST(MeshSplitInput, NothingOrEverythingPainted) {
  LeafMesh box = as_leaf_mesh(make_grid_box({10, 10, 4}));
  const std::string nothing = error_of([&] { split_mesh(box, {}, named_materials(), skin(0.5)); });
  EXPECT_NE(nothing.find("nothing is painted"), std::string::npos) << nothing;
  paint_where(box, 1, [](const Vec3&) { return true; });
  const std::string everything =
      error_of([&] { split_mesh(box, {}, named_materials(), skin(0.5)); });
  EXPECT_NE(everything.find("covers the whole part"), std::string::npos) << everything;
}

TEST(MeshSplitInput, SelfIntersectingMeshIsRefused) {
  TriangleMesh two = make_grid_box({4, 4, 4});
  const TriangleMesh other = make_grid_box({4, 4, 4}, Vec3(2.5, 2.5, 2.5));
  const auto offset = static_cast<std::uint32_t>(two.positions.size());
  two.positions.insert(two.positions.end(), other.positions.begin(), other.positions.end());
  for (const Tri& t : other.triangles)
    two.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  LeafMesh leaves = as_leaf_mesh(two);
  paint_where(leaves, 1, [](const Vec3& c) { return c.z() > 3.99 && c.z() < 4.01 && c.x() < 2; });
  const std::string message =
      error_of([&] { split_mesh(leaves, {}, named_materials(), skin(0.5)); });
  EXPECT_NE(message.find("self-intersects at"), std::string::npos) << message;
}

TEST(MeshSplitInput, OpenMeshDoesNotBoundAVolume) {
  TriangleMesh mesh = make_grid_box({10, 10, 4});
  std::vector<Tri> kept;
  for (const Tri& t : mesh.triangles)
    if (centroid(mesh, t).z() > 1e-9) kept.push_back(t);
  mesh.triangles = kept;
  LeafMesh leaves = as_leaf_mesh(mesh);
  paint_where(leaves, 1, [](const Vec3& c) { return on_top_within(c, 3, 7); });
  const std::string message =
      error_of([&] { split_mesh(leaves, {}, named_materials(), skin(0.5)); });
  EXPECT_NE(message.find("does not bound a volume"), std::string::npos) << message;
  EXPECT_NE(message.find("40 border edges"), std::string::npos) << message;
}

TEST(MeshSplitInput, CutNeedsClosedCurves) {
  LeafMesh box = as_leaf_mesh(make_grid_box({10, 10, 4}));
  paint_where(box, 1, [](const Vec3& c) { return on_top_within(c, 3, 7); });
  SmoothBoundary open = square_curve(3, 7, 1, 0);
  open.traced.closed = false;
  const std::string message = error_of([&] { split_mesh(box, {open}, named_materials(), cut()); });
  EXPECT_NE(message.find("closed"), std::string::npos) << message;
  EXPECT_NE(message.find("curve 0"), std::string::npos) << message;
  const std::string none = error_of([&] { split_mesh(box, {}, named_materials(), cut()); });
  EXPECT_NE(none.find("curves"), std::string::npos) << none;
}

// The highest vertex (along y) above the middle of the part: a place a dab
// can be cut straight down from (a horn tip could not: a tube along its axis
// only grazes its sides).
Vec3 top_of_middle(const TriangleMesh& mesh) {
  const Box3 box = bounding_box(mesh);
  const Vec3 middle = 0.5 * (box.min + box.max);
  Vec3 best = Vec3::Constant(-std::numeric_limits<double>::infinity());
  for (const Vec3& p : mesh.positions)
    if (std::hypot(p.x() - middle.x(), p.z() - middle.z()) < 0.05 * box.diagonal() &&
        p.y() > best.y())
      best = p;
  return best;
}

TEST(MeshSplitRealMesh, PaintedMeshesThroughThePipeline) {
  for (const char* name : {"spot.obj", "fandisk.obj", "rocker-arm.obj"}) {
    const TriangleMesh mesh = read_mesh(std::string(SHOTPAINT_MESH_DIR) + "/" + name);
    const double diagonal = bounding_box(mesh).diagonal();
    const PaintedPart part = paint_dab(mesh, top_of_middle(mesh), 0.04 * diagonal);
    const double input = signed_volume(part.painted.mesh);
    const double t = 0.005 * diagonal;
    const MeshSplitResult skinned =
        timed_split((std::string(name) + " skin").c_str(), part.painted, part.curves, skin(t));
    const auto volumes = expect_sound(skinned, input);
    expect_thickness(skinned.bodies[1], part.painted.mesh, t, 0.1);
    const double flat = painted_area(part.painted, 1) * t;
    EXPECT_NEAR(volumes.at("TPE grip skin"), flat, 0.15 * flat) << name;
    const MeshSplitResult cut_result =
        timed_split((std::string(name) + " cut").c_str(), part.painted, part.curves, cut());
    expect_sound(cut_result, input);
  }
}

TEST(MeshSplitRealMesh, ALargeDabOnAScanIsCutOffAlongTheSurfaceSpanningItsBorder) {
  // A dab of 0.3 of the diagonal over the cow's back: no sweep along the
  // region's mean normal cuts it, so auto spans its border, as span does.
  const TriangleMesh mesh = read_mesh(SHOTPAINT_MESH_DIR "/spot.obj");
  const double diagonal = bounding_box(mesh).diagonal();
  const PaintedPart part = paint_dab(mesh, top_of_middle(mesh), 0.3 * diagonal);
  const double input = signed_volume(part.painted.mesh);
  SplitOptions sweep = cut();
  sweep.surface = CutSurface::kSweep;
  std::string why;
  try {
    split_mesh(part.painted, part.curves, named_materials(), sweep);
  } catch (const Error& e) {
    why = e.what();
  }
  EXPECT_NE(why.find("cut of 'TPE grip'"), std::string::npos) << why;
  std::printf("[ measured ] spot, large dab, sweep: %s\n", why.c_str());
  const MeshSplitResult automatic =
      timed_split("spot, large dab, auto", part.painted, part.curves, cut());
  const MeshSplitResult spanned =
      timed_split("spot, large dab, span", part.painted, part.curves, span());
  const double cap = expect_sound(spanned, input).at("TPE grip (cut)");
  EXPECT_DOUBLE_EQ(expect_sound(automatic, input).at("TPE grip (cut)"), cap);
  std::printf("[ measured ] spot, large dab: the cap %.4f of %.4f\n", cap, input);
  // The cap is the painted surface and the span under it: a share of the
  // cow, over its back (up is +y), reaching to the dab's top and not down
  // to the cow's feet.
  EXPECT_GT(cap, 0.05 * input);
  EXPECT_LT(cap, 0.6 * input);
  const Box3 body = bounding_box(spanned.bodies[1].mesh), cow = bounding_box(mesh);
  EXPECT_GE(body.max.y(), top_of_middle(mesh).y() - 1e-3 * diagonal);
  EXPECT_GT(body.min.y(), cow.min.y() + 0.1 * (cow.max.y() - cow.min.y()));
}

TEST(MeshSplitRealMesh, BunnyWithHolesIsRefused) {
  LeafMesh bunny = as_leaf_mesh(read_mesh(SHOTPAINT_MESH_DIR "/stanford-bunny.obj"));
  for (std::size_t i = 0; i < 200; ++i) bunny.materials[i] = 1;
  const std::string message =
      error_of([&] { split_mesh(bunny, {}, named_materials(), skin(0.002)); });
  EXPECT_NE(message.find("does not bound a volume"), std::string::npos) << message;
}

TEST(MeshSplitRealMesh, SpotSkin) {
  LeafMesh spot = as_leaf_mesh(read_mesh(SHOTPAINT_MESH_DIR "/spot.obj"));
  const Box3 box = bounding_box(spot.mesh);
  // A patch on the cow's back: every triangle near its highest middle vertex.
  const Vec3 centre = top_of_middle(spot.mesh);
  const double reach = 0.1 * box.diagonal();
  paint_where(spot, 1, [&](const Vec3& c) { return (c - centre).norm() < reach; });
  const double t = 0.002 * box.diagonal();
  const MeshSplitResult result = timed_split("spot skin", spot, {}, skin(t));
  const auto volumes = expect_sound(result, signed_volume(spot.mesh));
  const double flat = painted_area(spot, 1) * t;
  EXPECT_NEAR(volumes.at("TPE grip skin"), flat, 0.05 * flat);
  expect_thickness(result.bodies[1], spot.mesh, t, 0.08);
}

}  // namespace
}  // namespace shotpaint
