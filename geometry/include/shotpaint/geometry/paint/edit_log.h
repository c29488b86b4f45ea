// The record of primitive forest edits that undo and redo work from. Edits
// are stored in fixed-size chunks rather than one growing array, so recording
// never copies what is already recorded: a long stroke's log would otherwise
// be reallocated and copied (and its new pages faulted in) in the middle of
// one sample, which a haptic loop feels as a stall.
#pragma once

#include <cstddef>
#include <cstdint>
#include <iterator>
#include <vector>

#include "shotpaint/geometry/types.h"

namespace shotpaint {

// One logged primitive edit, enough to replay or invert it exactly.
struct ForestEdit {
  enum class Kind : std::uint8_t { kBisect, kMerge, kSetMaterial };
  Kind kind;
  std::uint8_t appended = 0;      // kBisect: bit 0 vertex, bit 1 first block, bit 2 second block
  std::uint8_t split_vertex = 0;  // kBisect/kMerge: split_vertex of `first`
  Material old_material = 0;      // kSetMaterial
  Material new_material = 0;      // kSetMaterial
  NodeId first = kNone;   // kBisect/kMerge: the node whose edge is split; kSetMaterial: leaf
  NodeId second = kNone;  // kBisect/kMerge: the node across that edge, or kNone
};

class EditLog {
 public:
  static constexpr std::size_t kChunkEdits = 4096;  // 64 KiB per chunk

  void push_back(const ForestEdit& edit) {
    if (chunks_.empty() || chunks_.back().size() == kChunkEdits) {
      chunks_.emplace_back();
      chunks_.back().reserve(kChunkEdits);
    }
    chunks_.back().push_back(edit);
    ++size_;
  }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  const ForestEdit& operator[](std::size_t i) const {
    return chunks_[i / kChunkEdits][i % kChunkEdits];
  }
  void clear() {
    chunks_.clear();
    size_ = 0;
  }
  // Gives back the unused tail of the last chunk (for a step that is done).
  void shrink_to_fit() {
    if (!chunks_.empty()) chunks_.back().shrink_to_fit();
  }
  std::size_t memory_bytes() const {
    std::size_t bytes = chunks_.capacity() * sizeof(chunks_[0]);
    for (const auto& c : chunks_) bytes += c.capacity() * sizeof(ForestEdit);
    return bytes;
  }

  class const_iterator {
   public:
    using iterator_category = std::bidirectional_iterator_tag;
    using value_type = ForestEdit;
    using difference_type = std::ptrdiff_t;
    using pointer = const ForestEdit*;
    using reference = const ForestEdit&;
    const_iterator() = default;
    const_iterator(const EditLog* log, std::size_t i) : log_(log), i_(i) {}
    reference operator*() const { return (*log_)[i_]; }
    pointer operator->() const { return &(*log_)[i_]; }
    const_iterator& operator++() {
      ++i_;
      return *this;
    }
    const_iterator operator++(int) {
      const_iterator t = *this;
      ++i_;
      return t;
    }
    const_iterator& operator--() {
      --i_;
      return *this;
    }
    const_iterator operator--(int) {
      const_iterator t = *this;
      --i_;
      return t;
    }
    bool operator==(const const_iterator& o) const { return i_ == o.i_; }

   private:
    const EditLog* log_ = nullptr;
    std::size_t i_ = 0;
  };
  const_iterator begin() const { return {this, 0}; }
  const_iterator end() const { return {this, size_}; }
  std::reverse_iterator<const_iterator> rbegin() const { return std::reverse_iterator(end()); }
  std::reverse_iterator<const_iterator> rend() const { return std::reverse_iterator(begin()); }

 private:
  std::vector<std::vector<ForestEdit>> chunks_;
  std::size_t size_ = 0;
};

}  // namespace shotpaint
