#include "shotpaint/geometry/boundary/boundary_trace.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <map>
#include <random>
#include <set>
#include <utility>

#include "geometry/paint_test_meshes.h"
#include "geometry/test_meshes.h"
#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/paint/painted_mesh.h"

namespace shotpaint {
namespace {

using test::sample_at;
using EdgeKey = std::pair<std::uint32_t, std::uint32_t>;

// Leaf mesh of a TriangleMesh with each triangle's material chosen from its centroid.
LeafMesh leaves_of(const TriangleMesh& mesh, const std::function<Material(const Vec3&)>& pick) {
  LeafMesh leaves;
  leaves.mesh = mesh;
  for (const Tri& t : mesh.triangles) {
    const Vec3 c = (mesh.positions[t[0]] + mesh.positions[t[1]] + mesh.positions[t[2]]) / 3.0;
    leaves.materials.push_back(pick(c));
    leaves.base_of.push_back(static_cast<std::uint32_t>(leaves.base_of.size()));
  }
  return leaves;
}

// An n x n grid of unit cells; both triangles of cell (i, j) get cell(i, j).
LeafMesh grid_cells(int n, const std::function<Material(int, int)>& cell) {
  return leaves_of(test::flat_grid(n, n), [&](const Vec3& c) {
    return cell(static_cast<int>(c.x()), static_cast<int>(c.y()));
  });
}

std::uint32_t grid_vertex(int n, int i, int j) {
  return static_cast<std::uint32_t>(j * (n + 1) + i);
}

// Shoelace area in the z = 0 plane; positive when the loop runs counter-clockwise.
double signed_area(const BoundaryCurve& c) {
  double twice = 0.0;
  for (std::size_t k = 0; k < c.points.size(); ++k) {
    const Vec3& p = c.points[k];
    const Vec3& q = c.points[(k + 1) % c.points.size()];
    twice += p.x() * q.y() - q.x() * p.y();
  }
  return twice / 2.0;
}

// A brute-force picture of the painting built from ordered maps, against
// which every traced result is checked.
struct Reference {
  std::map<EdgeKey, std::uint32_t> triangle_of;  // directed half-edge -> its triangle
  std::set<EdgeKey> boundary;                    // undirected (min, max)
  std::set<std::uint32_t> on_border;
  std::map<std::uint32_t, int> boundary_degree;
  std::map<std::uint32_t, std::set<Material>> boundary_materials;
  std::map<std::uint32_t, std::set<Material>> incident_materials;

