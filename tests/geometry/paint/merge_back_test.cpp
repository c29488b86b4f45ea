#include "shotpaint/geometry/paint/merge_back.h"

#include <gtest/gtest.h>

#include <random>

#include "geometry/paint_test_meshes.h"
#include "shotpaint/geometry/paint/painted_mesh.h"

namespace shotpaint {
namespace {

using test::sample_at;

TEST(MergeBack, OverpaintingEverythingWithOneMaterialRestoresTheBaseTriangles) {
  const TriangleMesh base = test::sphere(2);  // 128 triangles
  PaintedMesh mesh(base);
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  // Detailed paint first, so there is plenty to merge later.
  for (int i = 0; i < 40; ++i) {
    const Vec3 p = test::on_surface(base, Vec3(n(rng), n(rng), n(rng)).normalized());
    mesh.paint_stroke(Stroke{i, {sample_at(p, 0.08, static_cast<Material>(1 + i % 3))}});
  }
  ASSERT_GT(mesh.forest().leaf_count(), 10 * base.triangles.size());
  // Then cover the whole sphere with material 4 using big dabs.
  for (int i = 0; i < 400; ++i) {
    const Vec3 p = test::on_surface(base, Vec3(n(rng), n(rng), n(rng)).normalized());
    mesh.paint_stroke(Stroke{100 + i, {sample_at(p, 0.9, 4)}});
  }
  const auto areas = mesh.material_areas();
  double total = 0;
  for (double a : areas) total += a;
  ASSERT_NEAR(areas[4], total, 1e-9) << "the big dabs covered everything";
  EXPECT_EQ(mesh.forest().leaf_count(), base.triangles.size());
  EXPECT_EQ(mesh.forest().live_vertex_count(), base.positions.size());
}

TEST(MergeBack, MergingNeverChangesThePainting) {
  const TriangleMesh grid = test::flat_grid(4, 4.0);
  SubdivisionForest forest(grid);
  std::mt19937 rng(9);
  for (int i = 0; i < 3000; ++i) {
    NodeId id = rng() % forest.base_triangle_count();
    while (!forest.node(id).is_leaf()) id = forest.node(id).first_child + (rng() & 1);
    forest.refine_leaf(id);
  }
  // Paint a half-plane, so some families are uniform and some are not.
  for (NodeId root = 0; root < forest.base_triangle_count(); ++root) {
    forest.for_each_leaf(root, [&](NodeId leaf) {
      const auto c = forest.corners(leaf);
      if ((c[0] + c[1] + c[2]).x() / 3.0 < 1.7) forest.set_material(leaf, 1);
    });
  }
  auto painted_area = [&] {
    double a = 0;
    for (NodeId root = 0; root < forest.base_triangle_count(); ++root)
      forest.for_each_leaf(root, [&](NodeId l) {
        if (forest.node(l).material == 1) a += forest.area(l);
      });
    return a;
  };
  const double before = painted_area();
  const std::size_t leaves_before = forest.leaf_count();
  const std::size_t merges = merge_everywhere(forest);
  EXPECT_GT(merges, 100u);
  EXPECT_LT(forest.leaf_count(), leaves_before);
  EXPECT_NEAR(painted_area(), before, 1e-12);
  EXPECT_EQ(test::census(extract_leaf_mesh(forest).mesh).boundary_length,
            test::census(grid).boundary_length);
  test::expect_neighbor_links(forest);
}

TEST(MergeBack, NodesInTheKeptRegionAreDeferred) {
  SubdivisionForest forest(test::flat_grid(1, 1.0));
  ASSERT_TRUE(forest.refine_leaf(0));
  const Capsule keep{Vec3(0.5, 0.5, 0), Vec3(0.5, 0.5, 0), 0.1};
  std::vector<NodeId> deferred;
  std::vector<NodeId> candidates{0, 1};
  EXPECT_EQ(merge_uniform(forest, candidates, MergeOptions{&keep}, &deferred), 0u);
  EXPECT_EQ(deferred.size(), 2u);
  EXPECT_EQ(merge_uniform(forest, deferred), 1u);
  EXPECT_EQ(forest.leaf_count(), 2u);
}

TEST(MergeBack, ABudgetLeavesTheRestForLater) {
  // A 4x4 grid refined twice everywhere, all one material: everything can
  // merge, but one visit per call merges at most one family.
  SubdivisionForest forest(test::flat_grid(4, 1.0));
  for (int round = 0; round < 2; ++round) {
    const std::size_t n = forest.node_capacity();
    for (NodeId id = 0; id < n; ++id) {
      if (forest.node(id).alive && forest.node(id).is_leaf()) forest.refine_leaf(id);
    }
  }
  const std::size_t refined = forest.leaf_count();
  ASSERT_GT(refined, 4u * 4u * 2u * 3u);
  std::vector<NodeId> candidates;
  for (NodeId id = 0; id < forest.node_capacity(); ++id) {
    if (forest.node(id).alive && !forest.node(id).is_leaf()) candidates.push_back(id);
  }
  const std::size_t before = candidates.size();
  std::size_t merges = merge_uniform(forest, candidates, MergeOptions{nullptr, 1});
  EXPECT_LE(merges, 1u);
  EXPECT_GE(candidates.size(), before - 1);
  std::size_t calls = 1;
  while (!candidates.empty()) {
    merges += merge_uniform(forest, candidates, MergeOptions{nullptr, 5});
    ++calls;
  }
  EXPECT_GT(calls, before / 5);
  EXPECT_EQ(forest.leaf_count(), 4u * 4u * 2u);  // back to the base grid
  // Each merge removes one leaf (a border edge) or two (a pair).
  EXPECT_GE(merges, (refined - forest.leaf_count()) / 2);
  EXPECT_LE(merges, refined - forest.leaf_count());
}

}  // namespace
}  // namespace shotpaint
