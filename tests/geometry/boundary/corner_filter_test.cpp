#include "shotpaint/geometry/boundary/corner_filter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "geometry/paint_test_meshes.h"
#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/paint/painted_mesh.h"

namespace shotpaint {
namespace {

// test::flat_grid(n, ...) has two triangles per cell (i, j): the lower-right one
// (i,j) (i+1,j) (i+1,j+1) with 90 degrees at (i+1,j), then the upper-left one
// (i,j) (i+1,j+1) (i,j+1) with 90 degrees at (i,j+1). Roots are leaves here.
NodeId lower(int n, int i, int j) { return static_cast<NodeId>(2 * (j * n + i)); }
NodeId upper(int n, int i, int j) { return lower(n, i, j) + 1; }

// Equilateral triangles on a parallelogram of n x n lattice cells: per cell an
// "up" triangle (i,j) (i+1,j) (i,j+1) and a "down" one (i+1,j) (i+1,j+1) (i,j+1).
TriangleMesh triangle_lattice(int n) {
  TriangleMesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) m.positions.emplace_back(i + 0.5 * j, j * std::sqrt(3.0) / 2, 0.0);
  auto id = [n](int i, int j) { return static_cast<std::uint32_t>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      m.triangles.push_back({id(i, j), id(i + 1, j), id(i, j + 1)});
      m.triangles.push_back({id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  }
  return m;
}

std::vector<NodeId> live_leaves(const SubdivisionForest& f) {
  std::vector<NodeId> out;
  for (NodeId id = 0; id < f.node_capacity(); ++id)
    if (f.node(id).alive && f.node(id).is_leaf()) out.push_back(id);
  return out;
}

std::map<NodeId, Material> materials_of(const SubdivisionForest& f) {
  std::map<NodeId, Material> out;
  for (NodeId id : live_leaves(f)) out[id] = f.node(id).material;
  return out;
}

Vec3 centroid(const SubdivisionForest& f, NodeId id) {
  const auto c = f.corners(id);
  return (c[0] + c[1] + c[2]) / 3.0;
}

// Angle at p of the triangle p, q, r in degrees (acos, unlike the filter's atan2).
double angle_deg(const Vec3& p, const Vec3& q, const Vec3& r) {
  const Vec3 u = (q - p).normalized(), v = (r - p).normalized();
  return std::acos(std::clamp(u.dot(v), -1.0, 1.0)) * 180.0 / M_PI;
}

// Counts the sharp tips left, from edge adjacency rebuilt from vertex ids
// (not from the forest's neighbour links the filter uses).
std::size_t count_sharp_tips(const SubdivisionForest& f, double threshold) {
  std::map<std::pair<VertexId, VertexId>, std::vector<NodeId>> edges;
  const std::vector<NodeId> leaves = live_leaves(f);
  for (NodeId id : leaves) {
    const auto& v = f.node(id).v;
    for (int j = 0; j < 3; ++j) edges[std::minmax(v[j], v[(j + 1) % 3])].push_back(id);
  }
  auto material_across = [&](NodeId id, VertexId a, VertexId b) -> int {
    const auto& users = edges.at(std::minmax(a, b));
    if (users.size() != 2) return -1;
    const NodeId other = users[0] == id ? users[1] : users[0];
    const Material m = f.node(other).material;
    return m == f.node(id).material ? -1 : m;
  };
  std::size_t tips = 0;
  for (NodeId id : leaves) {
    const auto& v = f.node(id).v;
    for (int i = 0; i < 3; ++i) {
      const VertexId a = v[i], b = v[(i + 1) % 3], c = v[(i + 2) % 3];
      const int m1 = material_across(id, a, b), m2 = material_across(id, c, a);
      if (m1 < 0 || m1 != m2) continue;
      if (angle_deg(f.position(a), f.position(b), f.position(c)) < threshold) {
        ++tips;
        break;
      }
    }
  }
  return tips;
}

// Vertices whose incident leaves carry more than one material.
std::set<VertexId> boundary_vertices(const SubdivisionForest& f) {
  std::map<VertexId, std::set<Material>> seen;
  for (NodeId id : live_leaves(f))
    for (VertexId v : f.node(id).v) seen[v].insert(f.node(id).material);
  std::set<VertexId> out;
  for (const auto& [v, ms] : seen)
    if (ms.size() > 1) out.insert(v);
  return out;
}

// 6 x 6 grid with the cells of rows 0..2 painted 1: a straight boundary at y = 3.
SubdivisionForest half_painted_grid(int n = 6) {
  SubdivisionForest f(test::flat_grid(n, n));
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < n; ++i) {
      f.set_material(lower(n, i, j), 1);
      f.set_material(upper(n, i, j), 1);
    }
  return f;
}

// Leaves strictly below the diagonal y = x painted 1: a straight diagonal boundary.
SubdivisionForest diagonal_painted_grid(int n = 6) {
  SubdivisionForest f(test::flat_grid(n, n));
  for (NodeId id : live_leaves(f)) {
    const Vec3 c = centroid(f, id);
    if (c.x() > c.y()) f.set_material(id, 1);
  }
  return f;
}

TEST(CornerFilter, RevertsAPaintedTipStickingOutOfAStraightBoundary) {
  SubdivisionForest f = half_painted_grid();
  const auto straight = materials_of(f);
  f.set_material(lower(6, 2, 3), 1);  // tip at (3, 4), 45 degrees
  ASSERT_EQ(count_sharp_tips(f, 135.0), 1u);
  const CornerFilterResult r = filter_sharp_corners(f);
  EXPECT_EQ(r.reverted, 1u);
  EXPECT_EQ(r.filled, 0u);
  EXPECT_EQ(f.node(lower(6, 2, 3)).material, 0);
  EXPECT_EQ(materials_of(f), straight);
}

TEST(CornerFilter, FillsAnUnpaintedNotchInAPaintedRegion) {
  SubdivisionForest f = half_painted_grid();
  const auto straight = materials_of(f);
  f.set_material(upper(6, 2, 2), 0);  // notch with its apex at (2, 2), 45 degrees
  const CornerFilterResult r = filter_sharp_corners(f);
  EXPECT_EQ(r.filled, 1u);
  EXPECT_EQ(r.reverted, 0u);
  EXPECT_EQ(f.node(upper(6, 2, 2)).material, 1);
  EXPECT_EQ(materials_of(f), straight);
}

TEST(CornerFilter, FillsAOneTriangleHoleAndRemovesAOneTriangleSpeck) {
  SubdivisionForest f = half_painted_grid();
  const auto straight = materials_of(f);
  f.set_material(lower(6, 3, 1), 0);  // hole deep inside the painted rows
  f.set_material(upper(6, 2, 4), 2);  // speck in the unpainted rows
  const CornerFilterResult r = filter_sharp_corners(f);
  EXPECT_EQ(r.filled, 1u);
  EXPECT_EQ(r.reverted, 1u);
  EXPECT_EQ(materials_of(f), straight);
}

TEST(CornerFilter, LeavesStraightBoundariesUntouched) {
  for (SubdivisionForest f : {half_painted_grid(), diagonal_painted_grid()}) {
    const auto before = materials_of(f);
    EditLog log;
    f.attach_log(&log);
    CornerFilterOptions options;
    options.threshold_degrees = 180.0;  // even the most eager threshold
    const CornerFilterResult r = filter_sharp_corners(f, options);
    EXPECT_EQ(r.reverted + r.filled, 0u);
    EXPECT_EQ(r.passes, 1u);
    EXPECT_TRUE(log.empty());
    EXPECT_EQ(materials_of(f), before);
  }
}

// One sharp corner whose angle the test measures from the positions.
struct Corner {
  const char* name;
  SubdivisionForest forest;
  NodeId tip_leaf;
  VertexId apex;
};

double measured_angle(const Corner& c) {
  const auto& v = c.forest.node(c.tip_leaf).v;
  for (int i = 0; i < 3; ++i) {
    if (v[i] != c.apex) continue;
    return angle_deg(c.forest.position(v[i]), c.forest.position(v[(i + 1) % 3]),
                     c.forest.position(v[(i + 2) % 3]));
  }
  ADD_FAILURE() << c.name << ": apex is not a corner of the tip leaf";
  return 0.0;
}

std::vector<Corner> sample_corners() {
  std::vector<Corner> out;
  {
    SubdivisionForest f = half_painted_grid();
    f.set_material(lower(6, 2, 3), 1);
    out.push_back({"45 degree tip", f, lower(6, 2, 3), static_cast<VertexId>(4 * 7 + 3)});
  }
  {
    SubdivisionForest f = diagonal_painted_grid();
    f.set_material(upper(6, 2, 2), 1);
    out.push_back({"90 degree tip", f, upper(6, 2, 2), static_cast<VertexId>(3 * 7 + 2)});
  }
  {
    // Rows 0..1 of the lattice painted, one "up" triangle of row 2 on top.
    const int n = 6;
    SubdivisionForest f(triangle_lattice(n));
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2 * n; ++i) f.set_material(static_cast<NodeId>(2 * n * j + i), 1);
    const NodeId up = static_cast<NodeId>(2 * (2 * n + 2));
    f.set_material(up, 1);
    out.push_back({"60 degree tip", f, up, static_cast<VertexId>(3 * (n + 1) + 2)});
  }
  return out;
}

TEST(CornerFilter, ThresholdDecidesOnEitherSideOfTheMeasuredAngle) {
  for (const Corner& c : sample_corners()) {
    const double angle = measured_angle(c);
    ASSERT_GT(angle, 31.0) << c.name;
    ASSERT_EQ(count_sharp_tips(c.forest, angle + 1.0), 1u) << c.name;
    for (double threshold : {30.0, angle - 1.0, angle - 1e-6, angle + 1e-6, angle + 1.0}) {
      SubdivisionForest f = c.forest;
      const Material before = f.node(c.tip_leaf).material;
      CornerFilterOptions options;
      options.threshold_degrees = threshold;
      const CornerFilterResult r = filter_sharp_corners(f, options);
      const bool caught = threshold > angle;
      EXPECT_EQ(r.reverted, caught ? 1u : 0u) << c.name << " at " << threshold;
      EXPECT_EQ(f.node(c.tip_leaf).material != before, caught) << c.name << " at " << threshold;
      EXPECT_EQ(count_sharp_tips(f, threshold), 0u) << c.name << " at " << threshold;
    }
  }
}

// Direction of every edge between two materials (leaf edges, each seen from
// both sides), unit length with a non-negative x.
std::vector<Vec3> boundary_directions(const SubdivisionForest& f) {
  std::vector<Vec3> out;
  for (NodeId id : live_leaves(f)) {
    const ForestNode& n = f.node(id);
    for (int j = 0; j < 3; ++j) {
      if (n.neighbor[j] == kNone || f.node(n.neighbor[j]).material == n.material) continue;
      Vec3 d = (f.position(n.v[(j + 1) % 3]) - f.position(n.v[j])).normalized();
      out.push_back(d.x() < 0 ? Vec3(-d) : d);
    }
  }
  return out;
}

TEST(CornerFilter, StaircaseBecomesAStraightDiagonal) {
  // Whole cells on and below the diagonal: a staircase of 90 degree tips and
  // 90 degree notches. Either kind removed leaves a line at 45 degrees.
  const int n = 8;
  SubdivisionForest f(test::flat_grid(n, n));
  for (int j = 0; j < n; ++j)
    for (int i = j; i < n; ++i) {
      f.set_material(lower(n, i, j), 1);
      f.set_material(upper(n, i, j), 1);
    }
  const auto before = materials_of(f);
  ASSERT_GT(count_sharp_tips(f, 135.0), static_cast<std::size_t>(n));
  const CornerFilterResult r = filter_sharp_corners(f);
  EXPECT_GE(r.passes, 2u);
  std::size_t changed = 0;
  for (const auto& [id, m] : materials_of(f)) changed += m != before.at(id);
  EXPECT_EQ(changed, r.reverted + r.filled);
  EXPECT_GE(changed, static_cast<std::size_t>(n - 2));  // one per step
  const std::vector<Vec3> directions = boundary_directions(f);
  ASSERT_GE(directions.size(), static_cast<std::size_t>(2 * (n - 1)));
  for (const Vec3& d : directions) EXPECT_NEAR(d.dot(Vec3(1, 1, 0).normalized()), 1.0, 1e-12);
  EXPECT_EQ(count_sharp_tips(f, 135.0), 0u);
  const CornerFilterResult again = filter_sharp_corners(f);  // stable
  EXPECT_EQ(again.reverted + again.filled, 0u);
}

// A one-cell-wide column of painted cells on a painted row: each pass exposes
// a new tip at the top of what is left, so the column goes over many passes.
SubdivisionForest spike_grid(int n, int height) {
  SubdivisionForest f = half_painted_grid(n);
  for (int j = 3; j < 3 + height; ++j) {
    f.set_material(lower(n, 3, j), 1);
    f.set_material(upper(n, 3, j), 1);
  }
  return f;
}

TEST(CornerFilter, RepeatsUntilStableAndHonoursMaxPasses) {
  const int n = 8, height = 4;
  SubdivisionForest full = spike_grid(n, height);
  const CornerFilterResult r = filter_sharp_corners(full);
  // The cells above the column's first one are eaten from the top, two leaves
  // a cell, one leaf a pass; the first cell is held by the notch beside it
  // being filled, which turns its corners into two-leaf ones.
  EXPECT_EQ(r.reverted, static_cast<std::size_t>(2 * (height - 1)));
  EXPECT_GT(r.passes, static_cast<std::size_t>(2 * (height - 1)));
  for (NodeId id : live_leaves(full)) {
    if (centroid(full, id).y() > 4.0) {
      EXPECT_EQ(full.node(id).material, 0) << id;
    }
    if (centroid(full, id).y() < 3.0) {
      EXPECT_EQ(full.node(id).material, 1) << id;
    }
  }
  EXPECT_EQ(count_sharp_tips(full, 135.0), 0u);
  const CornerFilterResult again = filter_sharp_corners(full);
  EXPECT_EQ(again.reverted + again.filled, 0u);
  EXPECT_EQ(again.passes, 1u);

  // Stopping early leaves work behind; a second run finishes it identically.
  SubdivisionForest partial = spike_grid(n, height);
  CornerFilterOptions one_pass;
  one_pass.max_passes = 1;
  const CornerFilterResult first = filter_sharp_corners(partial, one_pass);
  EXPECT_EQ(first.passes, 1u);
  EXPECT_GT(first.reverted, 0u);
  EXPECT_LT(first.reverted, r.reverted);
  EXPECT_GT(count_sharp_tips(partial, 135.0), 0u);
  const CornerFilterResult rest = filter_sharp_corners(partial);
  EXPECT_EQ(first.reverted + rest.reverted, r.reverted);
  EXPECT_EQ(first.filled + rest.filled, r.filled);
  EXPECT_EQ(materials_of(partial), materials_of(full));
}

TEST(CornerFilter, UsesTheMaterialAcrossAndSkipsJunctions) {
  // Rows 0..2 material 2, rows 3..5 material 3, and one leaf of material 2
  // sticking up into the 3 region with a 45 degree tip: it goes to 3.
  const int n = 6;
  SubdivisionForest f(test::flat_grid(n, n));
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      f.set_material(lower(n, i, j), j < 3 ? 2 : 3);
      f.set_material(upper(n, i, j), j < 3 ? 2 : 3);
    }
  f.set_material(lower(n, 1, 3), 2);
  // The same tip where columns 2.. of the upper rows are material 4 borders 3
  // on one edge and 4 on the other: no single surrounding material, so it stays.
  SubdivisionForest junction = f;
  for (int j = 3; j < n; ++j)
    for (int i = 2; i < n; ++i) {
      junction.set_material(lower(n, i, j), 4);
      junction.set_material(upper(n, i, j), 4);
    }