  explicit Reference(const LeafMesh& leaves) {
    const auto& tris = leaves.mesh.triangles;
    for (std::uint32_t t = 0; t < tris.size(); ++t) {
      for (int j = 0; j < 3; ++j) {
        triangle_of[{tris[t][j], tris[t][(j + 1) % 3]}] = t;
        incident_materials[tris[t][j]].insert(leaves.materials[t]);
      }
    }
    for (const auto& [edge, t] : triangle_of) {
      auto twin = triangle_of.find({edge.second, edge.first});
      if (twin == triangle_of.end()) {
        on_border.insert(edge.first);
        on_border.insert(edge.second);
      } else if (edge.first < edge.second &&
                 leaves.materials[t] != leaves.materials[twin->second]) {
        boundary.insert(edge);
        for (const std::uint32_t v : {edge.first, edge.second}) {
          ++boundary_degree[v];
          boundary_materials[v].insert(leaves.materials[t]);
          boundary_materials[v].insert(leaves.materials[twin->second]);
        }
      }
    }
  }
  bool junction(std::uint32_t v) const {
    return boundary_materials.at(v).size() >= 3 || boundary_degree.at(v) > 2;
  }
  bool pass_through(std::uint32_t v) const {
    return !junction(v) && !on_border.count(v) && boundary_degree.at(v) == 2;
  }
};

// Checks everything the contract promises: the curves use every boundary edge
// exactly once and nothing else, `left`/`right` match the triangles on either
// side, curves stop exactly at junctions and borders, and come out sorted.
void expect_valid_tracing(const LeafMesh& leaves, const std::vector<BoundaryCurve>& curves) {
  const Reference ref(leaves);
  std::set<EdgeKey> seen;
  std::uint32_t previous_smallest = 0;
  for (std::size_t ci = 0; ci < curves.size(); ++ci) {
    const BoundaryCurve& c = curves[ci];
    SCOPED_TRACE("curve " + std::to_string(ci));
    ASSERT_GE(c.vertices.size(), 2u);
    ASSERT_EQ(c.points.size(), c.vertices.size());
    EXPECT_NE(c.left, c.right);
    for (std::size_t k = 0; k < c.vertices.size(); ++k) {
      EXPECT_EQ(c.points[k], leaves.mesh.positions[c.vertices[k]]);
    }
    const std::size_t edge_count = c.closed ? c.vertices.size() : c.vertices.size() - 1;
    for (std::size_t k = 0; k < edge_count; ++k) {
      const std::uint32_t u = c.vertices[k], v = c.vertices[(k + 1) % c.vertices.size()];
      const EdgeKey key = std::minmax(u, v);
      EXPECT_TRUE(ref.boundary.count(key)) << u << "-" << v << " is not a boundary edge";
      EXPECT_TRUE(seen.insert(key).second) << u << "-" << v << " traced twice";
      ASSERT_TRUE(ref.triangle_of.count({u, v}) && ref.triangle_of.count({v, u}));
      EXPECT_EQ(leaves.materials[ref.triangle_of.at({u, v})], c.left) << u << "->" << v;
      EXPECT_EQ(leaves.materials[ref.triangle_of.at({v, u})], c.right) << u << "->" << v;
    }
    const std::size_t first_inner = c.closed ? 0 : 1;
    const std::size_t last_inner = c.closed ? c.vertices.size() : c.vertices.size() - 1;
    for (std::size_t k = first_inner; k < last_inner; ++k) {
      EXPECT_TRUE(ref.pass_through(c.vertices[k])) << "curve runs through stop " << c.vertices[k];
    }
    if (c.closed) {
      EXPECT_GE(c.vertices.size(), 3u);
      EXPECT_EQ(c.start, CurveEnd::kClosed);
      EXPECT_EQ(c.end, CurveEnd::kClosed);
      EXPECT_EQ(c.vertices.front(), *std::min_element(c.vertices.begin(), c.vertices.end()));
    } else {
      for (const auto& [v, kind] :
           {std::pair{c.vertices.front(), c.start}, std::pair{c.vertices.back(), c.end}}) {
        EXPECT_FALSE(ref.pass_through(v)) << "open curve ends at pass-through vertex " << v;
        const CurveEnd expected =
            !ref.junction(v) && ref.on_border.count(v) ? CurveEnd::kBorder : CurveEnd::kJunction;
        EXPECT_EQ(kind, expected) << "end at vertex " << v;
      }
    }
    const std::uint32_t smallest = *std::min_element(c.vertices.begin(), c.vertices.end());
    EXPECT_GE(smallest, previous_smallest) << "curves out of order";
    previous_smallest = smallest;
  }
  EXPECT_EQ(seen.size(), ref.boundary.size());
}

std::vector<BoundaryCurve> traced_and_checked(const LeafMesh& leaves) {
  std::vector<BoundaryCurve> curves = trace_boundaries(leaves);
  expect_valid_tracing(leaves, curves);
  return curves;
}

TEST(BoundaryTrace, SingleDabOnAFlatGridGivesOneCounterClockwiseLoop) {
  PaintedMesh mesh(test::flat_grid(8, 8.0));
  mesh.paint_stroke(Stroke{0, {sample_at(Vec3(4.1, 3.9, 0), 1.5, 1)}});
  const LeafMesh leaves = extract_leaf_mesh(mesh.forest());
  const auto curves = traced_and_checked(leaves);
  ASSERT_EQ(curves.size(), 1u);
  const BoundaryCurve& c = curves[0];
  EXPECT_TRUE(c.closed);
  EXPECT_EQ(c.left, 1);
  EXPECT_EQ(c.right, 0);
  EXPECT_GT(c.vertices.size(), 8u);
  // The loop encloses exactly the painted leaves, circled counter-clockwise.
  EXPECT_NEAR(signed_area(c), mesh.material_areas()[1], 1e-9);
  const Reference ref(leaves);
  for (std::size_t k = 0; k < c.vertices.size(); ++k) {
    EXPECT_EQ(ref.incident_materials.at(c.vertices[k]), (std::set<Material>{0, 1})) << k;
    EXPECT_NEAR((c.points[k] - Vec3(4.1, 3.9, 0)).norm(), 1.5, 0.5) << k;
  }
}

TEST(BoundaryTrace, SquareRegionLoopStartsAtItsSmallestVertex) {
  const int n = 6;
  const LeafMesh leaves = grid_cells(
      n, [](int i, int j) -> Material { return i >= 2 && i < 4 && j >= 2 && j < 4 ? 3 : 0; });
  const auto curves = traced_and_checked(leaves);
  ASSERT_EQ(curves.size(), 1u);
  const BoundaryCurve& c = curves[0];
  EXPECT_TRUE(c.closed);
  EXPECT_EQ(c.left, 3);
  EXPECT_EQ(c.right, 0);
  // The 8 grid points round the 2 x 2 block, counter-clockwise from (2, 2).
  const std::vector<std::uint32_t> expected = {
      grid_vertex(n, 2, 2), grid_vertex(n, 3, 2), grid_vertex(n, 4, 2), grid_vertex(n, 4, 3),
      grid_vertex(n, 4, 4), grid_vertex(n, 3, 4), grid_vertex(n, 2, 4), grid_vertex(n, 2, 3)};
  EXPECT_EQ(c.vertices, expected);
  EXPECT_DOUBLE_EQ(signed_area(c), 4.0);
}

TEST(BoundaryTrace, RegionWithAHoleGivesTwoLoopsOfOppositeTurn) {
  const LeafMesh leaves = grid_cells(10, [](int i, int j) -> Material {
    const bool block = i >= 2 && i < 8 && j >= 2 && j < 8;
    const bool hole = i >= 4 && i < 6 && j >= 4 && j < 6;
    return block && !hole ? 1 : 0;
  });
  const auto curves = traced_and_checked(leaves);
  ASSERT_EQ(curves.size(), 2u);
  std::vector<double> areas;
  for (const BoundaryCurve& c : curves) {
    EXPECT_TRUE(c.closed);
    EXPECT_EQ(c.left, 1);  // the region is on the left of both
    areas.push_back(signed_area(c));
  }
  std::sort(areas.begin(), areas.end());
  EXPECT_DOUBLE_EQ(areas[0], -4.0);  // the hole, clockwise
  EXPECT_DOUBLE_EQ(areas[1], 36.0);  // the outline, counter-clockwise
}

TEST(BoundaryTrace, PaintedRingGivesAnOuterAndAnInnerLoop) {
  PaintedMesh mesh(test::flat_grid(12, 12.0));
  mesh.paint_stroke(Stroke{0, {sample_at(Vec3(6, 6, 0), 3.0, 2)}});
  mesh.paint_stroke(Stroke{1, {sample_at(Vec3(6.1, 5.9, 0), 1.2, 0)}});
  const auto curves = traced_and_checked(extract_leaf_mesh(mesh.forest()));
  ASSERT_EQ(curves.size(), 2u);
  std::vector<double> areas;
  for (const BoundaryCurve& c : curves) {
    EXPECT_TRUE(c.closed);
    EXPECT_EQ(c.left, 2);
    EXPECT_EQ(c.right, 0);
    areas.push_back(signed_area(c));
  }
  std::sort(areas.begin(), areas.end());
  EXPECT_LT(areas[0], -1.0);
  EXPECT_GT(areas[1], 20.0);
  EXPECT_NEAR(areas[0] + areas[1], mesh.material_areas()[2], 1e-9);
}

TEST(BoundaryTrace, TwoSeparateRegionsGiveTwoLoops) {
  PaintedMesh mesh(test::flat_grid(16, 16.0));
  mesh.paint_stroke(Stroke{0, {sample_at(Vec3(4, 4.2, 0), 1.5, 1)}});
  mesh.paint_stroke(Stroke{1, {sample_at(Vec3(11.8, 11, 0), 1.5, 2)}});
  const auto curves = traced_and_checked(extract_leaf_mesh(mesh.forest()));
  ASSERT_EQ(curves.size(), 2u);
  std::set<Material> lefts;
  for (const BoundaryCurve& c : curves) {
    EXPECT_TRUE(c.closed);
    EXPECT_EQ(c.right, 0);
    lefts.insert(c.left);
    EXPECT_NEAR(signed_area(c), mesh.material_areas()[c.left], 1e-9);
  }
  EXPECT_EQ(lefts, (std::set<Material>{1, 2}));
  const std::set<std::uint32_t> a(curves[0].vertices.begin(), curves[0].vertices.end());
  for (const std::uint32_t v : curves[1].vertices) EXPECT_FALSE(a.count(v));
}

TEST(BoundaryTrace, ThreeSectorsGiveCurvesFromTheJunctionToTheBorder) {
  const int n = 12;
  const LeafMesh leaves =
      grid_cells(n, [](int i, int j) -> Material { return i < 6 ? 0 : (j < 6 ? 1 : 2); });
  const auto curves = traced_and_checked(leaves);
  ASSERT_EQ(curves.size(), 3u);
  const std::uint32_t centre = grid_vertex(n, 6, 6);
  std::set<std::pair<Material, Material>> pairs;
  for (const BoundaryCurve& c : curves) {
    EXPECT_FALSE(c.closed);
    EXPECT_EQ(c.vertices.size(), 7u);
    pairs.insert({c.left, c.right});
    const bool starts_at_centre = c.vertices.front() == centre;
    EXPECT_NE(starts_at_centre, c.vertices.back() == centre);
    EXPECT_EQ(starts_at_centre ? c.start : c.end, CurveEnd::kJunction);
    EXPECT_EQ(starts_at_centre ? c.end : c.start, CurveEnd::kBorder);
    const Vec3& far = starts_at_centre ? c.points.back() : c.points.front();
    EXPECT_TRUE(far.x() == 0 || far.x() == n || far.y() == 0 || far.y() == n);
    if (c.left == 1) {  // x = 6 below the centre, material 1 (x > 6) on the left: downwards
      EXPECT_EQ(c.vertices.front(), centre);
      EXPECT_EQ(c.vertices.back(), grid_vertex(n, 6, 0));
    }
  }
  EXPECT_EQ(pairs, (std::set<std::pair<Material, Material>>{{1, 0}, {2, 0}, {2, 1}}));
}

TEST(BoundaryTrace, JunctionOnTheBorderCountsAsJunction) {
  // Materials 0 | 2 meet along x = 2; cell (2, 0) is cut along its diagonal
  // into 1 (below) and 2 (above), so three materials meet at border vertex (2, 0).
  const int n = 4;
  const LeafMesh leaves = leaves_of(test::flat_grid(n, n), [](const Vec3& c) -> Material {
    if (c.x() < 2) return 0;
    return c.y() < 1 && c.y() < c.x() - 2 ? 1 : 2;
  });
  const auto curves = traced_and_checked(leaves);
  ASSERT_EQ(curves.size(), 2u);
  const std::uint32_t corner = grid_vertex(n, 2, 0);
  for (const BoundaryCurve& c : curves) {
    EXPECT_FALSE(c.closed);
    const bool starts_there = c.vertices.front() == corner;
    ASSERT_NE(starts_there, c.vertices.back() == corner);
    EXPECT_EQ(starts_there ? c.start : c.end, CurveEnd::kJunction);
    EXPECT_EQ(starts_there ? c.end : c.start, CurveEnd::kBorder);
  }
}

TEST(BoundaryTrace, ThreeMaterialsOnAClosedSphereMeetAtTwoJunctions) {
  // Octant-aligned split of an octahedral sphere: the equator and the lower
  // x = 0 meridian are mesh edges, meeting at (0, +-1, 0) (vertices 2 and 3).
  const LeafMesh leaves = leaves_of(test::sphere(2), [](const Vec3& c) -> Material {
    return c.z() > 0 ? 0 : (c.x() > 0 ? 1 : 2);
  });
  const auto curves = traced_and_checked(leaves);
  ASSERT_EQ(curves.size(), 3u);
  std::set<std::pair<Material, Material>> pairs;
  for (const BoundaryCurve& c : curves) {
    EXPECT_FALSE(c.closed);
    EXPECT_EQ(c.start, CurveEnd::kJunction);
    EXPECT_EQ(c.end, CurveEnd::kJunction);
    EXPECT_EQ(std::minmax(c.vertices.front(), c.vertices.back()), std::minmax(2u, 3u));
    pairs.insert({c.left, c.right});
  }
  EXPECT_EQ(pairs, (std::set<std::pair<Material, Material>>{{1, 0}, {2, 0}, {2, 1}}));
}

TEST(BoundaryTrace, RegionTouchingTheBorderGivesAnOpenChain) {
  const int n = 8;
  const LeafMesh leaves =
      grid_cells(n, [](int i, int j) -> Material { return i < 3 && j >= 2 && j < 5 ? 1 : 0; });
  const auto curves = traced_and_checked(leaves);
  ASSERT_EQ(curves.size(), 1u);
  const BoundaryCurve& c = curves[0];
  EXPECT_FALSE(c.closed);
  EXPECT_EQ(c.start, CurveEnd::kBorder);
  EXPECT_EQ(c.end, CurveEnd::kBorder);
  EXPECT_EQ(c.left, 1);
  EXPECT_EQ(c.vertices.size(), 10u);  // (0,2) -> (3,2) -> (3,5) -> (0,5)
  EXPECT_EQ(c.vertices.front(), grid_vertex(n, 0, 2));
  EXPECT_EQ(c.vertices.back(), grid_vertex(n, 0, 5));
}

TEST(BoundaryTrace, DabOnTheBorderOfAnOpenGridEndsOnTheBorder) {
  PaintedMesh mesh(test::flat_grid(8, 8.0));
  mesh.paint_stroke(Stroke{0, {sample_at(Vec3(0, 4.1, 0), 1.5, 1)}});
  const auto curves = traced_and_checked(extract_leaf_mesh(mesh.forest()));
  ASSERT_EQ(curves.size(), 1u);
  const BoundaryCurve& c = curves[0];
  EXPECT_FALSE(c.closed);
  EXPECT_EQ(c.start, CurveEnd::kBorder);
  EXPECT_EQ(c.end, CurveEnd::kBorder);
  EXPECT_EQ(c.points.front().x(), 0.0);
  EXPECT_EQ(c.points.back().x(), 0.0);
  EXPECT_LT(c.points.front().y(), c.points.back().y());  // counter-clockwise round the region
  for (std::size_t k = 1; k + 1 < c.points.size(); ++k) EXPECT_GT(c.points[k].x(), 0.0);
}

TEST(BoundaryTrace, NothingPaintedGivesNoCurves) {
  PaintedMesh mesh(test::sphere(2));
  EXPECT_TRUE(trace_boundaries(extract_leaf_mesh(mesh.forest())).empty());
  EXPECT_TRUE(trace_boundaries(grid_cells(4, [](int, int) -> Material { return 5; })).empty());
  EXPECT_TRUE(trace_boundaries(LeafMesh{}).empty());
}

TEST(BoundaryTrace, RegionsTouchingAtOneVertexAreCutThere) {
  const int n = 6;
  const std::uint32_t corner = grid_vertex(n, 3, 3);
  for (const Material second : {Material{1}, Material{2}}) {
    SCOPED_TRACE("second region material " + std::to_string(second));
    const LeafMesh leaves = grid_cells(n, [&](int i, int j) -> Material {
      if (i >= 1 && i < 3 && j >= 1 && j < 3) return 1;
      if (i >= 3 && i < 5 && j >= 3 && j < 5) return second;
      return 0;
    });
    const auto curves = traced_and_checked(leaves);
    ASSERT_EQ(curves.size(), 2u);
    std::multiset<Material> lefts;
    for (const BoundaryCurve& c : curves) {
      EXPECT_FALSE(c.closed);  // a loop through a junction is cut there
      EXPECT_EQ(c.vertices.size(), 9u);
      EXPECT_EQ(c.vertices.front(), corner);
      EXPECT_EQ(c.vertices.back(), corner);
      EXPECT_EQ(c.start, CurveEnd::kJunction);
      EXPECT_EQ(c.end, CurveEnd::kJunction);
      EXPECT_EQ(c.right, 0);
      lefts.insert(c.left);
      EXPECT_DOUBLE_EQ(signed_area(c), 4.0);
    }
    EXPECT_EQ(lefts, (std::multiset<Material>{1, second}));
  }
}

TEST(BoundaryTrace, EdgeSharedByThreeTrianglesThrows) {
  LeafMesh leaves;
  leaves.mesh.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0.5, 1, 0), Vec3(0.5, -1, 0),
                           Vec3(0.5, 0, 1)};
  leaves.mesh.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  leaves.base_of = {0, 1, 2};
  for (const auto& materials : {std::vector<Material>{0, 1, 2}, std::vector<Material>{3, 3, 1}}) {
    leaves.materials = materials;
    try {
      trace_boundaries(leaves);
      ADD_FAILURE() << "no TopologyError";
    } catch (const TopologyError& e) {
      EXPECT_NE(std::string(e.what()).find("(0, 1)"), std::string::npos) << e.what();
    }
  }
  // A fin inside one material (the forest accepts such base meshes) leaves
  // nothing ambiguous; a boundary elsewhere is still traced.
  leaves.materials = {2, 2, 2};
  EXPECT_TRUE(trace_boundaries(leaves).empty());
  const TriangleMesh fin = leaves.mesh;
  LeafMesh both = grid_cells(4, [](int i, int j) -> Material { return i == 1 && j == 2 ? 1 : 0; });
  const auto square = trace_boundaries(both);
  both.mesh = test::concatenate(both.mesh, fin);
  both.materials.insert(both.materials.end(), {0, 0, 0});
  both.base_of.insert(both.base_of.end(), {0, 0, 0});
  const auto curves = traced_and_checked(both);
  ASSERT_EQ(curves.size(), 1u);
  EXPECT_EQ(curves[0].vertices, square.at(0).vertices);
}

