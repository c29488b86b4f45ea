#include "shotpaint/geometry/io/mmu_segmentation.h"

#include <gtest/gtest.h>

#include <random>

#include "geometry/paint_test_meshes.h"
#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/paint/leaf_mesh.h"

namespace shotpaint {
namespace {

using test::flat_grid;
using test::sphere;

PaintTreeNode leaf(Material state) { return PaintTreeNode{0, 0, state}; }
PaintTreeNode split(int sides, int special) {
  return PaintTreeNode{static_cast<std::uint8_t>(sides), static_cast<std::uint8_t>(special), 0};
}

void expect_same_tree(const PaintTree& a, const PaintTree& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].split_sides, b[i].split_sides) << "node " << i;
    if (a[i].split_sides == 0) {
      EXPECT_EQ(a[i].state, b[i].state) << "node " << i;
    } else {
      EXPECT_EQ(a[i].special_side, b[i].special_side) << "node " << i;
    }
  }
}

void expect_same_leaves(const SubdivisionForest& a, const SubdivisionForest& b) {
  const LeafMesh la = extract_leaf_mesh(a), lb = extract_leaf_mesh(b);
  ASSERT_EQ(la.mesh.triangles.size(), lb.mesh.triangles.size());
  EXPECT_EQ(la.mesh.triangles, lb.mesh.triangles);
  EXPECT_EQ(la.materials, lb.materials);
  EXPECT_EQ(la.base_of, lb.base_of);
  ASSERT_EQ(la.mesh.positions.size(), lb.mesh.positions.size());
  for (std::size_t i = 0; i < la.mesh.positions.size(); ++i) {
    ASSERT_EQ(la.mesh.positions[i], lb.mesh.positions[i]) << "vertex " << i;
  }
}

struct Example {
  PaintTree tree;
  const char* text;
};

// The worked values PrusaSlicer 2.5 reads back to the same painting.
std::vector<Example> prusaslicer_examples() {
  return {{{leaf(1)}, "4"},
          {{leaf(2)}, "8"},
          {{leaf(3)}, "0C"},
          {{leaf(4)}, "1C"},
          {{leaf(15)}, "CC"},
          {{split(1, 0), leaf(1), leaf(0)}, "401"},
          {{split(1, 0), leaf(2), leaf(3)}, "80C1"},
          {{split(3, 0), leaf(1), leaf(2), leaf(3), leaf(0)}, "480C03"}};
}

TEST(MmuSegmentation, EncodesPrusaSlicerWorkedExamples) {
  for (const Example& e : prusaslicer_examples()) EXPECT_EQ(encode_paint_tree(e.tree), e.text);
}

TEST(MmuSegmentation, DecodesPrusaSlicerWorkedExamples) {
  for (const Example& e : prusaslicer_examples()) {
    SCOPED_TRACE(e.text);
    expect_same_tree(decode_paint_tree(e.text, 0), e.tree);
  }
}

TEST(MmuSegmentation, SpecialSideAndNestingAreEncoded) {
  // split2 s=1 with children (split1 s=2 -> 1, 0), 5, 0: nibbles in stream
  // order 0x6, 0x0, 0xC 0x2, 0x9, 0x0, 0x4 -> reversed.
  const PaintTree tree = {split(2, 1), split(1, 2), leaf(1), leaf(0), leaf(5), leaf(0)};
  EXPECT_EQ(encode_paint_tree(tree), "4092C06");
  expect_same_tree(decode_paint_tree("4092C06", 0), tree);
  // split3 with states 2, 3, 4, 1: nibbles 0x3, 0x4, 0xC 0x1, 0xC 0x0, 0x8.
  EXPECT_EQ(encode_paint_tree({split(3, 0), leaf(2), leaf(3), leaf(4), leaf(1)}), "80C1C43");
}

TEST(MmuSegmentation, MaterialsMapToToolsThroughStates) {
  EXPECT_EQ(prusa_state_of(0), 0);  // the object's extruder, T0
  EXPECT_EQ(prusa_state_of(1), 2);  // extruder 2, T1
  EXPECT_EQ(prusa_state_of(14), 15);
  EXPECT_THROW(prusa_state_of(15), InvalidInputError);
  EXPECT_EQ(material_of_prusa_state(1), 0);  // extruder 1 is the base's extruder
  for (Material m = 0; m < 15; ++m) EXPECT_EQ(material_of_prusa_state(prusa_state_of(m)), m);
}

// A random tree of up to `depth` levels with states 0..15.
void random_subtree(std::mt19937& rng, int depth, PaintTree& out) {
  std::uniform_int_distribution<int> sides(0, 3), special(0, 2), state(0, 15);
  const int s = depth > 0 ? sides(rng) : 0;
  if (s == 0) {
    out.push_back(leaf(static_cast<Material>(state(rng))));
    return;
  }
  out.push_back(split(s, s == 3 ? 0 : special(rng)));
  for (int k = 0; k <= s; ++k) random_subtree(rng, depth - 1, out);
}

