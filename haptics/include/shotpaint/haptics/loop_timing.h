// Per-tick timings of the haptic loop, kept in arrays sized before the loop
// starts (recording never allocates), and their percentiles afterwards.
#pragma once

#include <cstddef>
#include <vector>

namespace shotpaint::haptics {

struct Percentiles {
  double p50 = 0.0, p99 = 0.0, p999 = 0.0, max = 0.0;
};

// Nearest-rank percentiles of `values` (copied and sorted); all zero when empty.
Percentiles percentiles_of(std::vector<double> values);

class LoopTiming {
 public:
  // Room for `ticks` ticks; later ticks are counted but not kept.
  explicit LoopTiming(std::size_t ticks);
  // Tick-safe: how late the tick woke after its deadline, and how long its
  // work took, both in microseconds.
  void record(double wake_late_us, double compute_us) {
    if (kept_ < period_error_us_.size()) {
      period_error_us_[kept_] = wake_late_us;
      compute_us_[kept_] = compute_us;
      ++kept_;
    }
    ++ticks_;
  }
  std::size_t ticks() const { return ticks_; }
  std::size_t kept() const { return kept_; }
  Percentiles period_error() const;
  Percentiles compute() const;

 private:
  std::vector<double> period_error_us_;
  std::vector<double> compute_us_;
  std::size_t kept_ = 0;
  std::size_t ticks_ = 0;
};

}  // namespace shotpaint::haptics