TEST(BoundaryTrace, InconsistentOrientationAcrossABoundaryThrows) {
  LeafMesh leaves;
  leaves.mesh.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0.5, 1, 0), Vec3(0.5, -1, 0)};
  leaves.mesh.triangles = {{0, 1, 2}, {0, 1, 3}};  // both run 0 -> 1
  leaves.base_of = {0, 1};
  leaves.materials = {0, 1};
  EXPECT_THROW(trace_boundaries(leaves), TopologyError);
  leaves.materials = {1, 1};  // no boundary there, so the sides do not matter
  EXPECT_TRUE(trace_boundaries(leaves).empty());
}

TEST(BoundaryTrace, RejectsMalformedLeafMeshes) {
  LeafMesh leaves = grid_cells(2, [](int i, int) -> Material { return i == 0 ? 1 : 0; });
  LeafMesh bad = leaves;
  bad.materials.pop_back();
  EXPECT_THROW(trace_boundaries(bad), InvalidInputError);
  bad = leaves;
  bad.mesh.triangles[3][1] = 99;
  EXPECT_THROW(trace_boundaries(bad), InvalidInputError);
  bad = leaves;
  bad.mesh.triangles[2][2] = bad.mesh.triangles[2][0];
  EXPECT_THROW(trace_boundaries(bad), TopologyError);
}