TEST(MmuSegmentation, RandomTreesRoundTrip) {
  std::mt19937 rng(20240611);
  std::size_t longest = 0;
  for (int i = 0; i < 500; ++i) {
    PaintTree tree;
    random_subtree(rng, 1 + i % 6, tree);
    const std::string text = encode_paint_tree(tree);
    longest = std::max(longest, text.size());
    for (char c : text) ASSERT_TRUE((c >= '0' && c <= '9') || (c >= 'A' && c <= 'F')) << text;
    expect_same_tree(decode_paint_tree(text, 3), tree);
  }
  EXPECT_GT(longest, 50u);  // the sample did contain deep trees
}

TEST(MmuSegmentation, DecodeRejectsTruncatedAndBadText) {
  const auto where_of = [](const char* text) -> std::string {
    try {
      decode_paint_tree(text, 7);
    } catch (const ParseError& e) {
      return e.where() + " | " + e.what();
    }
    return "no error";
  };
  for (const char* bad :
       {"1", "01", "C", "3", "4a", "80c1", "4G", " 4", "FC", "00D", "44", "0401"}) {
    SCOPED_TRACE(bad);
    EXPECT_THROW(decode_paint_tree(bad, 7), ParseError);
    EXPECT_NE(where_of(bad).find("triangle 7"), std::string::npos) << where_of(bad);
  }
  EXPECT_NE(where_of("1").find("truncated"), std::string::npos);
  EXPECT_NE(where_of("4a").find("upper-case"), std::string::npos);
  EXPECT_NE(where_of("FC").find("state 18"), std::string::npos);
  EXPECT_NE(where_of("0401").find("1 more precede"), std::string::npos);
  EXPECT_TRUE(decode_paint_tree("", 0).empty());
}

TEST(MmuSegmentation, EncodeRejectsMalformedTrees) {
  EXPECT_THROW(encode_paint_tree({split(1, 0), leaf(1)}), InvalidInputError);
  EXPECT_THROW(encode_paint_tree({leaf(1), leaf(2)}), InvalidInputError);
  EXPECT_THROW(encode_paint_tree({leaf(16)}), InvalidInputError);
  EXPECT_THROW(encode_paint_tree({split(1, 3), leaf(1), leaf(2)}), InvalidInputError);
}

// A painted sphere: some leaves refined (with propagation), several materials.
SubdivisionForest painted_sphere() {
  SubdivisionForest forest(sphere(1));
  std::mt19937 rng(7);
  for (int round = 0; round < 60; ++round) {
    std::vector<NodeId> leaves;
    forest.for_each_leaf(static_cast<NodeId>(round % 5), [&](NodeId l) { leaves.push_back(l); });
    forest.refine_leaf(leaves[rng() % leaves.size()]);
  }
  for (NodeId root = 0; root < forest.base_triangle_count(); ++root) {
    forest.for_each_leaf(root, [&](NodeId l) {
      if (rng() % 3 != 0) forest.set_material(l, static_cast<Material>(rng() % 6));
    });
  }
  // Merge some pairs back, as erasing does: the structure is then not a plain
  // sequence of refinements any more.
  int merges = 0;
  for (int round = 0; round < 40; ++round) {
    std::vector<NodeId> leaves;
    forest.for_each_leaf(static_cast<NodeId>(round % 5), [&](NodeId l) { leaves.push_back(l); });
    const NodeId parent = forest.node(leaves[rng() % leaves.size()]).parent;
    if (parent == kNone) continue;
    const Material m = static_cast<Material>(rng() % 6);
    for (NodeId p : {parent, forest.partner_of(parent)}) {
      if (p == kNone || forest.node(p).is_leaf()) continue;
      for (NodeId c : {forest.node(p).first_child, forest.node(p).first_child + 1}) {
        if (forest.node(c).is_leaf()) forest.set_material(c, m);
      }
    }
    merges += forest.try_merge(parent);
  }
  EXPECT_GT(merges, 5);
  return forest;
}

