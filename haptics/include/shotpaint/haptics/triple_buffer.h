// The latest value from one writer to one reader without locks: the haptic
// thread publishes its state every tick, the display reads the newest one
// whenever it draws. Neither side ever waits; the reader may skip values.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>

namespace shotpaint::haptics {

template <class T>
class TripleBuffer {
 public:
  // Writer only: publishes `value`.
  void write(const T& value) {
    buffers_[back_] = value;
    // Swap the back buffer with the middle one and mark the middle fresh.
    const std::uint8_t old =
        middle_.exchange(static_cast<std::uint8_t>(back_ | kFresh), std::memory_order_acq_rel);
    back_ = old & kIndex;
  }
  // Reader only: the newest value published (a default T before any).
  // Sets *fresh to whether it is newer than the previous read.
  const T& read(bool* fresh = nullptr) {
    const bool is_fresh = (middle_.load(std::memory_order_relaxed) & kFresh) != 0;
    if (is_fresh) {
      const std::uint8_t old = middle_.exchange(front_, std::memory_order_acq_rel);
      front_ = old & kIndex;
    }
    if (fresh != nullptr) *fresh = is_fresh;
    return buffers_[front_];
  }

 private:
  static constexpr std::uint8_t kIndex = 0x3;
  static constexpr std::uint8_t kFresh = 0x4;
  std::array<T, 3> buffers_{};
  std::uint8_t back_ = 0;                // the writer's
  std::atomic<std::uint8_t> middle_{1};  // shared: index and fresh bit
  std::uint8_t front_ = 2;               // the reader's
};

}  // namespace shotpaint::haptics
