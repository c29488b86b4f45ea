// A bounded single-producer single-consumer queue without locks: the haptic
// thread hands contact events to the paint loop through it and never waits.
// One thread may push and one other thread may pop; both are wait-free.
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <new>

namespace shotpaint::haptics {

template <class T, std::size_t Capacity>
class SpscRing {
  static_assert(Capacity >= 2 && (Capacity & (Capacity - 1)) == 0,
                "Capacity must be a power of two");

 public:
  // Producer only. False (and the item dropped) when the ring is full.
  bool try_push(const T& item) {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_.load(std::memory_order_acquire) == Capacity) {
      dropped_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    slots_[head & (Capacity - 1)] = item;
    head_.store(head + 1, std::memory_order_release);
    return true;
  }
  // Consumer only. False when empty.
  bool try_pop(T& item) {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_.load(std::memory_order_acquire)) return false;
    item = slots_[tail & (Capacity - 1)];
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }
  // Items pushed that did not fit; either thread may read it.
  std::size_t dropped() const { return dropped_.load(std::memory_order_relaxed); }
  static constexpr std::size_t capacity() { return Capacity; }

 private:
  // Producer and consumer indices on their own cache lines.
  alignas(64) std::atomic<std::size_t> head_{0};
  alignas(64) std::atomic<std::size_t> tail_{0};
  alignas(64) std::atomic<std::size_t> dropped_{0};
  std::array<T, Capacity> slots_{};
};

}  // namespace shotpaint::haptics