TEST(MmuSegmentation, TreeOfForestMirrorsItsSplits) {
  SubdivisionForest forest(flat_grid(1, 1.0));
  ASSERT_TRUE(forest.refine_leaf(0));  // splits triangles 0 and 1 on their shared diagonal
  const NodeId first = forest.node(0).first_child;
  forest.set_material(first, 2);
  const PaintTree tree = paint_tree_of(forest, 0);
  ASSERT_EQ(tree.size(), 3u);
  EXPECT_EQ(tree[0].split_sides, 1);
  EXPECT_EQ(tree[0].special_side, forest.node(0).split_vertex);
  EXPECT_EQ(tree[1].state, 3);  // material 2 prints with extruder 3
  EXPECT_EQ(tree[2].state, 0);
  EXPECT_EQ(mmu_segmentation_of(forest, 0), encode_paint_tree(tree));
  // Triangle 1 (0, 3, 2) is split on its diagonal (edge 0, split vertex 2) but
  // unpainted: it still needs its tree, nibbles 0x9, 0x0, 0x0.
  ASSERT_EQ(forest.node(1).split_vertex, 2);
  EXPECT_EQ(mmu_segmentation_of(forest, 1), "009");
  SubdivisionForest plain(flat_grid(1, 1.0));
  EXPECT_EQ(mmu_segmentation_of(plain, 0), "");
  plain.set_material(1, 4);
  EXPECT_EQ(mmu_segmentation_of(plain, 1), "2C");  // state 5
  plain.set_material(1, 15);
  EXPECT_THROW(mmu_segmentation_of(plain, 1), InvalidInputError);
}

TEST(MmuSegmentation, OwnTreesAreRebuiltExactly) {
  const SubdivisionForest painted = painted_sphere();
  std::vector<PaintTree> trees;
  for (NodeId root = 0; root < painted.base_triangle_count(); ++root) {
    trees.push_back(decode_paint_tree(mmu_segmentation_of(painted, root), root));
  }
  SubdivisionForest rebuilt(sphere(1));
  EXPECT_EQ(apply_paint_trees(rebuilt, trees), 0u);
  EXPECT_GT(rebuilt.leaf_count(), 2 * rebuilt.base_triangle_count());
  expect_same_leaves(painted, rebuilt);
}

// A single right triangle (0,0), (4,0), (0,4): its longest edge is v1-v2.
TriangleMesh right_triangle() {
  TriangleMesh m;
  m.positions = {Vec3(0, 0, 0), Vec3(4, 0, 0), Vec3(0, 4, 0)};
  m.triangles = {{0, 1, 2}};
  return m;
}

// Probes a grid over triangle 0 of `forest`. A probe's leaf that lies wholly
// in one cell of the painting (its corners, pulled slightly inwards, all get
// the same expected state; cells are convex) must carry that state; a leaf
// that straddles a border must be no longer than `straddle_edge`. Returns how
// many probes fell in whole-cell leaves.
template <class Expected>
int check_probes(const SubdivisionForest& forest, double straddle_edge, Expected expected) {
  const auto c = forest.corners(0);
  int checked = 0;
  constexpr int n = 40;
  for (int i = 1; i < n; ++i) {
    for (int j = 1; i + j < n; ++j) {
      const Vec3 p = c[0] + (c[1] - c[0]) * i / n + (c[2] - c[0]) * j / n;
      const NodeId leaf = forest.locate_leaf(0, p);
      const auto corners = forest.corners(leaf);
      const Vec3 centroid = (corners[0] + corners[1] + corners[2]) / 3.0;
      bool whole = true;
      for (const Vec3& q : corners)
        whole &= expected(q + 1e-6 * (centroid - q)) == expected(centroid);
      if (whole) {
        EXPECT_EQ(forest.node(leaf).material, expected(centroid)) << p.transpose();
        ++checked;
      } else {
        EXPECT_LE(forest.longest_edge_length(leaf), straddle_edge) << p.transpose();
      }
    }
  }
  return checked;
}

TEST(MmuSegmentation, PrusaSlicerFourWaySplitIsResampled) {
  SubdivisionForest forest(right_triangle());
  // Cells: 0 at v0 (material 1), 1 at v1 (2), 2 at v2 (3), 3 in the middle (0).
  const PaintTree tree = {split(3, 0), leaf(2), leaf(3), leaf(4), leaf(1)};
  EXPECT_EQ(apply_paint_trees(forest, {tree}), 1u);
  EXPECT_GT(forest.leaf_count(), 4u);
  const auto expected = [](const Vec3& p) -> Material {
    if (p.x() >= 2) return 2;
    if (p.y() >= 2) return 3;
    return p.x() + p.y() < 2 ? 1 : 0;
  };
  for (const auto& [p, state] : std::vector<std::pair<Vec3, Material>>{{Vec3(0.5, 0.5, 0), 1},
                                                                       {Vec3(3.2, 0.3, 0), 2},
                                                                       {Vec3(0.3, 3.2, 0), 3},
                                                                       {Vec3(1.4, 1.4, 0), 0}}) {
    EXPECT_EQ(forest.node(forest.locate_leaf(0, p)).material, state) << p.transpose();
  }
  // Bisecting this triangle three times draws the lines x = 2, y = 2 and
  // x + y = 2, so the resampled painting is exact: a quarter each.
  std::array<double, 4> area{};
  forest.for_each_leaf(0, [&](NodeId l) { area[forest.node(l).material] += forest.area(l); });
  for (int s = 0; s < 4; ++s) EXPECT_NEAR(area[s], 2.0, 1e-12) << "state " << s;
  // No leaf straddles a border, so every probe is checked.
  EXPECT_EQ(check_probes(forest, 0.0, expected), 741);
}

