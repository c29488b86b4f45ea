#include "shotpaint/geometry/paint/subdivision_forest.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "shotpaint/geometry/errors.h"

namespace shotpaint {
namespace {

constexpr std::uint8_t kAppendedVertex = 1;
constexpr std::uint8_t kAppendedFirst = 2;
constexpr std::uint8_t kAppendedSecond = 4;

int next(int j) { return (j + 1) % 3; }
int prev(int j) { return (j + 2) % 3; }

bool lexicographic_less(const Vec3& a, const Vec3& b) {
  if (a.x() != b.x()) return a.x() < b.x();
  if (a.y() != b.y()) return a.y() < b.y();
  return a.z() < b.z();
}

// Strict total order on edges that does not depend on the direction an edge is
// walked in, so the two triangles sharing an edge agree on which is longest.
bool edge_less(const Vec3& a0, const Vec3& a1, const Vec3& b0, const Vec3& b1) {
  const double la = (a0 - a1).squaredNorm();
  const double lb = (b0 - b1).squaredNorm();
  if (la != lb) return la < lb;
  const Vec3& alo = lexicographic_less(a0, a1) ? a0 : a1;
  const Vec3& ahi = lexicographic_less(a0, a1) ? a1 : a0;
  const Vec3& blo = lexicographic_less(b0, b1) ? b0 : b1;
  const Vec3& bhi = lexicographic_less(b0, b1) ? b1 : b0;
  if (alo != blo) return lexicographic_less(alo, blo);
  return lexicographic_less(ahi, bhi);
}

ForestNode dead_node() {
  ForestNode n;
  n.v = {kNone, kNone, kNone};
  n.neighbor = {kNone, kNone, kNone};
  n.parent = kNone;
  n.first_child = kNone;
  n.material = 0;
  n.split_vertex = kLeaf;
  n.locked_edges = 0;
  n.alive = 0;
  return n;
}

const Vec3 kDeadPosition = Vec3::Constant(std::numeric_limits<double>::infinity());

}  // namespace

SubdivisionForest::SubdivisionForest(const TriangleMesh& base) {
  if (base.triangles.empty()) throw TopologyError("the mesh has no triangles");
  const std::size_t nv = base.positions.size();
  const std::size_t nt = base.triangles.size();
  if (nv >= kNone || nt >= kNone / 4) throw TopologyError("the mesh is too large");
  positions_ = base.positions;
  nodes_.reserve(nt * 2);
  for (std::size_t t = 0; t < nt; ++t) {
    const Tri& tri = base.triangles[t];
    for (std::uint32_t v : tri) {
      if (v >= nv) {
        throw TopologyError("triangle " + std::to_string(t) + " refers to vertex " +
                            std::to_string(v) + " but the mesh has " + std::to_string(nv) +
                            " vertices");
      }
    }
    ForestNode n = dead_node();
    n.v = tri;
    n.alive = 1;
    n.material = 0;
    nodes_.push_back(n);
  }
  base_triangle_count_ = nt;
  base_vertex_count_ = nv;
  leaf_count_ = nt;

  // Degenerate triangles (repeated index or no area) are never split.
  for (std::size_t t = 0; t < nt; ++t) {
    const Tri& tri = base.triangles[t];
    const bool repeated = tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2];
    if (repeated || area(static_cast<NodeId>(t)) == 0.0) nodes_[t].locked_edges = 7;
  }