// Random strokes in four materials: junctions, borders and loops of every
// kind, all checked against the reference.
TEST(BoundaryTrace, RandomPaintingIsTracedCompletely) {
  BrushOptions options;
  options.influence_factor = 1.5;
  options.edge_factor = 0.3;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (const bool closed : {true, false}) {
    SCOPED_TRACE(closed ? "sphere" : "grid");
    PaintedMesh mesh(closed ? test::sphere(2) : test::flat_grid(6, 6.0), options);
    for (int s = 0; s < 40; ++s) {
      const Vec3 p = closed ? Vec3(unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5)
                            : Vec3(6 * unit(rng), 6 * unit(rng), 0);
      const double r = closed ? 0.1 + 0.3 * unit(rng) : 0.3 + 1.2 * unit(rng);
      const Vec3 q = test::on_surface(mesh.base(), closed ? Vec3(p.normalized()) : p);
      mesh.paint_stroke(Stroke{s, {sample_at(q, r, static_cast<Material>(1 + rng() % 4))}});
    }
    const LeafMesh leaves = extract_leaf_mesh(mesh.forest());
    const auto curves = traced_and_checked(leaves);
    std::size_t junction_ends = 0, border_ends = 0;
    for (const BoundaryCurve& c : curves) {
      for (const CurveEnd e : {c.start, c.end}) {
        junction_ends += e == CurveEnd::kJunction;
        border_ends += e == CurveEnd::kBorder;
      }
    }
    EXPECT_GT(curves.size(), 3u);
    EXPECT_GT(junction_ends, 0u);
    EXPECT_EQ(border_ends > 0, !closed);
  }
}

