// The painted mesh's hierarchy: one binary tree per original ("base") triangle,
// refined by conforming longest-edge bisection (Rivara), each leaf carrying a
// material. Every bisection splits one edge at its midpoint together with the
// triangle across that edge, so the leaf mesh never has T-junctions; children
// are laid out as in PrusaSlicer's one-split triangles, so each tree can be
// written as `slic3rpe:mmu_segmentation` without conversion.
//
// Only three primitive edits exist (bisect a pair, merge a pair, set a leaf's
// material). Each can be logged and exactly inverted, which is what undo uses.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "shotpaint/geometry/paint/edit_log.h"
#include "shotpaint/geometry/triangle_mesh.h"

namespace shotpaint {

inline constexpr std::uint8_t kLeaf = 3;     // ForestNode::split_vertex of a leaf
inline constexpr Material kInternal = 0xFF;  // material field of an internal node

// One node of a bisection tree. Edge j of a node runs from v[j] to v[(j+1)%3].
// An internal node with split_vertex s bisected the edge opposite v[s]; its
// children are (v[s], v[s+1], M) and (M, v[s+2], v[s]).
struct ForestNode {
  std::array<VertexId, 3> v;
  std::array<NodeId, 3> neighbor;  // leaves only: leaf across edge j, kNone on a border
  NodeId parent;
  NodeId first_child;         // the two children are first_child and first_child + 1
  Material material;          // leaves only; kInternal otherwise
  std::uint8_t split_vertex;  // kLeaf, or 0..2 for an internal node
  std::uint8_t locked_edges;  // bit j: edge j lies on a non-manifold base edge, never split
  std::uint8_t alive;
  bool is_leaf() const { return split_vertex == kLeaf; }
  bool operator==(const ForestNode&) const = default;
};

class SubdivisionForest {
 public:
  // Builds one root per base triangle, in the same order (root id == triangle
  // index), with leaf neighbours from the base connectivity. Edges shared by
  // more than two triangles are locked. Throws TopologyError on an empty mesh
  // or an index out of range.
  explicit SubdivisionForest(const TriangleMesh& base);

  std::size_t base_triangle_count() const { return base_triangle_count_; }
  std::size_t base_vertex_count() const { return base_vertex_count_; }
  const ForestNode& node(NodeId id) const { return nodes_[id]; }
  const Vec3& position(VertexId id) const { return positions_[id]; }
  std::size_t node_capacity() const { return nodes_.size(); }
  std::size_t vertex_capacity() const { return positions_.size(); }
  std::size_t leaf_count() const { return leaf_count_; }
  std::size_t live_vertex_count() const { return positions_.size() - free_vertices_.size(); }
  // Bytes held by the hierarchy (nodes, vertices, free lists), for memory reports.
  std::size_t memory_bytes() const;

  // Index of the edge that bisection would split: the longest, ties broken by a
  // total order on edges that both triangles sharing the edge agree on.
  int longest_edge(NodeId id) const;
  double longest_edge_length(NodeId id) const;
  // Corner positions of a node.
  std::array<Vec3, 3> corners(NodeId id) const {
    const ForestNode& n = nodes_[id];
    return {positions_[n.v[0]], positions_[n.v[1]], positions_[n.v[2]]};
  }
  // Unit normal of a node (all nodes of one tree share their base triangle's plane).
  Vec3 normal(NodeId id) const;
  double area(NodeId id) const;

  // Bisects leaf `id` on its longest edge, first bisecting the triangles across
  // (longest-edge propagation) so that the mesh stays conforming. Returns false,
  // changing nothing further, when the chain reaches a locked edge.
  bool refine_leaf(NodeId id);

  // Merges the two children of `id` (and of its partner across the split edge)
  // back into their parents when all of them are leaves of one material.
  // Returns whether it merged.
  bool try_merge(NodeId id);

  // Sets a leaf's material; logs the edit when it changes anything.
  void set_material(NodeId leaf, Material material);

  // The leaf of tree `root` containing `point` (taken in the base triangle's plane).
  NodeId locate_leaf(NodeId root, const Vec3& point) const;

  // For displays that redraw only what changed: while tracking is on, every
  // edit (painting, refining, merging, undo and redo alike) marks the base
  // triangle it happened in. take_changed_roots() returns the marked ones,
  // ascending, and clears the marks. Turning tracking on clears them too.
  void track_changes(bool on);
  bool tracking_changes() const { return tracking_; }
  std::vector<NodeId> take_changed_roots();

  // Edit log: while a log is attached every primitive edit is appended to it.
  void attach_log(EditLog* log) { log_ = log; }
  void apply(const ForestEdit& edit);          // redo one edit
  void apply_inverse(const ForestEdit& edit);  // undo one edit

  // Calls f(node id) for each leaf of the tree rooted at `root`, depth first,
  // first child before second.
  template <class F>
  void for_each_leaf(NodeId root, F&& f) const {
    // Walks with parent links instead of a stack, so visiting a million
    // trees allocates nothing.
    NodeId id = root;
    while (true) {
      while (!nodes_[id].is_leaf()) id = nodes_[id].first_child;
      f(id);
      // Climb while this is a second child, then step to the sibling.
      while (id != root && id == nodes_[nodes_[id].parent].first_child + 1) id = nodes_[id].parent;
      if (id == root) return;
      ++id;
    }
  }

  // Bisects `first` on edge opposite `split_vertex` together with `second`
  // (kNone on a border). Preconditions: both are leaves sharing that edge, and
  // it is the longest edge of both. Used by refine_leaf and by the 3MF reader.
  void bisect_pair(NodeId first, NodeId second, int split_vertex);
  // The leaf across the split edge's first half, whose parent is the partner.
  NodeId partner_of(NodeId internal) const;

  bool operator==(const SubdivisionForest& other) const;

 private:
  NodeId allocate_block(bool* appended);
  void release_block(NodeId block, bool appended);
  VertexId allocate_vertex(const Vec3& p, bool* appended);
  void release_vertex(VertexId v, bool appended);
  // Returns the `appended` flags of the allocations it made.
  std::uint8_t bisect_unlogged(NodeId first, NodeId second, int split_vertex);
  void merge_unlogged(NodeId first, NodeId second, std::uint8_t appended);
  void init_child(NodeId child, NodeId parent, VertexId a, VertexId b, VertexId c,
                  std::uint8_t locked_edges);
  // Makes `block` and `block + 1` the children of leaf `id` split at vertex s
  // with midpoint m; links them to the outer neighbours.
  void split_node(NodeId id, int s, VertexId m, NodeId block);
  // Turns `id` back into a leaf whose split edge faces `across`; returns the
  // children's block.
  NodeId join_children(NodeId id, NodeId across);
  int edge_between(NodeId id, VertexId a, VertexId b) const;
  void repoint_neighbor(NodeId leaf, VertexId a, VertexId b, NodeId value);
  void log(const ForestEdit& edit) {
    if (log_) log_->push_back(edit);
  }
  void note_changed(NodeId id) {
    if (tracking_) mark_root_of(id);
  }
  void mark_root_of(NodeId id);

  std::size_t base_triangle_count_ = 0;
  std::size_t base_vertex_count_ = 0;
  std::size_t leaf_count_ = 0;
  std::vector<ForestNode> nodes_;
  std::vector<Vec3> positions_;
  std::vector<NodeId> free_blocks_;
  std::vector<VertexId> free_vertices_;
  EditLog* log_ = nullptr;
  bool tracking_ = false;
  std::vector<std::uint8_t> changed_mark_;  // per base triangle, while tracking
  std::vector<NodeId> changed_roots_;
};

}  // namespace shotpaint
