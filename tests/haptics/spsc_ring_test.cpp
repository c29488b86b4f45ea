#include "shotpaint/haptics/spsc_ring.h"

#include <gtest/gtest.h>

#include <thread>

namespace shotpaint::haptics {
namespace {

TEST(SpscRing, KeepsOrderAndSaysWhenFull) {
  SpscRing<int, 4> ring;
  int out = -1;
  EXPECT_FALSE(ring.try_pop(out));
  for (int k = 0; k < 4; ++k) EXPECT_TRUE(ring.try_push(k));
  EXPECT_FALSE(ring.try_push(99));
  EXPECT_EQ(ring.dropped(), 1u);
  for (int k = 0; k < 4; ++k) {
    ASSERT_TRUE(ring.try_pop(out));
    EXPECT_EQ(out, k);
  }
  EXPECT_FALSE(ring.try_pop(out));
  // Wrapping round the end of the slots.
  for (int k = 10; k < 16; ++k) {
    EXPECT_TRUE(ring.try_push(k));
    ASSERT_TRUE(ring.try_pop(out));
    EXPECT_EQ(out, k);
  }
}

TEST(SpscRing, TwoThreadsLoseNothingAndKeepOrder) {
  SpscRing<long, 64> ring;
  constexpr long kCount = 200000;
  std::thread producer([&] {
    for (long k = 0; k < kCount;) {
      if (ring.try_push(k)) ++k;
    }
  });
  long expected = 0, value = 0;
  while (expected < kCount) {
    if (ring.try_pop(value)) {
      ASSERT_EQ(value, expected);
      ++expected;
    }
  }
  producer.join();
  EXPECT_FALSE(ring.try_pop(value));
}

}  // namespace
}  // namespace shotpaint::haptics
