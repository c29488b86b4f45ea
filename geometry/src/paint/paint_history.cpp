#include "shotpaint/geometry/paint/paint_history.h"

namespace shotpaint {

EditLog& PaintHistory::begin_step() {
  recording_.clear();
  return recording_;
}

bool PaintHistory::commit_step() {
  if (recording_.empty()) return false;
  steps_.erase(steps_.begin() + static_cast<long>(cursor_), steps_.end());
  recording_.shrink_to_fit();
  steps_.push_back(std::move(recording_));
  recording_ = {};
  if (steps_.size() > max_steps_) steps_.pop_front();
  cursor_ = steps_.size();
  ++committed_;
  return true;
}

bool PaintHistory::undo(SubdivisionForest& forest) {
  if (cursor_ == 0) return false;
  const EditLog& step = steps_[--cursor_];
  for (auto it = step.rbegin(); it != step.rend(); ++it) forest.apply_inverse(*it);
  return true;
}

bool PaintHistory::redo(SubdivisionForest& forest) {
  if (cursor_ == steps_.size()) return false;
  for (const ForestEdit& edit : steps_[cursor_]) forest.apply(edit);
  ++cursor_;
  return true;
}

std::size_t PaintHistory::memory_bytes() const {
  std::size_t bytes = 0;
  for (const auto& step : steps_) bytes += step.memory_bytes();
  return bytes + recording_.memory_bytes();
}

}  // namespace shotpaint
