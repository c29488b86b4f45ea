#include "shotpaint/haptics/loop_timing.h"

#include <algorithm>
#include <cmath>

namespace shotpaint::haptics {

Percentiles percentiles_of(std::vector<double> values) {
  Percentiles p;
  if (values.empty()) return p;
  std::sort(values.begin(), values.end());
  // Nearest rank: the smallest value with at least q of the values at or below it.
  const auto at = [&](double q) {
    const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(values.size())));
    return values[std::clamp<std::size_t>(rank, 1, values.size()) - 1];
  };
  p.p50 = at(0.50);
  p.p99 = at(0.99);
  p.p999 = at(0.999);
  p.max = values.back();
  return p;
}

LoopTiming::LoopTiming(std::size_t ticks) : period_error_us_(ticks, 0.0), compute_us_(ticks, 0.0) {}

Percentiles LoopTiming::period_error() const {
  return percentiles_of({period_error_us_.begin(), period_error_us_.begin() + long(kept_)});
}

Percentiles LoopTiming::compute() const {
  return percentiles_of({compute_us_.begin(), compute_us_.begin() + long(kept_)});
}

}  // namespace shotpaint::haptics
