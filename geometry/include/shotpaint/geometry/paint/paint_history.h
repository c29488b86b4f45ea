// Undo and redo for painting. One step (a stroke, a fill) is the list of
// primitive forest edits it made; undo inverts them in reverse order and redo
// replays them, which restores the forest bit for bit. Steps store deltas,
// never copies of the mesh.
#pragma once

#include <cstddef>
#include <deque>
#include <vector>

#include "shotpaint/geometry/paint/subdivision_forest.h"

namespace shotpaint {

class PaintHistory {
 public:
  // Keeps at most max_steps undoable steps (the oldest are dropped).
  explicit PaintHistory(std::size_t max_steps = 500) : max_steps_(max_steps) {}

  // Starts recording into a fresh step; the returned log is what the forest
  // must be attached to. Starting a step discards the redo side.
  EditLog& begin_step();
  // Ends the step; a step without edits is dropped. Returns whether it was kept.
  bool commit_step();

  // The step undo() would invert next, or nullptr. Work that finishes a step
  // after it was committed (merges left over from its stroke) is appended
  // here, which is only allowed while nothing can be redone.
  EditLog* newest_step() { return cursor_ > 0 ? &steps_[cursor_ - 1] : nullptr; }

  bool undo(SubdivisionForest& forest);
  // Forgets the steps that redo would replay (for a step that was undone
  // because it failed half-way and must not come back).
  void drop_redo() { steps_.erase(steps_.begin() + static_cast<long>(cursor_), steps_.end()); }
  bool redo(SubdivisionForest& forest);
  std::size_t undo_count() const { return cursor_; }
  // Steps ever kept by commit_step: goes on counting when the oldest are
  // dropped, so a caller can tell how many steps some work made.
  std::size_t committed_count() const { return committed_; }
  std::size_t redo_count() const { return steps_.size() - cursor_; }
  std::size_t memory_bytes() const;

 private:
  std::size_t max_steps_;
  std::deque<EditLog> steps_;
  std::size_t cursor_ = 0;  // steps_[0, cursor_) can be undone
  std::size_t committed_ = 0;
  EditLog recording_;
};

}  // namespace shotpaint
