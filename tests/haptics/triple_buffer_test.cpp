#include "shotpaint/haptics/triple_buffer.h"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>

namespace shotpaint::haptics {
namespace {

TEST(TripleBuffer, ReadsTheNewestValue) {
  TripleBuffer<int> b;
  bool fresh = true;
  EXPECT_EQ(b.read(&fresh), 0);
  EXPECT_FALSE(fresh);
  b.write(1);
  b.write(2);
  b.write(3);
  EXPECT_EQ(b.read(&fresh), 3);
  EXPECT_TRUE(fresh);
  EXPECT_EQ(b.read(&fresh), 3);
  EXPECT_FALSE(fresh);
  b.write(4);
  EXPECT_EQ(b.read(&fresh), 4);
  EXPECT_TRUE(fresh);
}

// A value the writer fills consistently: a torn read would mix two writes.
struct Pair {
  long a = 0, b = 0;
};

TEST(TripleBuffer, ReaderNeverSeesAHalfWrittenValueOrAnOlderOne) {
  TripleBuffer<Pair> buffer;
  std::atomic<bool> done{false};
  std::thread writer([&] {
    for (long k = 1; k <= 300000; ++k) buffer.write({k, -k});
    done = true;
  });
  long last = 0;
  while (!done) {
    const Pair p = buffer.read();
    ASSERT_EQ(p.a, -p.b);
    ASSERT_GE(p.a, last);
    last = p.a;
  }
  writer.join();
  EXPECT_EQ(buffer.read().a, 300000);
}

}  // namespace
}  // namespace shotpaint::haptics