TEST(BoundaryTrace, ResultDoesNotDependOnTriangleOrderOrFirstCorner) {
  const LeafMesh leaves = leaves_of(test::sphere(3), [](const Vec3& c) -> Material {
    return static_cast<Material>((c.x() > 0.3) + 2 * (c.y() > -0.2) + (c.z() > 0.5));
  });
  const auto reference = traced_and_checked(leaves);
  ASSERT_GT(reference.size(), 2u);
  std::vector<std::size_t> order(leaves.mesh.triangles.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::shuffle(order.begin(), order.end(), std::mt19937(11));
  LeafMesh shuffled;
  shuffled.mesh.positions = leaves.mesh.positions;
  for (std::size_t k = 0; k < order.size(); ++k) {
    const Tri& t = leaves.mesh.triangles[order[k]];
    const int r = static_cast<int>(k % 3);
    shuffled.mesh.triangles.push_back({t[r], t[(r + 1) % 3], t[(r + 2) % 3]});
    shuffled.materials.push_back(leaves.materials[order[k]]);
    shuffled.base_of.push_back(static_cast<std::uint32_t>(k));
  }
  const auto again = trace_boundaries(shuffled);
  ASSERT_EQ(again.size(), reference.size());
  for (std::size_t i = 0; i < again.size(); ++i) {
    EXPECT_EQ(again[i].vertices, reference[i].vertices) << i;
    EXPECT_EQ(again[i].closed, reference[i].closed) << i;
    EXPECT_EQ(again[i].left, reference[i].left) << i;
    EXPECT_EQ(again[i].right, reference[i].right) << i;
    EXPECT_EQ(again[i].start, reference[i].start) << i;
    EXPECT_EQ(again[i].end, reference[i].end) << i;
  }
}

}  // namespace
}  // namespace shotpaint
