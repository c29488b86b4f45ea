// Merge-back (mesh-painting paper, section 4): children of a parent that all
// carry one material are replaced by the parent again, so memory follows the
// painting's detail rather than its history.
#pragma once

#include <vector>

#include "shotpaint/geometry/primitive_distance.h"
#include "shotpaint/geometry/subdivision_forest.h"

namespace shotpaint {

// Tries every node in `candidates` (dead, leaf and repeated ids are skipped);
// after each merge also tries the parents of the merged pair, so uniform
// regions collapse as far up as they can. Nodes meeting `keep` (the region a
// stroke is still working in) are not merged but appended to *deferred.
// Returns the number of merges.
std::size_t merge_uniform(SubdivisionForest& forest, std::vector<NodeId> candidates,
                          const Capsule* keep = nullptr, std::vector<NodeId>* deferred = nullptr);

// merge_uniform over every internal node of the forest.
std::size_t merge_everywhere(SubdivisionForest& forest);

}  // namespace shotpaint
