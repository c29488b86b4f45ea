#include "shotpaint/geometry/io/mmu_segmentation.h"

#include <Eigen/Core>
#include <algorithm>
#include <bit>
#include <string>

#include "shotpaint/geometry/errors.h"

namespace shotpaint {
namespace {

constexpr const char* kAttribute = "slic3rpe:mmu_segmentation";
// What PrusaSlicer's extruder states reach: material m is state m + 1.
constexpr Material kMaxState = kMaterialsIn3mf;
constexpr Material kMixed = 0xFF;  // a subtree holding more than one state
// Resampling stops this many bisections below the base triangle (12 halvings
// of the edge length), which bounds the leaf count of a hostile file.
constexpr int kMaxResampleDepth = 24;
// Leaves that straddle a border end at most a quarter as long as the finest
// painted cell they touch, so a border moves by a fraction of the file's own
// resolution.
constexpr double kResampleFactor = 0.25;

int child_count(const PaintTreeNode& n) { return n.split_sides == 0 ? 0 : n.split_sides + 1; }

// end[i] = one past the last node of i's subtree, for a pre-order tree in
// which every node's children follow it. Throws InvalidInputError when the
// array is not exactly one complete tree.
std::vector<std::uint32_t> subtree_ends(const PaintTree& tree) {
  std::vector<std::uint32_t> end(tree.size());
  struct Open {
    std::uint32_t node;
    int remaining;
  };
  std::vector<Open> open;
  for (std::uint32_t i = 0; i < tree.size(); ++i) {
    if (i > 0 && open.empty()) {
      throw InvalidInputError("paint tree: nodes follow the end of the tree at node " +
                              std::to_string(i));
    }
    if (tree[i].split_sides > 3) {
      throw InvalidInputError("paint tree: node " + std::to_string(i) + " splits " +
                              std::to_string(tree[i].split_sides) + " sides (at most 3)");
    }
    if (child_count(tree[i]) > 0) {
      open.push_back({i, child_count(tree[i])});
      continue;
    }
    end[i] = i + 1;
    while (!open.empty() && --open.back().remaining == 0) {
      end[open.back().node] = i + 1;
      open.pop_back();
    }
  }
  if (!open.empty()) throw InvalidInputError("paint tree: the last split node lacks children");
  return end;
}

// Children of node i, first child first.
std::vector<std::uint32_t> children_of(const PaintTree& tree, const std::vector<std::uint32_t>& end,
                                       std::uint32_t i) {
  std::vector<std::uint32_t> out;
  std::uint32_t c = i + 1;
  for (int k = 0; k < child_count(tree[i]); ++k) {
    out.push_back(c);
    c = end[c];
  }
  return out;
}

char hex_digit(int nibble) { return "0123456789ABCDEF"[nibble]; }

// Corners of each child in PrusaSlicer's split layouts; `p` is the parent,
// rotated so that p[0] is the special side's vertex.
template <class P>
std::vector<std::array<P, 3>> split_layout(const std::array<P, 3>& parent, int sides, int special) {
  const P a = parent[special % 3], b = parent[(special + 1) % 3], c = parent[(special + 2) % 3];
  const P m_ab = (a + b) * 0.5, m_bc = (b + c) * 0.5, m_ca = (c + a) * 0.5;
  switch (sides) {
    case 1:
      return {{a, b, m_bc}, {m_bc, c, a}};
    case 2:
      return {{a, m_ab, m_ca}, {m_ab, b, m_ca}, {b, c, m_ca}};
    default:
      return {{a, m_ab, m_ca}, {m_ab, b, m_bc}, {m_bc, c, m_ca}, {m_ab, m_bc, m_ca}};
  }
}

// ---- Exact rebuild of trees Shotpaint wrote -------------------------------

// Splits the forest along a tree of one-split nodes, each of which must be the
// longest-edge bisection refine_leaf performs. Returns false when the tree is
// not such a tree (the forest may then be partly refined).
bool rebuild_tree(SubdivisionForest& forest, NodeId root, const PaintTree& tree,
                  const std::vector<std::uint32_t>& end) {
  std::vector<std::pair<std::uint32_t, NodeId>> stack{{0, root}};
  while (!stack.empty()) {
    const auto [t, f] = stack.back();
    stack.pop_back();
    const PaintTreeNode& n = tree[t];
    if (n.split_sides == 0) continue;
    if (n.split_sides != 1) return false;
    if (forest.node(f).is_leaf()) {
      if (n.special_side != (forest.longest_edge(f) + 2) % 3) return false;
      if (!forest.refine_leaf(f)) return false;
    }
    const ForestNode& node = forest.node(f);
    if (node.split_vertex != n.special_side) return false;
    stack.push_back({t + 1, node.first_child});
    stack.push_back({end[t + 1], node.first_child + 1});
  }
  return true;
}

// Whether the forest below `root` has exactly the tree's splits.
bool forest_matches(const SubdivisionForest& forest, NodeId root, const PaintTree& tree,
                    const std::vector<std::uint32_t>& end) {
  std::vector<std::pair<std::uint32_t, NodeId>> stack{{0, root}};
  while (!stack.empty()) {
    const auto [t, f] = stack.back();
    stack.pop_back();
    const PaintTreeNode& n = tree[t];
    const ForestNode& node = forest.node(f);
    if (n.split_sides == 0) {
      if (!node.is_leaf()) return false;
      continue;
    }
    if (n.split_sides != 1 || node.is_leaf() || node.split_vertex != n.special_side) return false;
    stack.push_back({t + 1, node.first_child});
    stack.push_back({end[t + 1], node.first_child + 1});
  }
  return true;
}

void set_tree_materials(SubdivisionForest& forest, NodeId root, const PaintTree& tree,
                        const std::vector<std::uint32_t>& end) {
  std::vector<std::pair<std::uint32_t, NodeId>> stack{{0, root}};
  while (!stack.empty()) {
    const auto [t, f] = stack.back();
    stack.pop_back();
    if (tree[t].split_sides == 0) {
      forest.set_material(f, material_of_prusa_state(tree[t].state));
      continue;
    }
    const NodeId first = forest.node(f).first_child;
    stack.push_back({t + 1, first});
    stack.push_back({end[t + 1], first + 1});
  }
}

// ---- Resampling of any other tree ------------------------------------------

using Vec2 = Eigen::Vector2d;
using Tri2 = std::array<Vec2, 3>;

// Every point of a tree is given by (u, v) in the base triangle:
// p0 + u (p1 - p0) + v (p2 - p0). Midpoints are exact in these coordinates,
// so forest leaves and tree cells that share an edge share it exactly.
const Tri2 kBaseParams = {Vec2(0, 0), Vec2(1, 0), Vec2(0, 1)};

struct TreeGeometry {
  std::vector<Tri2> cell;         // per tree node
  std::vector<double> size;       // longest edge in 3D, per node
  std::vector<Material> uniform;  // the one material of the subtree, or kMixed
  std::vector<std::vector<std::uint32_t>> children;
};

TreeGeometry tree_geometry(const PaintTree& tree, const std::vector<std::uint32_t>& end,
                           const std::array<Vec3, 3>& base) {
  TreeGeometry g;
  const std::size_t n = tree.size();
  g.cell.resize(n);
  g.size.resize(n);
  g.uniform.resize(n);
  g.children.resize(n);
  g.cell[0] = kBaseParams;
  for (std::uint32_t i = 0; i < n; ++i) {  // pre-order: a parent precedes its children
    g.children[i] = children_of(tree, end, i);
    if (g.children[i].empty()) continue;
    const auto cells = split_layout(g.cell[i], tree[i].split_sides, tree[i].special_side);
    for (std::size_t k = 0; k < cells.size(); ++k) g.cell[g.children[i][k]] = cells[k];
  }
  const auto to_3d = [&](const Vec2& q) {
    return Vec3(base[0] + q.x() * (base[1] - base[0]) + q.y() * (base[2] - base[0]));
  };
  for (std::size_t i = n; i-- > 0;) {
    double longest = 0.0;
    for (int j = 0; j < 3; ++j) {
      longest = std::max(longest, (to_3d(g.cell[i][j]) - to_3d(g.cell[i][(j + 1) % 3])).norm());
    }
    g.size[i] = longest;
    if (g.children[i].empty()) {
      g.uniform[i] = material_of_prusa_state(tree[i].state);
      continue;
    }
    Material u = g.uniform[g.children[i][0]];
    for (std::uint32_t c : g.children[i]) {
      if (g.uniform[c] != u) u = kMixed;
    }
    g.uniform[i] = u;
  }
  return g;
}

double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// Whether the interiors of two triangles overlap (touching does not count):
// separating-axis test over the six edge normals.
bool interiors_overlap(const Tri2& p, const Tri2& q) {
  constexpr double kTouch = 1e-12;
  for (const Tri2* t : {&p, &q}) {
    for (int j = 0; j < 3; ++j) {
      const Vec2 e = (*t)[(j + 1) % 3] - (*t)[j];
      double p_lo = 1e300, p_hi = -1e300, q_lo = 1e300, q_hi = -1e300;
      for (int k = 0; k < 3; ++k) {
        const double sp = cross2(e, p[k] - (*t)[j]);
        const double sq = cross2(e, q[k] - (*t)[j]);
        p_lo = std::min(p_lo, sp);
        p_hi = std::max(p_hi, sp);
        q_lo = std::min(q_lo, sq);
        q_hi = std::max(q_hi, sq);
      }
      if (p_hi <= q_lo + kTouch || q_hi <= p_lo + kTouch) return false;
    }
  }
  return true;
}

// Smallest barycentric coordinate of x in t: >= 0 inside.
double inside_margin(const Tri2& t, const Vec2& x) {
  const double area = cross2(t[1] - t[0], t[2] - t[0]);
  if (area == 0.0) return -1e300;
  const double b0 = cross2(t[1] - x, t[2] - x) / area;
  const double b1 = cross2(t[2] - x, t[0] - x) / area;
  return std::min({b0, b1, 1.0 - b0 - b1});
}

Material material_at(const TreeGeometry& g, const Vec2& x) {
  std::uint32_t i = 0;
  while (g.uniform[i] == kMixed) {
    std::uint32_t best = g.children[i][0];
    for (std::uint32_t c : g.children[i]) {
      if (inside_margin(g.cell[c], x) > inside_margin(g.cell[best], x)) best = c;
    }
    i = best;
  }
  return g.uniform[i];
}

// (u, v) corners of a forest node, found by replaying the bisections from its root.
Tri2 forest_params(const SubdivisionForest& forest, NodeId id, int* depth) {
  std::vector<int> path;
  for (NodeId n = id; forest.node(n).parent != kNone; n = forest.node(n).parent) {
    path.push_back(static_cast<int>(n - forest.node(forest.node(n).parent).first_child));
  }
  *depth = static_cast<int>(path.size());
  Tri2 t = kBaseParams;
  NodeId n = id;
  while (forest.node(n).parent != kNone) n = forest.node(n).parent;
  for (auto it = path.rbegin(); it != path.rend(); ++it) {
    const auto halves = split_layout(t, 1, forest.node(n).split_vertex);
    t = halves[*it];
    n = forest.node(n).first_child + static_cast<NodeId>(*it);
  }
  return t;
}

struct Overlap {
  std::uint64_t materials = 0;  // bit k: material k occurs under the leaf
  double finest = 1e300;        // size of the smallest uniform cell met
};

Overlap overlap_with(const TreeGeometry& g, const Tri2& leaf) {
  Overlap o;
  std::vector<std::uint32_t> stack{0};
  while (!stack.empty()) {
    const std::uint32_t i = stack.back();
    stack.pop_back();
    if (!interiors_overlap(g.cell[i], leaf)) continue;
    if (g.uniform[i] != kMixed) {
      o.materials |= std::uint64_t{1} << g.uniform[i];
      o.finest = std::min(o.finest, g.size[i]);
    } else {
      stack.insert(stack.end(), g.children[i].begin(), g.children[i].end());
    }
  }
  return o;
}

void resample_tree(SubdivisionForest& forest, NodeId root, const PaintTree& tree,
                   const std::vector<std::uint32_t>& end) {
  const TreeGeometry g = tree_geometry(tree, end, forest.corners(root));
  std::vector<NodeId> work;
  forest.for_each_leaf(root, [&](NodeId leaf) { work.push_back(leaf); });
  while (!work.empty()) {
    const NodeId leaf = work.back();
    work.pop_back();
    if (!forest.node(leaf).is_leaf()) {  // split meanwhile by a neighbour's refinement
      forest.for_each_leaf(leaf, [&](NodeId l) { work.push_back(l); });
      continue;
    }
    int depth = 0;
    const Tri2 cell = forest_params(forest, leaf, &depth);
    const Overlap o = overlap_with(g, cell);
    if (std::popcount(o.materials) == 1) {
      forest.set_material(leaf, static_cast<Material>(std::countr_zero(o.materials)));
      continue;
    }
    const bool finer_needed = o.materials != 0 && depth < kMaxResampleDepth &&
                              forest.longest_edge_length(leaf) > kResampleFactor * o.finest;
    if (finer_needed && forest.refine_leaf(leaf)) {
      forest.for_each_leaf(leaf, [&](NodeId l) { work.push_back(l); });
      continue;
    }
    const Vec2 centroid = (cell[0] + cell[1] + cell[2]) / 3.0;
    forest.set_material(leaf, material_at(g, centroid));
  }
}

}  // namespace

Material prusa_state_of(Material material) {
  if (material >= kMaterialsIn3mf) {
    throw InvalidInputError("material " + std::to_string(material) +
                            " has no PrusaSlicer extruder state (materials 0.." +
                            std::to_string(kMaterialsIn3mf - 1) + " print with extruders 1.." +
                            std::to_string(kMaterialsIn3mf) + ")");
  }
  return material == 0 ? 0 : static_cast<Material>(material + 1);
}

Material material_of_prusa_state(Material state) {
  return state <= 1 ? 0 : static_cast<Material>(state - 1);
}

std::string encode_paint_tree(const PaintTree& tree) {
  if (tree.empty()) return "";
  const std::vector<std::uint32_t> end = subtree_ends(tree);
  std::vector<int> nibbles;
  // Pre-order with the children reversed: pushing them first-to-last onto the
  // stack pops the last child first.
  std::vector<std::uint32_t> stack{0};
  while (!stack.empty()) {
    const std::uint32_t i = stack.back();
    stack.pop_back();
    const PaintTreeNode& n = tree[i];
    if (n.split_sides > 0) {
      if (n.special_side > 2) {
        throw InvalidInputError("paint tree: node " + std::to_string(i) + " has special side " +
                                std::to_string(n.special_side));
      }
      nibbles.push_back(n.split_sides | n.special_side << 2);
      for (std::uint32_t c : children_of(tree, end, i)) stack.push_back(c);
    } else if (n.state < 3) {
      nibbles.push_back(n.state << 2);
    } else if (n.state <= kMaxState) {
      nibbles.push_back(0xC);
      nibbles.push_back(n.state - 3);
    } else {
      throw InvalidInputError("paint tree: state " + std::to_string(n.state) +
                              " exceeds the 15 that PrusaSlicer's encoding carries");
    }
  }
  std::string text(nibbles.size(), '0');
  for (std::size_t k = 0; k < nibbles.size(); ++k)
    text[nibbles.size() - 1 - k] = hex_digit(nibbles[k]);
  return text;
}

PaintTree decode_paint_tree(std::string_view text, std::size_t triangle_index) {
  if (text.empty()) return {};
  const std::string where = "triangle " + std::to_string(triangle_index);
  std::size_t read = 0;  // nibbles consumed; nibble k is text[size - 1 - k]
  const auto next_nibble = [&]() -> int {
    if (read == text.size()) {
      throw ParseError(kAttribute, where,
                       "the tree ends early (\"" + std::string(text) + "\" is truncated)");
    }
    const std::size_t pos = text.size() - 1 - read++;
    const char ch = text[pos];
    if (ch >= '0' && ch <= '9') return ch - '0';
    if (ch >= 'A' && ch <= 'F') return ch - 'A' + 10;
    throw ParseError(kAttribute, where,
                     "character " + std::to_string(pos) + " ('" + std::string(1, ch) +
                         "') is not an upper-case hexadecimal digit");
  };

  // The stream lists each node's children last first.
  PaintTree stream;
  std::size_t needed = 1;
  while (needed > 0) {
    const int code = next_nibble();
    --needed;
    PaintTreeNode n;
    n.split_sides = static_cast<std::uint8_t>(code & 3);
    if (n.split_sides > 0) {
      n.special_side = static_cast<std::uint8_t>(code >> 2);
      if (n.special_side > 2) {
        throw ParseError(kAttribute, where,
                         "character " + std::to_string(text.size() - read) +
                             " is a split node with special side 3 (at most 2)");
      }
      needed += static_cast<std::size_t>(child_count(n));
    } else {
      const int state = code >> 2;
      n.state = static_cast<Material>(state < 3 ? state : 3 + next_nibble());
      if (n.state > kMaxState) {
        throw ParseError(kAttribute, where, "state " + std::to_string(n.state) + " exceeds 15");
      }
    }
    stream.push_back(n);
  }
  if (read != text.size()) {
    throw ParseError(kAttribute, where,
                     "the tree is complete after the last " + std::to_string(read) +
                         " characters, but " + std::to_string(text.size() - read) +
                         " more precede them");
  }

  // Re-emit in pre-order with the children first to last.
  const std::vector<std::uint32_t> end = subtree_ends(stream);
  PaintTree tree;
  tree.reserve(stream.size());
  std::vector<std::uint32_t> stack{0};
  while (!stack.empty()) {
    const std::uint32_t i = stack.back();
    stack.pop_back();
    tree.push_back(stream[i]);
    for (std::uint32_t c : children_of(stream, end, i)) stack.push_back(c);
  }
  return tree;
}

PaintTree paint_tree_of(const SubdivisionForest& forest, NodeId root) {
  PaintTree tree;
  std::vector<NodeId> stack{root};
  while (!stack.empty()) {
    const NodeId id = stack.back();
    stack.pop_back();
    const ForestNode& n = forest.node(id);
    PaintTreeNode out;
    if (n.is_leaf()) {
      out.state = prusa_state_of(n.material);
    } else {
      out.split_sides = 1;
      out.special_side = n.split_vertex;
      stack.push_back(n.first_child + 1);
      stack.push_back(n.first_child);
    }
    tree.push_back(out);
  }
  return tree;
}

std::string mmu_segmentation_of(const SubdivisionForest& forest, NodeId root) {
  const ForestNode& n = forest.node(root);
  if (n.is_leaf() && n.material == 0) return "";
  return encode_paint_tree(paint_tree_of(forest, root));
}

std::size_t apply_paint_trees(SubdivisionForest& forest, const std::vector<PaintTree>& trees) {
  const std::size_t count = forest.base_triangle_count();
  if (trees.size() != count) {
    throw InvalidInputError("apply_paint_trees: " + std::to_string(trees.size()) + " trees for " +
                            std::to_string(count) + " base triangles");
  }
  static const PaintTree kUnpainted{PaintTreeNode{}};
  std::vector<const PaintTree*> tree(count);
  std::vector<std::vector<std::uint32_t>> end(count);
  std::vector<char> foreign(count, 0);
  for (std::size_t i = 0; i < count; ++i) {
    tree[i] = trees[i].empty() ? &kUnpainted : &trees[i];
    end[i] = subtree_ends(*tree[i]);
    for (const PaintTreeNode& n : *tree[i]) {
      if (n.split_sides == 0 && n.state > kMaxState) {
        throw InvalidInputError("apply_paint_trees: tree " + std::to_string(i) + " has state " +
                                std::to_string(n.state));
      }
      if (n.split_sides > 1) foreign[i] = 1;
    }
  }
  // Propagation from one tree's splits only ever creates splits that a
  // conforming neighbour's own tree contains, so one pass rebuilds them all;
  // the check afterwards catches trees that are not of that kind.
  for (std::size_t i = 0; i < count; ++i) {
    if (!foreign[i] && !rebuild_tree(forest, static_cast<NodeId>(i), *tree[i], end[i]))
      foreign[i] = 1;
  }
  for (std::size_t i = 0; i < count; ++i) {
    if (!foreign[i] && !forest_matches(forest, static_cast<NodeId>(i), *tree[i], end[i]))
      foreign[i] = 1;
  }
  for (std::size_t i = 0; i < count; ++i) {
    if (!foreign[i]) set_tree_materials(forest, static_cast<NodeId>(i), *tree[i], end[i]);
  }
  std::size_t resampled = 0;
  for (std::size_t i = 0; i < count; ++i) {
    if (!foreign[i]) continue;
    resample_tree(forest, static_cast<NodeId>(i), *tree[i], end[i]);
    ++resampled;
  }
  return resampled;
}

}  // namespace shotpaint