  const CornerFilterResult r = filter_sharp_corners(f);
  EXPECT_EQ(r.reverted, 1u);
  EXPECT_EQ(r.filled, 0u);
  EXPECT_EQ(f.node(lower(n, 1, 3)).material, 3);

  const auto before = materials_of(junction);
  ASSERT_EQ(count_sharp_tips(junction, 135.0), 0u);
  const CornerFilterResult rj = filter_sharp_corners(junction);
  EXPECT_EQ(rj.reverted + rj.filled, 0u);
  EXPECT_EQ(materials_of(junction), before);
}

TEST(CornerFilter, NeverChangesLeavesAwayFromTheBoundary) {
  // A refined painting with noise: strokes in three materials, then random
  // leaves recoloured so that specks, tips and notches appear everywhere.
  PaintedMesh mesh(test::flat_grid(6, 6.0));
  mesh.paint_stroke(Stroke{
      0, {test::sample_at(Vec3(2, 2, 0), 0.9, 1), test::sample_at(Vec3(3, 2.5, 0), 0.9, 1)}});
  mesh.paint_stroke(Stroke{1, {test::sample_at(Vec3(4, 4, 0), 0.7, 2)}});
  mesh.paint_stroke(Stroke{2, {test::sample_at(Vec3(1.5, 4.5, 0), 0.5, 3)}});
  SubdivisionForest f = mesh.forest();
  std::mt19937 rng(7);
  for (NodeId id : live_leaves(f))
    if (rng() % 25 == 0) f.set_material(id, static_cast<Material>(rng() % 4));

  const auto before = materials_of(f);
  const std::set<VertexId> boundary = boundary_vertices(f);
  ASSERT_GT(count_sharp_tips(f, 135.0), 10u);
  EditLog log;
  f.attach_log(&log);
  const CornerFilterResult r = filter_sharp_corners(f);
  f.attach_log(nullptr);
  EXPECT_GT(r.reverted + r.filled, 10u);
  EXPECT_EQ(log.size(), r.reverted + r.filled);
  EXPECT_EQ(count_sharp_tips(f, 135.0), 0u);

  std::size_t away = 0, changed = 0;
  for (const auto& [id, m] : before) {
    const auto& v = f.node(id).v;
    const bool on_boundary = boundary.count(v[0]) && boundary.count(v[1]) && boundary.count(v[2]);
    away += !on_boundary;
    if (f.node(id).material != m) {
      ++changed;
      EXPECT_TRUE(on_boundary) << "leaf " << id << " changed away from the boundary";
    }
  }
  EXPECT_GT(away, before.size() / 2);
  EXPECT_GT(changed, 0u);
  EXPECT_LE(changed, r.reverted + r.filled);  // a leaf may in principle change twice
  const CornerFilterResult again = filter_sharp_corners(f);
  EXPECT_EQ(again.reverted + again.filled, 0u);
}