  // Connectivity: group the triangles' edges by their unordered vertex pair.
  struct EdgeUse {
    std::uint32_t lo, hi, triangle;
    std::uint8_t edge;
  };
  std::vector<EdgeUse> uses;
  uses.reserve(nt * 3);
  for (std::uint32_t t = 0; t < nt; ++t) {
    for (int j = 0; j < 3; ++j) {
      const std::uint32_t a = base.triangles[t][j], b = base.triangles[t][next(j)];
      if (a == b) continue;
      uses.push_back({std::min(a, b), std::max(a, b), t, static_cast<std::uint8_t>(j)});
    }
  }
  std::sort(uses.begin(), uses.end(), [](const EdgeUse& x, const EdgeUse& y) {
    return x.lo != y.lo ? x.lo < y.lo : x.hi != y.hi ? x.hi < y.hi : x.triangle < y.triangle;
  });
  for (std::size_t i = 0; i < uses.size();) {
    std::size_t j = i;
    while (j < uses.size() && uses[j].lo == uses[i].lo && uses[j].hi == uses[i].hi) ++j;
    if (j - i == 2) {
      nodes_[uses[i].triangle].neighbor[uses[i].edge] = uses[i + 1].triangle;
      nodes_[uses[i + 1].triangle].neighbor[uses[i + 1].edge] = uses[i].triangle;
    } else if (j - i > 2) {
      for (std::size_t k = i; k < j; ++k)
        nodes_[uses[k].triangle].locked_edges |= 1 << uses[k].edge;
    }
    i = j;
  }
}

std::size_t SubdivisionForest::memory_bytes() const {
  return nodes_.capacity() * sizeof(ForestNode) + positions_.capacity() * sizeof(Vec3) +
         free_blocks_.capacity() * sizeof(NodeId) + free_vertices_.capacity() * sizeof(VertexId);
}

Vec3 SubdivisionForest::normal(NodeId id) const {
  const auto c = corners(id);
  const Vec3 n = (c[1] - c[0]).cross(c[2] - c[0]);
  const double len = n.norm();
  return len > 0.0 ? Vec3(n / len) : Vec3::Zero();
}

double SubdivisionForest::area(NodeId id) const {
  const auto c = corners(id);
  return 0.5 * (c[1] - c[0]).cross(c[2] - c[0]).norm();
}

int SubdivisionForest::longest_edge(NodeId id) const {
  const ForestNode& n = nodes_[id];
  int best = 0;
  for (int j = 1; j < 3; ++j) {
    if (edge_less(positions_[n.v[best]], positions_[n.v[next(best)]], positions_[n.v[j]],
                  positions_[n.v[next(j)]])) {
      best = j;
    }
  }
  return best;
}

double SubdivisionForest::longest_edge_length(NodeId id) const {
  const ForestNode& n = nodes_[id];
  const int j = longest_edge(id);
  return (positions_[n.v[j]] - positions_[n.v[next(j)]]).norm();
}

int SubdivisionForest::edge_between(NodeId id, VertexId a, VertexId b) const {
  const ForestNode& n = nodes_[id];
  for (int j = 0; j < 3; ++j) {
    const VertexId p = n.v[j], q = n.v[next(j)];
    if ((p == a && q == b) || (p == b && q == a)) return j;
  }
  return -1;
}

void SubdivisionForest::repoint_neighbor(NodeId leaf, VertexId a, VertexId b, NodeId value) {
  if (leaf == kNone) return;
  const int j = edge_between(leaf, a, b);
  if (j >= 0) nodes_[leaf].neighbor[j] = value;
}

NodeId SubdivisionForest::allocate_block(bool* appended) {
  if (!free_blocks_.empty()) {
    const NodeId id = free_blocks_.back();
    free_blocks_.pop_back();
    *appended = false;
    return id;
  }
  const NodeId id = static_cast<NodeId>(nodes_.size());
  if (nodes_.size() + 2 >= kNone) throw TopologyError("subdivision exceeded 4 billion nodes");
  nodes_.push_back(dead_node());
  nodes_.push_back(dead_node());
  *appended = true;
  return id;
}

void SubdivisionForest::release_block(NodeId block, bool appended) {
  if (appended) {
    // Undo of an allocation that grew the array: every later growth has been
    // undone already, so the block is the last one.
    nodes_.resize(block);
    return;
  }
  nodes_[block] = dead_node();
  nodes_[block + 1] = dead_node();
  free_blocks_.push_back(block);
}

