// A mesh being painted: the base mesh, its bisection forest, a BVH for contact
// queries, and the undo history. Strokes arrive sample by sample (from a file,
// the mouse or a haptic loop); each sample refines its influence region,
// paints, and merges back what the stroke has left behind.
#pragma once

#include <array>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "shotpaint/geometry/materials.h"
#include "shotpaint/geometry/paint/paint_history.h"
#include "shotpaint/geometry/paint/sphere_paint.h"
#include "shotpaint/geometry/paint/stroke.h"
#include "shotpaint/geometry/paint/subdivision_forest.h"
#include "shotpaint/geometry/paint/triangle_bvh.h"
#include "shotpaint/geometry/primitive_distance.h"

namespace shotpaint {

struct BrushOptions {
  double influence_factor = 3.0;  // R_inf = influence_factor * R_tool (paper: 3)
  double edge_factor = 0.1;       // d' = edge_factor * R_tool (paper: 1/10)
  // A sample touches the surface when its centre is within this fraction of
  // R_tool of it.
  double contact_factor = 0.5;
  std::size_t undo_steps = 500;
  // Merges a finished stroke leaves behind are spread over later samples:
  // each sample looks at up to this many of them besides its own work.
  std::size_t settle_visits_per_sample = 3000;
};

struct SampleResult {
  bool contact = false;
  std::size_t leaves_added = 0;
  std::size_t leaves_changed = 0;
  std::size_t merges = 0;
};

class PaintedMesh {
 public:
  // Throws TopologyError for an empty mesh, InvalidInputError for bad options
  // (factors must be positive; edge_factor below 1).
  explicit PaintedMesh(TriangleMesh base, const BrushOptions& options = {});

  const TriangleMesh& base() const { return *base_; }
  const SubdivisionForest& forest() const { return forest_; }
  // For loaders that rebuild a saved painting; clears the history.
  SubdivisionForest& forest_for_loading();
  const BrushOptions& options() const { return options_; }
  // The base mesh's BVH (contact queries, projection onto the surface).
  const TriangleBvh& surface() const { return bvh_; }
  double diagonal() const { return diagonal_; }

  // A stroke is one undo step. Samples validate their radius (positive,
  // finite, between 1e-6 and 10 times the part's diagonal) and material.
  void begin_stroke();
  SampleResult add_sample(const StrokeSample& sample);
  // Closes the undo step. Returns whether the stroke changed anything (and
  // so became an undo step). What the stroke left that could merge back is
  // not merged here, so lifting the brush stays as cheap as a sample: later
  // samples (a few thousand families each) or settle() finish it, and the
  // merges count as part of this step.
  bool end_stroke();
  bool stroke_open() const { return stroke_open_; }
  // Between strokes: does every merge still pending. Returns the number of
  // merges. Called by undo, redo and paint_stroke; call it before saving or
  // counting triangles. Does nothing while a stroke is open.
  std::size_t settle();
  bool settled() const { return merge_candidates_.empty() && merge_wait_.empty(); }
  // begin_stroke + every sample + end_stroke + settle.
  SampleResult paint_stroke(const Stroke& stroke);

  // Runs `edit` on the forest as one undo step, like a stroke: it must change
  // the forest only through its logged edits (set_material, refine_leaf,
  // try_merge, bisect_pair). Uniform families it leaves are merged back. If it
  // throws, what it did is taken back. Returns whether it changed anything.
  template <class F>
  bool edit_as_step(F&& edit) {
    begin_stroke();
    try {
      edit(forest_);
    } catch (...) {
      abandon_step();
      throw;
    }
    const bool kept = end_stroke();
    settle();
    return kept;
  }

  // Runs `edit` on the forest, merges back the uniform families it leaves (as
  // after a step), hands the edited forest to `look`, then takes every one of
  // those edits back exactly, also when `edit` or `look` throws: the painting,
  // its undo history and its pending merges are as they were, and nothing is
  // recorded. For work that needs the painting as an edit would leave it
  // (the corner filter before tracing) without making that edit. `edit` must
  // change the forest only through its logged edits. Throws InvalidInputError
  // while a stroke is open.
  template <class Edit, class Look>
  void edit_then_take_back(Edit&& edit, Look&& look) {
    begin_trial_edit();
    try {
      edit(forest_);
      merge_after_trial_edit();
      look(static_cast<const SubdivisionForest&>(forest_));
    } catch (...) {
      take_back_trial_edit();
      throw;
    }
    take_back_trial_edit();
  }

  bool undo();
  bool redo();

  // For displays that redraw only what changed (SubdivisionForest::track_changes):
  // the base triangles whose leaves changed since the last call, ascending.
  void track_changes(bool on) { forest_.track_changes(on); }
  std::vector<NodeId> take_changed_roots() { return forest_.take_changed_roots(); }
  const PaintHistory& history() const { return history_; }

  // Area per material id over all leaves.
  std::array<double, kMaterialCount> material_areas() const;
  std::size_t memory_bytes() const;

 private:
  struct Contact {
    StrokeSample sample;
    SurfaceHit hit;
    Vec3 force;
  };
  Vec3 surface_normal(const SurfaceHit& hit) const;
  void validate(const StrokeSample& sample) const;
  void queue_merge_candidates();
  // Closes the open stroke and takes back everything it did, for good (it
  // does not become redoable).
  void abandon_step();
  // Flags a node as waiting (in merge_candidates_ or a bucket); false if it already was.
  bool mark_queued(NodeId id);
  bool enqueue(NodeId id);
  void clear_pending();
  std::size_t merge_outside(const std::optional<Capsule>& keep);
  // edit_then_take_back's halves, outside the template.
  void begin_trial_edit();
  void merge_after_trial_edit();
  void take_back_trial_edit();

  std::unique_ptr<TriangleMesh> base_;  // stable address for the BVH
  BrushOptions options_;
  double diagonal_ = 0.0;
  std::vector<Vec3> vertex_normals_;
  TriangleBvh bvh_;
  SubdivisionForest forest_;
  PaintHistory history_;
  bool stroke_open_ = false;
  EditLog* stroke_log_ = nullptr;
  std::size_t log_scanned_ = 0;
  // Families that could merge but lie in the brush's region wait here, keyed
  // by how far along the stroke the brush must travel before they can have
  // left it (so each is looked at again only when that can be true).
  // Buckets of width merge_bucket_width_ along the stroke; a bucket is
  // looked at once the brush has passed its far end.
  double stroke_length_ = 0.0;
  double merge_bucket_width_ = 0.0;
  std::map<std::int64_t, std::vector<NodeId>> merge_wait_;
  std::optional<Contact> previous_;
  std::optional<Capsule> previous_influence_;
  std::vector<NodeId> merge_candidates_;
  std::vector<std::uint8_t> queued_;  // per node: already in merge_candidates_
  // After an undo: families the undone step had merged, which are split again
  // and may merge once a new step can record it (redo is then gone).
  std::vector<NodeId> resettle_;
  std::vector<std::uint32_t> roots_scratch_;
  PaintScratch paint_scratch_;
  EditLog trial_log_;  // edit_then_take_back's edits, while it runs
  bool in_trial_ = false;
};

}  // namespace shotpaint
