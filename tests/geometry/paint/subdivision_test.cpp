#include "shotpaint/geometry/paint/subdivision.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

#include "geometry/paint_test_meshes.h"
#include "shotpaint/geometry/errors.h"

namespace shotpaint {
namespace {

std::vector<std::uint32_t> all_roots(const SubdivisionForest& forest) {
  std::vector<std::uint32_t> roots(forest.base_triangle_count());
  std::iota(roots.begin(), roots.end(), 0u);
  return roots;
}

TEST(Subdivision, EveryLeafMeetingTheInfluenceSphereIsShorterThanDPrime) {
  SubdivisionForest forest(test::flat_grid(4, 10.0));
  const Capsule sphere{Vec3(4.1, 5.3, 0.0), Vec3(4.1, 5.3, 0.0), 1.5};
  const double d_prime = 0.05;
  const auto roots = all_roots(forest);
  const RefineResult r = refine_region(forest, sphere, roots, {d_prime, std::nullopt});
  EXPECT_GT(r.leaves_added, 1000u);
  EXPECT_EQ(r.blocked, 0u);
  std::vector<NodeId> inside;
  collect_leaves(forest, sphere, roots, inside);
  ASSERT_GT(inside.size(), 1000u);
  for (NodeId leaf : inside) ASSERT_LT(forest.longest_edge_length(leaf), d_prime);
  // Far away nothing changed size: the corner squares are still two triangles each.
  const Capsule far_corner{Vec3(9.9, 0.1, 0), Vec3(9.9, 0.1, 0), 0.05};
  std::vector<NodeId> corner;
  collect_leaves(forest, far_corner, roots, corner);
  for (NodeId leaf : corner) EXPECT_GT(forest.longest_edge_length(leaf), 1.0);
  EXPECT_EQ(test::census(extract_leaf_mesh(forest).mesh).boundary_length,
            test::census(test::flat_grid(4, 10.0)).boundary_length)
      << "border split consistently, no crack";
}

// A dab inside one huge triangle: the work must not grow with the triangle.
TEST(Subdivision, DabInsideAHugeTriangleStaysLocal) {
  const double r_tool = 1.0;
  std::vector<std::size_t> added;
  for (double edge_factor : {10.0, 100.0, 1000.0, 10000.0}) {
    const TriangleMesh tri = test::single_triangle(edge_factor * r_tool);
    SubdivisionForest forest(tri);
    const Vec3 centre = (tri.positions[0] + tri.positions[1] + tri.positions[2]) / 3.0;
    const Capsule influence{centre, centre, 3.0 * r_tool};
    const auto roots = all_roots(forest);
    added.push_back(
        refine_region(forest, influence, roots, {0.1 * r_tool, std::nullopt}).leaves_added);
    std::vector<NodeId> inside;
    collect_leaves(forest, influence, roots, inside);
    for (NodeId leaf : inside) ASSERT_LT(forest.longest_edge_length(leaf), 0.1 * r_tool);
    // Leaves outside the influence sphere are few: only the descent's siblings.
    // Outside the sphere only a graded ring and the descent's siblings remain.
    EXPECT_LT(forest.leaf_count() - inside.size(), inside.size() / 8) << "edge " << edge_factor;
  }
  // The triangle's area grows a millionfold; the work does not grow with it.
  // Counts still vary by up to ~2.5x because halving edges lands the final
  // leaf size anywhere in [d'/2, d') depending on the ratio edge / d'.
  const auto [lo, hi] = std::minmax_element(added.begin(), added.end());
  EXPECT_LT(static_cast<double>(*hi), 3.0 * static_cast<double>(*lo));
  EXPECT_GT(*lo, 1000u);
}

TEST(Subdivision, SkippingTheAlreadyRefinedRegionGivesTheSameForest) {
  const TriangleMesh grid = test::flat_grid(6, 6.0);
  SubdivisionForest full(grid), pruned(grid);
  const auto roots = all_roots(full);
  std::optional<Capsule> previous;
  for (int i = 0; i < 12; ++i) {
    const Vec3 a(1.0 + 0.3 * i, 2.0 + 0.1 * i, 0.0), b(1.3 + 0.3 * i, 2.1 + 0.1 * i, 0.0);
    const Capsule region{a, b, 0.9};
    refine_region(full, region, roots, {0.04, std::nullopt});
    refine_region(pruned, region, roots, {0.04, previous});
    previous = region;
  }
  EXPECT_EQ(full.leaf_count(), pruned.leaf_count());
  EXPECT_TRUE(full == pruned);
}

TEST(Subdivision, RejectsNonPositiveEdgeLength) {
  SubdivisionForest forest(test::single_triangle(1.0));
  const Capsule s{Vec3::Zero(), Vec3::Zero(), 1.0};
  const std::vector<std::uint32_t> roots{0};
  EXPECT_THROW(refine_region(forest, s, roots, {0.0, std::nullopt}), InvalidInputError);
  EXPECT_THROW(refine_region(forest, s, roots, {std::nan(""), std::nullopt}), InvalidInputError);
}

}  // namespace
}  // namespace shotpaint
