#include "shotpaint/geometry/boundary/boundary_trim.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include "geometry/paint_test_meshes.h"
#include "shotpaint/geometry/boundary/boundary_trace.h"
#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/paint/leaf_mesh.h"
#include "shotpaint/geometry/paint/painted_mesh.h"

namespace shotpaint {
namespace {

constexpr double kEdge = 0.01;  // d' of the trims; the grid's cells are 0.05

Vec3 centroid(const SubdivisionForest& f, NodeId id) {
  const auto c = f.corners(id);
  return (c[0] + c[1] + c[2]) / 3.0;
}

template <class F>
void for_each_live_leaf(const SubdivisionForest& f, F&& visit) {
  for (NodeId root = 0; root < f.base_triangle_count(); ++root) f.for_each_leaf(root, visit);
}

// Paints material `m` on every base triangle whose centroid lies in the
// axis-aligned square [lo, hi]^2 (of the z = 0 grid).
void paint_square(SubdivisionForest& f, double lo, double hi, Material m) {
  for (NodeId root = 0; root < f.base_triangle_count(); ++root) {
    const Vec3 c = centroid(f, root);
    if (c.x() > lo && c.x() < hi && c.y() > lo && c.y() < hi) f.set_material(root, m);
  }
}

double area_of(const SubdivisionForest& f, Material m) {
  double area = 0.0;
  for_each_live_leaf(f, [&](NodeId id) {
    if (f.node(id).material == m) area += f.area(id);
  });
  return area;
}

Material material_at(const SubdivisionForest& f, const TriangleBvh& bvh, const Vec3& p) {
  const SurfaceHit hit = bvh.closest_point(p);
  return f.node(f.locate_leaf(hit.triangle, hit.point)).material;
}

std::vector<Vec3> polyline(const std::vector<Vec3>& corners, int pieces_per_side) {
  std::vector<Vec3> out{corners.front()};
  for (std::size_t k = 1; k < corners.size(); ++k) {
    for (int i = 1; i <= pieces_per_side; ++i) {
      out.push_back(corners[k - 1] + (corners[k] - corners[k - 1]) * i / pieces_per_side);
    }
  }
  return out;
}

// Points of every boundary curve of material `m`.
std::vector<Vec3> boundary_points(const SubdivisionForest& f, Material m) {
  std::vector<Vec3> out;
  for (const BoundaryCurve& c : trace_boundaries(extract_leaf_mesh(f))) {
    if (c.left == m || c.right == m) out.insert(out.end(), c.points.begin(), c.points.end());
  }
  return out;
}

// Every leaf whose centroid `far` calls far from the edit has the material it
// had in `before`.
void expect_untouched(const SubdivisionForest& before, const SubdivisionForest& after,
                      const TriangleBvh& bvh, const std::function<bool(const Vec3&)>& far) {
  std::size_t checked = 0, changed = 0;
  for_each_live_leaf(after, [&](NodeId id) {
    const Vec3 c = centroid(after, id);
    if (!far(c)) return;
    ++checked;
    if (after.node(id).material != material_at(before, bvh, c)) ++changed;
  });
  EXPECT_GT(checked, 100u);
  EXPECT_EQ(changed, 0u);
}

struct Fixture {
  TriangleMesh mesh = test::flat_grid(20, 1.0);
  SubdivisionForest forest{mesh};
  TriangleBvh bvh{mesh};
  Fixture() { paint_square(forest, 0.25, 0.75, 1); }
};

TrimOptions options() {
  TrimOptions o;
  o.max_edge_length = kEdge;
  return o;
}

TEST(BoundaryTrim, StraightLineInsideTrimsTheStrip) {
  Fixture fx;
  const SubdivisionForest before = fx.forest;
  ASSERT_NEAR(area_of(fx.forest, 1), 0.25, 1e-12);
  TrimRequest r;
  r.from = Vec3(0.37, 0.25, 0);
  r.to = Vec3(0.37, 0.75, 0);
  r.line = polyline({r.from, r.to}, 25);
  const TrimResult result = trim_boundary(fx.forest, fx.bvh, r, options());

  EXPECT_GT(result.trimmed, 0u);
  EXPECT_EQ(result.extended, 0u);
  EXPECT_EQ(result.other, 0);
  EXPECT_GT(result.leaves_added, 0u);
  // The left side with a bit of bottom and top (from and to snap to grid vertices at x = 0.35).
  EXPECT_NEAR(result.stretch_length, 0.5 + 2 * 0.1, 1e-9);
  // Strip 0.12 x 0.5 gone; the staircase along the line is off by under a leaf.
  const double line_length = 0.5;
  EXPECT_NEAR(area_of(fx.forest, 1), 0.25 - 0.12 * 0.5, 0.5 * kEdge * line_length);
  EXPECT_NEAR(area_of(fx.forest, 0), 1.0 - area_of(fx.forest, 1), 1e-9);

  // New boundary follows x = 0.37 between the far sides.
  std::size_t on_line = 0;
  for (const Vec3& p : boundary_points(fx.forest, 1)) {
    if (p.y() < 0.25 + 2 * kEdge || p.y() > 0.75 - 2 * kEdge || p.x() > 0.6) continue;
    EXPECT_NEAR(p.x(), 0.37, kEdge) << p.transpose();
    ++on_line;
  }
  EXPECT_GT(on_line, 20u);
  // The strip is empty, the rest of the square and everything outside as before.
  EXPECT_EQ(material_at(fx.forest, fx.bvh, Vec3(0.3, 0.5, 0)), 0);
  EXPECT_EQ(material_at(fx.forest, fx.bvh, Vec3(0.3, 0.27, 0)), 0);
  EXPECT_EQ(material_at(fx.forest, fx.bvh, Vec3(0.4, 0.5, 0)), 1);
  expect_untouched(before, fx.forest, fx.bvh, [](const Vec3& c) {
    const bool near_strip = c.x() > 0.25 - 3 * kEdge && c.x() < 0.37 + 3 * kEdge &&
                            c.y() > 0.25 - 3 * kEdge && c.y() < 0.75 + 3 * kEdge;
    return !near_strip;
  });
}

TEST(BoundaryTrim, LineOutsideExtendsTheRegion) {
  Fixture fx;
  const SubdivisionForest before = fx.forest;
  TrimRequest r;
  r.from = Vec3(0.25, 0.35, 0);
  r.to = Vec3(0.25, 0.65, 0);
  r.line = polyline({r.from, Vec3(0.13, 0.35, 0), Vec3(0.13, 0.65, 0), r.to}, 12);
  const TrimResult result = trim_boundary(fx.forest, fx.bvh, r, options());

  EXPECT_GT(result.extended, 0u);
  EXPECT_EQ(result.trimmed, 0u);
  EXPECT_NEAR(result.stretch_length, 0.3, 1e-9);
  EXPECT_NEAR(area_of(fx.forest, 1), 0.25 + 0.12 * 0.3, 0.5 * kEdge * 0.54);
  EXPECT_EQ(material_at(fx.forest, fx.bvh, Vec3(0.19, 0.5, 0)), 1);
  EXPECT_EQ(material_at(fx.forest, fx.bvh, Vec3(0.19, 0.3, 0)), 0);
  EXPECT_EQ(material_at(fx.forest, fx.bvh, Vec3(0.19, 0.7, 0)), 0);
  expect_untouched(before, fx.forest, fx.bvh, [](const Vec3& c) {
    return !(c.x() > 0.13 - 3 * kEdge && c.x() < 0.25 + 3 * kEdge && c.y() > 0.35 - 3 * kEdge &&
             c.y() < 0.65 + 3 * kEdge);
  });
}

TEST(BoundaryTrim, ArcIsFollowedWithinOneLeaf) {
  Fixture fx;
  const Vec3 center(0.25, 0.5, 0);
  const double radius = 0.15;
  TrimRequest r;
  for (int i = 0; i <= 60; ++i) {
    const double a = M_PI * i / 60;
    r.line.push_back(center + radius * Vec3(std::sin(a), -std::cos(a), 0));
  }
  r.from = r.line.front();
  r.to = r.line.back();
  trim_boundary(fx.forest, fx.bvh, r, options());

  const double half_disk = 0.5 * M_PI * radius * radius;
  EXPECT_NEAR(area_of(fx.forest, 1), 0.25 - half_disk, 0.5 * kEdge * M_PI * radius);
  const std::vector<Vec3> boundary = boundary_points(fx.forest, 1);
  // Result -> arc: every boundary point off the square's sides is on the arc.
  std::size_t on_arc = 0;
  for (const Vec3& p : boundary) {
    const bool on_square = std::abs(p.x() - 0.25) < 1e-9 || std::abs(p.x() - 0.75) < 1e-9 ||
                           std::abs(p.y() - 0.25) < 1e-9 || std::abs(p.y() - 0.75) < 1e-9;
    if (on_square) continue;
    EXPECT_NEAR((p - center).norm(), radius, kEdge) << p.transpose();
    ++on_arc;
  }
  EXPECT_GT(on_arc, 30u);
  // Arc -> result: every arc point has the boundary within a leaf.
  for (const Vec3& q : r.line) {
    double nearest = INFINITY;
    for (const Vec3& p : boundary) nearest = std::min(nearest, (p - q).norm());
    EXPECT_LE(nearest, kEdge) << q.transpose();
  }
}

// from and to split the square's boundary into two equally long halves; the
// line runs on the right, so the right half is the one replaced.
TEST(BoundaryTrim, TakesTheWayRoundNearerTheLine) {
  Fixture fx;
  TrimRequest r;
  r.from = Vec3(0.5, 0.25, 0);
  r.to = Vec3(0.5, 0.75, 0);
  const std::vector<Vec3> corners{r.from, Vec3(0.6, 0.3, 0), Vec3(0.6, 0.7, 0), r.to};
  r.line = polyline(corners, 10);
  const TrimResult result = trim_boundary(fx.forest, fx.bvh, r, options());
  EXPECT_NEAR(result.stretch_length, 1.0, 1e-9);
  // Left of the line remains: shoelace area of the polygon it bounds.
  const std::vector<Vec3> kept{Vec3(0.25, 0.25, 0), r.from, corners[1],
                               corners[2],          r.to,   Vec3(0.25, 0.75, 0)};
  double twice = 0.0;
  for (std::size_t i = 0; i < kept.size(); ++i) {
    const Vec3& a = kept[i];
    const Vec3& b = kept[(i + 1) % kept.size()];
    twice += a.x() * b.y() - b.x() * a.y();
  }
  EXPECT_NEAR(area_of(fx.forest, 1), 0.5 * twice, 0.5 * kEdge * 0.62);
  EXPECT_EQ(material_at(fx.forest, fx.bvh, Vec3(0.7, 0.5, 0)), 0);
  EXPECT_EQ(material_at(fx.forest, fx.bvh, Vec3(0.3, 0.5, 0)), 1);
}

// The line leaves the region and comes back: one pocket is added, the other
// trimmed, and the two triangles have equal areas.
TEST(BoundaryTrim, LineCrossingTheBoundaryTrimsAndExtends) {
  Fixture fx;
  TrimRequest r;
  r.from = Vec3(0.25, 0.3, 0);
  r.to = Vec3(0.25, 0.7, 0);
  r.line = polyline({r.from, Vec3(0.15, 0.4, 0), Vec3(0.35, 0.6, 0), r.to}, 10);
  const TrimResult result = trim_boundary(fx.forest, fx.bvh, r, options());
  EXPECT_GT(result.trimmed, 0u);
  EXPECT_GT(result.extended, 0u);
  EXPECT_NEAR(area_of(fx.forest, 1), 0.25, 0.5 * kEdge * 0.7);
  EXPECT_EQ(material_at(fx.forest, fx.bvh, Vec3(0.22, 0.4, 0)), 1);  // added pocket
  EXPECT_EQ(material_at(fx.forest, fx.bvh, Vec3(0.28, 0.6, 0)), 0);  // trimmed pocket
  EXPECT_EQ(material_at(fx.forest, fx.bvh, Vec3(0.22, 0.6, 0)), 0);
  EXPECT_EQ(material_at(fx.forest, fx.bvh, Vec3(0.28, 0.4, 0)), 1);
}

// The square's left side borders material 2, the rest material 0: the side is
// an open curve between two junctions, and what is trimmed goes to material 2.
TEST(BoundaryTrim, OpenCurveBetweenJunctionsUsesTheMaterialAcross) {
  Fixture fx;
  for (NodeId root = 0; root < fx.forest.base_triangle_count(); ++root) {
    if (centroid(fx.forest, root).x() < 0.25) fx.forest.set_material(root, 2);
  }
  const double area0 = area_of(fx.forest, 0);
  TrimRequest r;
  r.from = Vec3(0.25, 0.35, 0);
  r.to = Vec3(0.25, 0.65, 0);
  r.line = polyline({r.from, Vec3(0.33, 0.35, 0), Vec3(0.33, 0.65, 0), r.to}, 10);
  SubdivisionForest extended = fx.forest;
  const TrimResult trim = trim_boundary(fx.forest, fx.bvh, r, options());
  EXPECT_EQ(trim.other, 2);
  EXPECT_NEAR(trim.stretch_length, 0.3, 1e-9);
  EXPECT_NEAR(area_of(fx.forest, 1), 0.25 - 0.08 * 0.3, 0.5 * kEdge * 0.46);
  EXPECT_NEAR(area_of(fx.forest, 0), area0, 1e-12);
  EXPECT_EQ(material_at(fx.forest, fx.bvh, Vec3(0.29, 0.5, 0)), 2);

  r.line = polyline({r.from, Vec3(0.17, 0.35, 0), Vec3(0.17, 0.65, 0), r.to}, 10);
  const TrimResult grow = trim_boundary(extended, fx.bvh, r, options());
  EXPECT_EQ(grow.other, 2);
  EXPECT_GT(grow.extended, 0u);
  EXPECT_NEAR(area_of(extended, 1), 0.25 + 0.08 * 0.3, 0.5 * kEdge * 0.46);
  EXPECT_NEAR(area_of(extended, 0), area0, 1e-12);

  // The bottom side is another curve (1 against 0).
  TrimRequest across = r;
  across.to = Vec3(0.5, 0.25, 0);
  across.line = {r.from, Vec3(0.4, 0.4, 0), across.to};
  const SubdivisionForest before = extended;
  EXPECT_THROW(trim_boundary(extended, fx.bvh, across, options()), InvalidInputError);
  EXPECT_TRUE(extended == before);
}

// On a sphere painted on its northern half (the boundary is the equator), a
// line rising into the cap between longitudes 0 and 90 degrees trims what lies
// below it; the test measures sides by latitude, not in any plane.
TEST(BoundaryTrim, FollowsALineOnACurvedSurface) {
  const TriangleMesh mesh = test::sphere(4);
  SubdivisionForest forest(mesh);
  const TriangleBvh bvh(mesh);
  for (NodeId root = 0; root < forest.base_triangle_count(); ++root) {
    if (centroid(forest, root).z() > 0.0) forest.set_material(root, 1);
  }
  const SubdivisionForest before = forest;
  auto height = [](double longitude) { return 0.3 * std::sin(2.0 * longitude); };
  TrimRequest r;
  for (int i = 0; i <= 40; ++i) {
    const double lon = 0.5 * M_PI * i / 40, lat = height(lon);
    r.line.push_back(bvh.closest_point(Vec3(std::cos(lat) * std::cos(lon),
                                            std::cos(lat) * std::sin(lon), std::sin(lat)))
                         .point);
  }
  r.from = r.line.front();
  r.to = r.line.back();
  const double d = 0.02;
  TrimOptions o;
  o.max_edge_length = d;
  const TrimResult result = trim_boundary(forest, bvh, r, o);
  EXPECT_GT(result.trimmed, 0u);
  EXPECT_EQ(result.extended, 0u);

  std::size_t below = 0, above = 0, wrong = 0;
  for_each_live_leaf(forest, [&](NodeId id) {
    const Vec3 c = centroid(forest, id).normalized();
    const double lon = std::atan2(c.y(), c.x()), lat = std::asin(c.z());
    const Material m = forest.node(id).material;
    if (lon > 0.1 && lon < 0.5 * M_PI - 0.1 && lat > 0.0) {
      if (lat < height(lon) - 1.5 * d) {
        ++below;
        if (m != 0) ++wrong;
      } else if (lat > height(lon) + 1.5 * d) {
        ++above;
        if (m != 1) ++wrong;
      }
    } else if (lon < -0.1 || lon > 0.5 * M_PI + 0.1) {
      if (m != material_at(before, bvh, c)) ++wrong;
    }
  });
  EXPECT_GT(below, 50u);
  EXPECT_GT(above, 50u);
  EXPECT_EQ(wrong, 0u);
}

TEST(BoundaryTrim, LineDrawnBackwardsMeansTheSame) {
  Fixture forward, backward;
  TrimRequest r;
  r.from = Vec3(0.35, 0.25, 0);
  r.to = Vec3(0.35, 0.75, 0);
  r.line = polyline({r.from, Vec3(0.4, 0.5, 0), r.to}, 10);
  trim_boundary(forward.forest, forward.bvh, r, options());
  std::reverse(r.line.begin(), r.line.end());
  trim_boundary(backward.forest, backward.bvh, r, options());
  EXPECT_TRUE(forward.forest == backward.forest);
  EXPECT_LT(area_of(forward.forest, 1), 0.25 - 0.01);
}

TEST(BoundaryTrim, OneUndoStepThroughPaintedMesh) {
  PaintedMesh pm(test::flat_grid(20, 1.0));
  paint_square(pm.forest_for_loading(), 0.25, 0.75, 1);
  const SubdivisionForest before = pm.forest();
  TrimRequest r;
  r.from = Vec3(0.37, 0.25, 0);
  r.to = Vec3(0.37, 0.75, 0);
  r.line = polyline({r.from, r.to}, 25);
  TrimResult result;
  const bool changed = pm.edit_as_step(
      [&](SubdivisionForest& f) { result = trim_boundary(f, pm.surface(), r, options()); });
  EXPECT_TRUE(changed);
  EXPECT_GT(result.trimmed, 0u);
  EXPECT_EQ(pm.history().undo_count(), 1u);
  const SubdivisionForest trimmed = pm.forest();
  EXPECT_NEAR(area_of(trimmed, 1), 0.19, 0.5 * kEdge * 0.5);

  ASSERT_TRUE(pm.undo());
  EXPECT_EQ(pm.history().undo_count(), 0u);
  EXPECT_TRUE(pm.forest() == before);
  ASSERT_TRUE(pm.redo());
  EXPECT_TRUE(pm.forest() == trimmed);
}

TEST(BoundaryTrim, BadRequestsThrowAndChangeNothing) {
  Fixture fx;
  paint_square(fx.forest, 0.85, 0.95, 1);  // a second region of the same material
  const SubdivisionForest before = fx.forest;
  TrimRequest good;
  good.from = Vec3(0.37, 0.25, 0);
  good.to = Vec3(0.37, 0.75, 0);
  good.line = polyline({good.from, good.to}, 10);

  std::vector<std::pair<const char*, std::function<void(TrimRequest&, TrimOptions&)>>> cases = {
      {"empty line", [](TrimRequest& r, TrimOptions&) { r.line.clear(); }},
      {"line off the surface", [](TrimRequest& r, TrimOptions&) { r.line[5].z() = 0.2; }},
      {"line not finite", [](TrimRequest& r, TrimOptions&) { r.line[3].x() = NAN; }},
      {"from far from the boundary",
       [](TrimRequest& r, TrimOptions&) { r.from = Vec3(0.5, 0.5, 0); }},
      {"to on another curve", [](TrimRequest& r, TrimOptions&) { r.to = Vec3(0.85, 0.9, 0); }},
      {"same point", [](TrimRequest& r, TrimOptions&) { r.to = r.from + Vec3(0.001, 0, 0); }},
      {"region without boundary", [](TrimRequest& r, TrimOptions&) { r.region = 5; }},
      {"region out of range", [](TrimRequest& r, TrimOptions&) { r.region = kMaterialCount; }},
      {"zero edge length", [](TrimRequest&, TrimOptions& o) { o.max_edge_length = 0; }},
      {"NaN snap factor", [](TrimRequest&, TrimOptions& o) { o.snap_factor = NAN; }},
  };
  for (auto& [name, spoil] : cases) {
    TrimRequest r = good;
    TrimOptions o = options();
    spoil(r, o);
    EXPECT_THROW(trim_boundary(fx.forest, fx.bvh, r, o), InvalidInputError) << name;
    EXPECT_TRUE(fx.forest == before) << name;
  }
  // The good request works on the same forest (so the cases above failed for their reason).
  EXPECT_GT(trim_boundary(fx.forest, fx.bvh, good, options()).trimmed, 0u);

  PaintedMesh pm(test::flat_grid(20, 1.0));
  paint_square(pm.forest_for_loading(), 0.25, 0.75, 1);
  const SubdivisionForest pm_before = pm.forest();
  TrimRequest bad = good;
  bad.from = Vec3(0.5, 0.5, 0);
  EXPECT_THROW(pm.edit_as_step(
                   [&](SubdivisionForest& f) { trim_boundary(f, pm.surface(), bad, options()); }),
               InvalidInputError);
  EXPECT_EQ(pm.history().undo_count(), 0u);
  EXPECT_TRUE(pm.forest() == pm_before);
}

TEST(BoundaryTrim, ErrorMessagesSayWhatIsWrong) {
  Fixture fx;
  TrimRequest r;
  r.from = Vec3(0.5, 0.5, 0);
  r.to = Vec3(0.37, 0.75, 0);
  r.line = {r.from, r.to};
  try {
    trim_boundary(fx.forest, fx.bvh, r, options());
    FAIL() << "no error";
  } catch (const InvalidInputError& e) {
    EXPECT_NE(std::string(e.what()).find("from"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("boundary"), std::string::npos) << e.what();
  }
  r.from = Vec3(0.37, 0.25, 0);
  r.line = {r.from, Vec3(0.4, 0.5, 1.0), r.to};
  try {
    trim_boundary(fx.forest, fx.bvh, r, options());
    FAIL() << "no error";
  } catch (const InvalidInputError& e) {
    EXPECT_NE(std::string(e.what()).find("line point 1"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace shotpaint