VertexId SubdivisionForest::allocate_vertex(const Vec3& p, bool* appended) {
  if (!free_vertices_.empty()) {
    const VertexId id = free_vertices_.back();
    free_vertices_.pop_back();
    positions_[id] = p;
    *appended = false;
    return id;
  }
  positions_.push_back(p);
  *appended = true;
  return static_cast<VertexId>(positions_.size() - 1);
}

void SubdivisionForest::release_vertex(VertexId v, bool appended) {
  if (appended) {
    positions_.resize(v);
    return;
  }
  positions_[v] = kDeadPosition;
  free_vertices_.push_back(v);
}

void SubdivisionForest::init_child(NodeId child, NodeId parent, VertexId a, VertexId b, VertexId c,
                                   std::uint8_t locked_edges) {
  ForestNode& n = nodes_[child];
  n = dead_node();
  n.v = {a, b, c};
  n.parent = parent;
  n.material = nodes_[parent].material;
  n.locked_edges = locked_edges;
  n.alive = 1;
}

void SubdivisionForest::split_node(NodeId id, int s, VertexId m, NodeId block) {
  const ForestNode t = nodes_[id];
  const VertexId a = t.v[s], b = t.v[next(s)], c = t.v[prev(s)];
  // Children (a, b, m) and (m, c, a); edge (a, b) and edge (c, a) keep their locks.
  const std::uint8_t lock_ab = (t.locked_edges >> s) & 1;
  const std::uint8_t lock_ca = (t.locked_edges >> prev(s)) & 1;
  init_child(block, id, a, b, m, lock_ab);
  init_child(block + 1, id, m, c, a, static_cast<std::uint8_t>(lock_ca << 1));
  nodes_[block].neighbor = {t.neighbor[s], kNone, block + 1};
  nodes_[block + 1].neighbor = {kNone, t.neighbor[prev(s)], block};
  repoint_neighbor(t.neighbor[s], a, b, block);
  repoint_neighbor(t.neighbor[prev(s)], c, a, block + 1);
  ForestNode& n = nodes_[id];
  n.first_child = block;
  n.split_vertex = static_cast<std::uint8_t>(s);
  n.material = kInternal;
  n.neighbor = {kNone, kNone, kNone};
  ++leaf_count_;
}

NodeId SubdivisionForest::join_children(NodeId id, NodeId across) {
  const NodeId block = nodes_[id].first_child;
  const ForestNode c0 = nodes_[block], c1 = nodes_[block + 1];
  const int s = nodes_[id].split_vertex;
  ForestNode& n = nodes_[id];
  n.neighbor[s] = c0.neighbor[0];
  n.neighbor[prev(s)] = c1.neighbor[1];
  n.neighbor[next(s)] = across;
  n.material = c0.material;
  n.split_vertex = kLeaf;
  n.first_child = kNone;
  repoint_neighbor(c0.neighbor[0], c0.v[0], c0.v[1], id);
  repoint_neighbor(c1.neighbor[1], c1.v[1], c1.v[2], id);
  --leaf_count_;
  return block;
}

std::uint8_t SubdivisionForest::bisect_unlogged(NodeId first, NodeId second, int split_vertex) {
  note_changed(first);
  if (second != kNone) note_changed(second);
  const int s = split_vertex;
  const VertexId b = nodes_[first].v[next(s)], c = nodes_[first].v[prev(s)];
  bool app_v = false, app_first = false, app_second = false;
  const VertexId m = allocate_vertex((positions_[b] + positions_[c]) * 0.5, &app_v);
  const NodeId tb = allocate_block(&app_first);
  const NodeId nb = second != kNone ? allocate_block(&app_second) : kNone;
  split_node(first, s, m, tb);
  if (second != kNone) {
    split_node(second, prev(edge_between(second, b, c)), m, nb);
    // Link the halves of the split edge: first's (b, m) is tb's edge 1 and
    // (m, c) is tb+1's edge 0; second's children hold them by its own layout.
    const bool same_direction = nodes_[nb].v[1] == b;  // second's child 0 has (b, m)
    const NodeId second_bm = same_direction ? nb : nb + 1;
    const NodeId second_mc = same_direction ? nb + 1 : nb;
    nodes_[tb].neighbor[1] = second_bm;
    nodes_[tb + 1].neighbor[0] = second_mc;
    nodes_[second_bm].neighbor[second_bm == nb ? 1 : 0] = tb;
    nodes_[second_mc].neighbor[second_mc == nb ? 1 : 0] = tb + 1;
  }
  return static_cast<std::uint8_t>((app_v ? kAppendedVertex : 0) |
                                   (app_first ? kAppendedFirst : 0) |
                                   (app_second ? kAppendedSecond : 0));
}

