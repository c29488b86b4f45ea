#include "shotpaint/geometry/paint/subdivision_forest.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "geometry/paint_test_meshes.h"
#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/paint/painted_mesh.h"

namespace shotpaint {
namespace {

using test::box;
using test::census;
using test::flat_grid;
using test::single_triangle;
using test::sphere;

TEST(SubdivisionForest, RootsFollowBaseTrianglesAndLinkNeighbours) {
  const TriangleMesh grid = flat_grid(3, 3.0);
  SubdivisionForest forest(grid);
  ASSERT_EQ(forest.base_triangle_count(), 18u);
  EXPECT_EQ(forest.leaf_count(), 18u);
  std::size_t borders = 0;
  for (NodeId r = 0; r < 18; ++r) {
    EXPECT_EQ(forest.node(r).v, grid.triangles[r]);
    for (NodeId nb : forest.node(r).neighbor) borders += nb == kNone;
  }
  EXPECT_EQ(borders, 12u);  // a 3x3 grid has 12 border edges
  test::expect_neighbor_links(forest);
}

TEST(SubdivisionForest, RejectsEmptyMeshAndBadIndices) {
  EXPECT_THROW(SubdivisionForest(TriangleMesh{}), TopologyError);
  TriangleMesh bad = single_triangle(1.0);
  bad.triangles[0][2] = 7;
  EXPECT_THROW(SubdivisionForest{bad}, TopologyError);
}

TEST(SubdivisionForest, BisectionUsesPrusaSlicerLayoutOnTheLongestEdge) {
  SubdivisionForest forest(single_triangle(10.0));
  const int longest = forest.longest_edge(0);
  ASSERT_TRUE(forest.refine_leaf(0));
  const ForestNode& root = forest.node(0);
  ASSERT_FALSE(root.is_leaf());
  EXPECT_EQ(root.split_vertex, (longest + 2) % 3);
  const int s = root.split_vertex;
  const ForestNode& c0 = forest.node(root.first_child);
  const ForestNode& c1 = forest.node(root.first_child + 1);
  const VertexId a = root.v[s], b = root.v[(s + 1) % 3], c = root.v[(s + 2) % 3];
  EXPECT_EQ(c0.v, (std::array<VertexId, 3>{a, b, c0.v[2]}));
  EXPECT_EQ(c1.v, (std::array<VertexId, 3>{c0.v[2], c, a}));
  EXPECT_EQ(forest.position(c0.v[2]), (forest.position(b) + forest.position(c)) * 0.5);
  EXPECT_NEAR(forest.area(root.first_child) + forest.area(root.first_child + 1), forest.area(0),
              1e-12);
  EXPECT_EQ(forest.leaf_count(), 2u);
}

TEST(SubdivisionForest, RandomRefinementKeepsClosedMeshClosedAndAnglesBounded) {
  const TriangleMesh base = sphere(1);
  SubdivisionForest forest(base);
  double base_min_angle = 180.0;
  for (const Tri& t : base.triangles) {
    base_min_angle = std::min(
        base_min_angle,
        test::min_angle_deg(base.positions[t[0]], base.positions[t[1]], base.positions[t[2]]));
  }
  std::mt19937 rng(7);
  for (int step = 0; step < 3000; ++step) {
    // Pick a random leaf by walking down from a random root.
    NodeId id = std::uniform_int_distribution<NodeId>(0, forest.base_triangle_count() - 1)(rng);
    while (!forest.node(id).is_leaf()) id = forest.node(id).first_child + (rng() & 1);
    ASSERT_TRUE(forest.refine_leaf(id));
  }
  const LeafMesh leaves = extract_leaf_mesh(forest);
  EXPECT_EQ(leaves.mesh.triangles.size(), forest.leaf_count());
  EXPECT_GT(forest.leaf_count(), 3000u);
  const auto c = census(leaves.mesh);
  EXPECT_EQ(c.boundary, 0u) << "a T-junction shows up as a pair of border edges";
  EXPECT_EQ(c.non_manifold, 0u);
  EXPECT_EQ(c.misoriented, 0u);
  test::expect_neighbor_links(forest);
  // Longest-edge bisection keeps every angle above half the base's smallest.
  double leaf_min_angle = 180.0;
  for (const Tri& t : leaves.mesh.triangles) {
    leaf_min_angle = std::min(leaf_min_angle, test::min_angle_deg(leaves.mesh.positions[t[0]],
                                                                  leaves.mesh.positions[t[1]],
                                                                  leaves.mesh.positions[t[2]]));
  }
  EXPECT_GE(leaf_min_angle, base_min_angle / 2.0);
}

TEST(SubdivisionForest, EditsInvertExactly) {
  SubdivisionForest forest(box(Vec3(0, 0, 0), Vec3(2, 1, 1)));
  const SubdivisionForest initial = forest;
  EditLog log;
  forest.attach_log(&log);
  std::mt19937 rng(11);
  for (int step = 0; step < 400; ++step) {
    NodeId id = rng() % forest.base_triangle_count();
    while (!forest.node(id).is_leaf()) id = forest.node(id).first_child + (rng() & 1);
    if (rng() % 3 == 0) {
      forest.set_material(id, static_cast<Material>(rng() % 4));
    } else if (rng() % 5 == 0 && forest.node(id).parent != kNone) {
      forest.try_merge(forest.node(id).parent);
    } else {
      forest.refine_leaf(id);
    }
  }
  forest.attach_log(nullptr);
  const SubdivisionForest final_state = forest;
  ASSERT_FALSE(final_state == initial);
  for (auto it = log.rbegin(); it != log.rend(); ++it) forest.apply_inverse(*it);
  EXPECT_TRUE(forest == initial);
  for (const ForestEdit& e : log) forest.apply(e);
  EXPECT_TRUE(forest == final_state);
  test::expect_neighbor_links(forest);
}

TEST(SubdivisionForest, MergeNeedsUniformLeafChildrenOnBothSides) {
  SubdivisionForest forest(flat_grid(1, 1.0));  // two triangles sharing the diagonal
  ASSERT_TRUE(forest.refine_leaf(0));           // the diagonal is longest: both split
  ASSERT_FALSE(forest.node(1).is_leaf());
  const NodeId child = forest.node(1).first_child;
  forest.set_material(child, 2);
  EXPECT_FALSE(forest.try_merge(0)) << "partner's children differ";
  forest.set_material(child, 0);
  EXPECT_TRUE(forest.try_merge(0));
  EXPECT_EQ(forest.leaf_count(), 2u);
  EXPECT_TRUE(forest.node(0).is_leaf());
  EXPECT_TRUE(forest.node(1).is_leaf());
  EXPECT_EQ(forest.live_vertex_count(), 4u);
  test::expect_neighbor_links(forest);
}

// Each tree's leaves as (corner positions, material), to compare states.
std::vector<std::vector<double>> leaves_by_root(const SubdivisionForest& f) {
  std::vector<std::vector<double>> out(f.base_triangle_count());
  for (NodeId root = 0; root < f.base_triangle_count(); ++root) {
    f.for_each_leaf(root, [&](NodeId leaf) {
      for (VertexId v : f.node(leaf).v) {
        for (int k = 0; k < 3; ++k) out[root].push_back(f.position(v)[k]);
      }
      out[root].push_back(f.node(leaf).material);
    });
  }
  return out;
}

std::vector<NodeId> roots_that_differ(const std::vector<std::vector<double>>& a,
                                      const std::vector<std::vector<double>>& b) {
  std::vector<NodeId> out;
  for (NodeId r = 0; r < a.size(); ++r) {
    if (a[r] != b[r]) out.push_back(r);
  }
  return out;
}

TEST(SubdivisionForest, TrackedChangesAreTheTreesThatChanged) {
  PaintedMesh mesh(test::flat_grid(40, 1.0));
  const SubdivisionForest& forest = mesh.forest();
  mesh.track_changes(true);
  auto before = leaves_by_root(forest);
  mesh.begin_stroke();
  mesh.add_sample(test::sample_at(Vec3(0.3, 0.4, 0.0), 0.05, 2));
  auto after = leaves_by_root(forest);
  std::vector<NodeId> changed = mesh.take_changed_roots();
  // Every tree that changed is reported; a reported one may have been split
  // and merged back to where it was, so reported ⊇ changed.
  const std::vector<NodeId> differ = roots_that_differ(before, after);
  ASSERT_FALSE(differ.empty());
  EXPECT_TRUE(std::includes(changed.begin(), changed.end(), differ.begin(), differ.end()));
  // Trees split and merged back to where they were count too, but few.
  EXPECT_LE(changed.size(), differ.size() + differ.size() / 2) << differ.size();
  EXPECT_TRUE(std::is_sorted(changed.begin(), changed.end()));
  EXPECT_TRUE(mesh.take_changed_roots().empty());  // taken once

  mesh.add_sample(test::sample_at(Vec3(0.5, 0.4, 0.0), 0.05, 2));
  mesh.end_stroke();
  mesh.settle();
  before = after;
  after = leaves_by_root(forest);
  changed = mesh.take_changed_roots();
  const std::vector<NodeId> moved = roots_that_differ(before, after);
  EXPECT_TRUE(std::includes(changed.begin(), changed.end(), moved.begin(), moved.end()));

  // Undo replays edits backwards; the trees it touches are reported too.
  ASSERT_TRUE(mesh.undo());
  const auto undone = leaves_by_root(forest);
  changed = mesh.take_changed_roots();
  const std::vector<NodeId> back = roots_that_differ(after, undone);
  ASSERT_FALSE(back.empty());
  EXPECT_TRUE(std::includes(changed.begin(), changed.end(), back.begin(), back.end()));

  mesh.track_changes(false);
  ASSERT_TRUE(mesh.redo());
  EXPECT_TRUE(mesh.take_changed_roots().empty());
}

TEST(SubdivisionForest, NonManifoldEdgeIsNeverSplit) {
  // Three triangles on the edge (0, 1); it is every triangle's longest edge.
  TriangleMesh fin;
  fin.positions = {Vec3(0, 0, 0), Vec3(4, 0, 0), Vec3(2, 1, 0), Vec3(2, -1, 0.1), Vec3(2, 0, 1)};
  fin.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  SubdivisionForest forest(fin);
  EXPECT_FALSE(forest.refine_leaf(0));
  EXPECT_EQ(forest.leaf_count(), 3u);
}

TEST(SubdivisionForest, LocateLeafFindsTheLeafContainingThePoint) {
  SubdivisionForest forest(single_triangle(8.0));
  std::mt19937 rng(3);
  for (int i = 0; i < 200; ++i) {
    NodeId id = 0;
    while (!forest.node(id).is_leaf()) id = forest.node(id).first_child + (rng() & 1);
    forest.refine_leaf(id);
  }
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 500; ++i) {
    double b1 = u(rng), b2 = u(rng);
    if (b1 + b2 > 1) b1 = 1 - b1, b2 = 1 - b2;
    const auto c = forest.corners(0);
    const Vec3 p = c[0] + b1 * (c[1] - c[0]) + b2 * (c[2] - c[0]);
    const NodeId leaf = forest.locate_leaf(0, p);
    ASSERT_TRUE(forest.node(leaf).is_leaf());
    const auto l = forest.corners(leaf);
    // p lies in the leaf: its three sub-areas add up to the leaf's area.
    const double parts =
        0.5 * ((l[1] - p).cross(l[2] - p).norm() + (l[2] - p).cross(l[0] - p).norm() +
               (l[0] - p).cross(l[1] - p).norm());
    EXPECT_NEAR(parts, forest.area(leaf), 1e-9);
  }
}

}  // namespace
}  // namespace shotpaint