TEST(MmuSegmentation, FourWaySplitOfAnUnalignedTriangleIsResampled) {
  // The midlines of this triangle are not bisection lines: the borders are
  // approximated by small leaves.
  SubdivisionForest forest(test::single_triangle(8.0));
  EXPECT_EQ(apply_paint_trees(forest, {{split(3, 0), leaf(2), leaf(3), leaf(4), leaf(1)}}), 1u);
  const auto c = forest.corners(0);
  const auto expected = [&](const Vec3& p) -> Material {
    // Which side of each midline p lies on, in barycentric terms.
    const Vec3 n = (c[1] - c[0]).cross(c[2] - c[0]);
    const auto bary = [&](int k) {
      const Vec3& a = c[(k + 1) % 3];
      const Vec3& b = c[(k + 2) % 3];
      return (b - a).cross(p - a).dot(n) / n.squaredNorm();
    };
    if (bary(0) > 0.5) return 1;
    if (bary(1) > 0.5) return 2;
    if (bary(2) > 0.5) return 3;
    return 0;
  };
  // Straddling leaves are at most a quarter of a cell's longest edge, which is
  // half the base triangle's.
  const int checked = check_probes(forest, 0.125 * forest.longest_edge_length(0), expected);
  EXPECT_GT(checked, 600);
  double total = 0;
  std::array<double, 4> area{};
  forest.for_each_leaf(0, [&](NodeId l) {
    area[forest.node(l).material] += forest.area(l);
    total += forest.area(l);
  });
  for (int s = 0; s < 4; ++s) EXPECT_NEAR(area[s] / total, 0.25, 0.03) << "state " << s;
  test::expect_neighbor_links(forest);
}

TEST(MmuSegmentation, NonLongestEdgeSplitIsResampled) {
  SubdivisionForest forest(right_triangle());
  // Split on the edge opposite v1 (v2-v0, not the longest): (v1, v2, m), (m, v0, v1).
  const PaintTree tree = {split(1, 1), leaf(5), leaf(2)};
  EXPECT_EQ(apply_paint_trees(forest, {tree}), 1u);
  // The split runs from v1 (4,0) to m = (0,2); below it is state 2 (material 1).
  const auto expected = [](const Vec3& p) -> Material { return p.x() + 2 * p.y() < 4 ? 1 : 4; };
  EXPECT_EQ(forest.node(forest.locate_leaf(0, Vec3(0.3, 0.3, 0))).material, 1);
  EXPECT_EQ(forest.node(forest.locate_leaf(0, Vec3(0.3, 3.5, 0))).material, 4);
  // The finer cell's longest edge is |(0,2)-(4,0)| = 4.47.
  EXPECT_GT(check_probes(forest, 0.25 * std::sqrt(20.0), expected), 500);
}

TEST(MmuSegmentation, UniformForeignTreeNeedsNoRefinement) {
  SubdivisionForest forest(right_triangle());
  EXPECT_EQ(apply_paint_trees(forest, {decode_paint_tree("88883", 0)}), 1u);
  EXPECT_EQ(forest.leaf_count(), 1u);
  EXPECT_EQ(forest.node(0).material, 1);  // state 2
}

TEST(MmuSegmentation, ForeignAndOwnTreesMix) {
  const TriangleMesh grid = flat_grid(2, 4.0);
  SubdivisionForest own(grid);
  ASSERT_TRUE(own.refine_leaf(0));
  own.set_material(own.node(0).first_child, 3);
  std::vector<PaintTree> trees;
  for (NodeId r = 0; r < own.base_triangle_count(); ++r) {
    trees.push_back(decode_paint_tree(mmu_segmentation_of(own, r), r));
  }
  // Triangle 5 (far from 0 and 1) gets a PrusaSlicer split.
  trees[5] = decode_paint_tree("480C03", 5);
  SubdivisionForest forest(grid);
  EXPECT_EQ(apply_paint_trees(forest, trees), 1u);
  const ForestNode& root0 = forest.node(0);
  ASSERT_FALSE(root0.is_leaf());
  EXPECT_EQ(forest.node(root0.first_child).material, 3);
  EXPECT_EQ(forest.node(root0.first_child + 1).material, 0);
  EXPECT_FALSE(forest.node(5).is_leaf());
  test::expect_neighbor_links(forest);
}

TEST(MmuSegmentation, ApplyRejectsWrongTreeCount) {
  SubdivisionForest forest(flat_grid(1, 1.0));
  EXPECT_THROW(apply_paint_trees(forest, {PaintTree{}}), InvalidInputError);
}

}  // namespace
}  // namespace shotpaint
