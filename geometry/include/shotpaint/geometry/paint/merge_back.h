// Merge-back (mesh-painting paper, section 4): children of a parent that all
// carry one material are replaced by the parent again, so memory follows the
// painting's detail rather than its history.
#pragma once

#include <cstddef>
#include <limits>
#include <vector>

#include "shotpaint/geometry/paint/subdivision_forest.h"
#include "shotpaint/geometry/primitive_distance.h"

namespace shotpaint {

struct MergeOptions {
  // Families meeting this region (the one a stroke is still working in) are
  // not merged but handed back in *deferred.
  const Capsule* keep = nullptr;
  // Candidates looked at before returning; the rest stay in `candidates`, so
  // a large merge can be spread over several calls.
  std::size_t max_visits = std::numeric_limits<std::size_t>::max();
};

// Tries the nodes in `candidates`, last first (dead, leaf and repeated ids are
// skipped); after each merge also tries the parents of the merged pair, so
// uniform regions collapse as far up as they can. Candidates not yet looked
// at when the budget runs out are left in `candidates`. Merging a uniform
// family never changes the painting, so any node id may be passed.
// Returns the number of merges.
std::size_t merge_uniform(SubdivisionForest& forest, std::vector<NodeId>& candidates,
                          const MergeOptions& options = {},
                          std::vector<NodeId>* deferred = nullptr);

// merge_uniform over every internal node of the forest.
std::size_t merge_everywhere(SubdivisionForest& forest);

}  // namespace shotpaint