TEST(CornerFilter, AttachedLogHoldsExactlyTheCountedEdits) {
  SubdivisionForest f = spike_grid(8, 3);
  f.set_material(lower(8, 5, 1), 0);  // a hole to fill too
  const SubdivisionForest original = f;
  EditLog log;
  f.attach_log(&log);
  const CornerFilterResult r = filter_sharp_corners(f);
  ASSERT_EQ(log.size(), r.reverted + r.filled);
  EXPECT_GT(r.reverted, 0u);
  EXPECT_GT(r.filled, 0u);
  std::size_t from_paint = 0;
  for (const ForestEdit& e : log) {
    EXPECT_EQ(e.kind, ForestEdit::Kind::kSetMaterial);
    EXPECT_NE(e.old_material, e.new_material);
    EXPECT_EQ(f.node(e.first).material, e.new_material);
    from_paint += e.old_material != 0;
  }
  EXPECT_EQ(from_paint, r.reverted);
  EXPECT_EQ(f.node(lower(8, 5, 1)).material, 1);  // the hole was filled
  f.attach_log(nullptr);
  for (auto it = log.rbegin(); it != log.rend(); ++it) f.apply_inverse(*it);
  EXPECT_EQ(materials_of(f), materials_of(original));
}

TEST(CornerFilter, RejectsInvalidOptions) {
  SubdivisionForest f = spike_grid(8, 2);
  const auto before = materials_of(f);
  for (double t : {0.0, -10.0, 180.5, std::nan(""), std::numeric_limits<double>::infinity()}) {
    CornerFilterOptions options;
    options.threshold_degrees = t;
    EXPECT_THROW(filter_sharp_corners(f, options), InvalidInputError) << t;
  }
  CornerFilterOptions no_passes;
  no_passes.max_passes = 0;
  EXPECT_THROW(filter_sharp_corners(f, no_passes), InvalidInputError);
  EXPECT_EQ(materials_of(f), before);
}

}  // namespace
}  // namespace shotpaint