void SubdivisionForest::merge_unlogged(NodeId first, NodeId second, std::uint8_t appended) {
  note_changed(first);
  if (second != kNone) note_changed(second);
  const VertexId m = nodes_[nodes_[first].first_child].v[2];
  const NodeId tb = join_children(first, second);
  const NodeId nb = second != kNone ? join_children(second, first) : kNone;
  // Release in the reverse order of bisect_unlogged's allocations.
  if (nb != kNone) release_block(nb, appended & kAppendedSecond);
  release_block(tb, appended & kAppendedFirst);
  release_vertex(m, appended & kAppendedVertex);
}

void SubdivisionForest::bisect_pair(NodeId first, NodeId second, int split_vertex) {
  const std::uint8_t appended = bisect_unlogged(first, second, split_vertex);
  ForestEdit e;
  e.kind = ForestEdit::Kind::kBisect;
  e.appended = appended;
  e.split_vertex = static_cast<std::uint8_t>(split_vertex);
  e.first = first;
  e.second = second;
  log(e);
}

bool SubdivisionForest::refine_leaf(NodeId id) {
  if (!nodes_[id].is_leaf()) return true;
  // Longest-edge propagation path: walk to the neighbour across the longest
  // edge until two triangles share their longest edge, bisect that pair, and
  // come back.
  std::vector<NodeId> path{id};
  while (!path.empty()) {
    const NodeId cur = path.back();
    if (!nodes_[cur].is_leaf()) {
      path.pop_back();
      continue;
    }
    const int j = longest_edge(cur);
    if ((nodes_[cur].locked_edges >> j) & 1) return false;
    const NodeId across = nodes_[cur].neighbor[j];
    if (across == kNone) {
      bisect_pair(cur, kNone, prev(j));
      path.pop_back();
      continue;
    }
    const int k = edge_between(across, nodes_[cur].v[j], nodes_[cur].v[next(j)]);
    if (longest_edge(across) == k) {
      if ((nodes_[across].locked_edges >> k) & 1) return false;
      bisect_pair(cur, across, prev(j));
      path.pop_back();
      continue;
    }
    if (path.size() > 100000) throw TopologyError("longest-edge propagation does not terminate");
    path.push_back(across);
  }
  return true;
}

NodeId SubdivisionForest::partner_of(NodeId internal) const {
  const ForestNode& t = nodes_[internal];
  const ForestNode& c0 = nodes_[t.first_child];
  if (!c0.is_leaf()) return kNone;
  const NodeId x = c0.neighbor[1];
  if (x == kNone) return kNone;
  return nodes_[x].parent;
}

bool SubdivisionForest::try_merge(NodeId id) {
  const ForestNode& t = nodes_[id];
  if (!t.alive || t.is_leaf()) return false;
  const ForestNode& c0 = nodes_[t.first_child];
  const ForestNode& c1 = nodes_[t.first_child + 1];
  if (!c0.is_leaf() || !c1.is_leaf() || c0.material != c1.material) return false;
  const Material m = c0.material;
  const VertexId mid = c0.v[2];
  NodeId second = kNone;
  if (c0.neighbor[1] != kNone) {
    // The leaf across (b, m) must be a child of the partner, not a grandchild.
    second = nodes_[c0.neighbor[1]].parent;
    const ForestNode& n = nodes_[second];
    if (n.is_leaf()) return false;
    const ForestNode& d0 = nodes_[n.first_child];
    const ForestNode& d1 = nodes_[n.first_child + 1];
    if (d0.v[2] != mid || !d0.is_leaf() || !d1.is_leaf()) return false;
    if (d0.material != m || d1.material != m) return false;
  }
  ForestEdit e;
  e.kind = ForestEdit::Kind::kMerge;
  e.split_vertex = t.split_vertex;
  e.first = id;
  e.second = second;
  merge_unlogged(id, second, 0);
  log(e);
  return true;
}

