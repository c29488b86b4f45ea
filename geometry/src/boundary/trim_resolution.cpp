#include "shotpaint/geometry/boundary/trim_resolution.h"

#include <algorithm>
#include <array>
#include <vector>

#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/materials.h"

namespace shotpaint {
namespace {

std::string listed(const std::array<bool, kMaterialCount>& present) {
  std::string out;
  for (std::size_t m = 0; m < present.size(); ++m) {
    if (present[m]) out += (out.empty() ? "" : ", ") + std::to_string(m);
  }
  return out;
}

}  // namespace

double trim_edge_length(const SubdivisionForest& forest, Material region,
                        const std::string& region_name) {
  const std::string name =
      region_name.empty() ? "material " + std::to_string(int{region}) : region_name;
  if (region >= kMaterialCount) {
    throw InvalidInputError(name + " is outside 0.." + std::to_string(kMaterialCount - 1));
  }
  std::array<bool, kMaterialCount> present{};
  std::vector<double> sizes;
  for (NodeId root = 0; root < forest.base_triangle_count(); ++root) {
    forest.for_each_leaf(root, [&](NodeId id) {
      const ForestNode& n = forest.node(id);
      if (n.material < kMaterialCount) present[n.material] = true;
      if (n.material != region) return;
      for (int j = 0; j < 3; ++j) {
        if (n.neighbor[j] != kNone && forest.node(n.neighbor[j]).material != region) {
          sizes.push_back(forest.longest_edge_length(id));
          return;
        }
      }
    });
  }
  if (std::none_of(present.begin() + 1, present.end(), [](bool p) { return p; })) {
    throw InvalidInputError("nothing is painted: no boundary to trim");
  }
  if (!present[region]) {
    throw InvalidInputError(name + " is nowhere on the part (it has materials " + listed(present) +
                            "): no boundary to trim");
  }
  if (sizes.empty())
    throw InvalidInputError(name + " meets no other material: no boundary to trim");
  auto middle = sizes.begin() + sizes.size() / 2;
  std::nth_element(sizes.begin(), middle, sizes.end());
  return *middle;
}

}  // namespace shotpaint
