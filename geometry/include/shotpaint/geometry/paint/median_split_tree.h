// The median-split binary tree both bounding hierarchies use (triangles in
// TriangleBvh, vertices in the haptic force shading): items are indices in
// `order`, and each subtree holds a contiguous range of it.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "shotpaint/geometry/triangle_mesh.h"

namespace shotpaint {

// Builds the subtree over order[begin, end) and returns its node index.
// Nodes are laid out depth first: an inner node's left child follows it and
// node.first is its right child (node.count 0); a leaf (at most leaf_size
// items) holds order[first, first + count). Each node's box is grown over its
// items by extend(box, item); a node splits at the median along the longest
// side of its items' centre(item) box. after(index, begin, end) is called
// once each node is complete, children first. Node needs `box`, `first`,
// `count`.
template <class Node, class Centre, class Extend, class After>
std::uint32_t build_median_split(std::vector<Node>& nodes, std::vector<std::uint32_t>& order,
                                 std::uint32_t begin, std::uint32_t end, std::uint32_t leaf_size,
                                 const Centre& centre, const Extend& extend, const After& after) {
  const auto index = static_cast<std::uint32_t>(nodes.size());
  nodes.push_back(Node{});
  Box3 box, centre_box;
  for (std::uint32_t i = begin; i < end; ++i) {
    extend(box, order[i]);
    centre_box.extend(centre(order[i]));
  }
  nodes[index].box = box;
  if (end - begin <= leaf_size) {
    nodes[index].first = begin;
    nodes[index].count = end - begin;
    after(index, begin, end);
    return index;
  }
  int axis = 0;
  const Vec3 extent = centre_box.max - centre_box.min;
  if (extent.y() > extent[axis]) axis = 1;
  if (extent.z() > extent[axis]) axis = 2;
  const std::uint32_t mid = begin + (end - begin) / 2;
  std::nth_element(
      order.begin() + begin, order.begin() + mid, order.begin() + end,
      [&](std::uint32_t a, std::uint32_t b) { return centre(a)[axis] < centre(b)[axis]; });
  build_median_split(nodes, order, begin, mid, leaf_size, centre, extend, after);
  const std::uint32_t right =
      build_median_split(nodes, order, mid, end, leaf_size, centre, extend, after);
  nodes[index].first = right;
  nodes[index].count = 0;
  after(index, begin, end);
  return index;
}

}  // namespace shotpaint
