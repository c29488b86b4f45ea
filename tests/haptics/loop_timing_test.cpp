#include "shotpaint/haptics/loop_timing.h"

#include <gtest/gtest.h>

namespace shotpaint::haptics {
namespace {

TEST(LoopTiming, NearestRankPercentiles) {
  std::vector<double> v;
  for (int k = 1000; k >= 1; --k) v.push_back(k);  // 1..1000, unsorted
  const Percentiles p = percentiles_of(v);
  EXPECT_EQ(p.p50, 500.0);
  EXPECT_EQ(p.p99, 990.0);
  EXPECT_EQ(p.p999, 999.0);
  EXPECT_EQ(p.max, 1000.0);
  const Percentiles one = percentiles_of({7.0});
  EXPECT_EQ(one.p50, 7.0);
  EXPECT_EQ(one.p999, 7.0);
  EXPECT_EQ(percentiles_of({}).max, 0.0);
}

TEST(LoopTiming, KeepsWhatFitsAndCountsTheRest) {
  LoopTiming t(3);
  for (int k = 1; k <= 5; ++k) t.record(k, 10.0 * k);
  EXPECT_EQ(t.ticks(), 5u);
  EXPECT_EQ(t.kept(), 3u);
  EXPECT_EQ(t.period_error().max, 3.0);
  EXPECT_EQ(t.compute().p50, 20.0);
}

}  // namespace
}  // namespace shotpaint::haptics