void SubdivisionForest::set_material(NodeId leaf, Material material) {
  ForestNode& n = nodes_[leaf];
  if (n.material == material) return;
  ForestEdit e;
  e.kind = ForestEdit::Kind::kSetMaterial;
  e.old_material = n.material;
  e.new_material = material;
  e.first = leaf;
  n.material = material;
  note_changed(leaf);
  log(e);
}

void SubdivisionForest::track_changes(bool on) {
  tracking_ = on;
  changed_roots_.clear();
  changed_mark_.assign(on ? base_triangle_count_ : 0, 0);
}

void SubdivisionForest::mark_root_of(NodeId id) {
  while (nodes_[id].parent != kNone) id = nodes_[id].parent;
  if (!changed_mark_[id]) {
    changed_mark_[id] = 1;
    changed_roots_.push_back(id);
  }
}

std::vector<NodeId> SubdivisionForest::take_changed_roots() {
  std::vector<NodeId> out;
  out.swap(changed_roots_);
  for (NodeId root : out) changed_mark_[root] = 0;
  std::sort(out.begin(), out.end());
  return out;
}

NodeId SubdivisionForest::locate_leaf(NodeId root, const Vec3& point) const {
  NodeId id = root;
  const Vec3 n = normal(root);
  while (!nodes_[id].is_leaf()) {
    const ForestNode& node = nodes_[id];
    const ForestNode& c0 = nodes_[node.first_child];
    const Vec3& a = positions_[c0.v[0]];
    const Vec3& b = positions_[c0.v[1]];
    const Vec3& m = positions_[c0.v[2]];
    const double side_b = (m - a).cross(b - a).dot(n);
    const double side_p = (m - a).cross(point - a).dot(n);
    id = (side_p == 0.0 || (side_p > 0.0) == (side_b > 0.0)) ? node.first_child
                                                             : node.first_child + 1;
  }
  return id;
}

void SubdivisionForest::apply(const ForestEdit& e) {
  switch (e.kind) {
    case ForestEdit::Kind::kBisect:
      bisect_unlogged(e.first, e.second, e.split_vertex);
      break;
    case ForestEdit::Kind::kMerge:
      merge_unlogged(e.first, e.second, 0);
      break;
    case ForestEdit::Kind::kSetMaterial:
      nodes_[e.first].material = e.new_material;
      note_changed(e.first);
      break;
  }
}

void SubdivisionForest::apply_inverse(const ForestEdit& e) {
  switch (e.kind) {
    case ForestEdit::Kind::kBisect:
      merge_unlogged(e.first, e.second, e.appended);
      break;
    case ForestEdit::Kind::kMerge:
      bisect_unlogged(e.first, e.second, e.split_vertex);
      break;
    case ForestEdit::Kind::kSetMaterial:
      nodes_[e.first].material = e.old_material;
      note_changed(e.first);
      break;
  }
}

bool SubdivisionForest::operator==(const SubdivisionForest& o) const {
  if (nodes_ != o.nodes_ || free_blocks_ != o.free_blocks_ || free_vertices_ != o.free_vertices_ ||
      leaf_count_ != o.leaf_count_ || positions_.size() != o.positions_.size()) {
    return false;
  }
  for (std::size_t i = 0; i < positions_.size(); ++i) {
    if (positions_[i] != o.positions_[i]) return false;
  }
  return true;
}

}  // namespace shotpaint
