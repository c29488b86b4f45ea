#include "shotpaint/haptics/haptic_loop.h"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>
#include <vector>

namespace shotpaint::haptics {
namespace {

// A device that records every force it is sent and can be told to fail.
class RecordingDevice : public HapticDevice {
 public:
  explicit RecordingDevice(std::size_t fail_after = SIZE_MAX, bool ready = true)
      : fail_after_(fail_after), ready_(ready) {
    caps_.name = "recording";
    caps_.max_force_n = 5.0;
    forces_.reserve(100000);
  }
  const DeviceCapabilities& capabilities() const override { return caps_; }
  DeviceState exchange(const Vec3& force_n) override {
    if (forces_.size() >= fail_after_) throw DeviceError("the test device was unplugged");
    forces_.push_back(force_n);
    DeviceState s;
    s.position_m = Vec3(0.001 * double(forces_.size()), 0.0, 0.0);
    s.ready = ready_;
    return s;
  }
  void close() noexcept override {}
  std::vector<Vec3> forces_;
  DeviceCapabilities caps_;

 private:
  std::size_t fail_after_;
  bool ready_;
};

// Returns a fixed force; optionally stalls once.
class FixedModel : public TickModel {
 public:
  explicit FixedModel(Vec3 force, std::uint64_t stall_at = UINT64_MAX)
      : force_(force), stall_at_(stall_at) {}
  Vec3 tick(const DeviceState& state, double, ContactEvent& event) override {
    if (event.tick == stall_at_) std::this_thread::sleep_for(std::chrono::milliseconds(120));
    event.contact = true;
    event.tool = state.position_m;
    return force_;
  }

 private:
  Vec3 force_;
  std::uint64_t stall_at_;
};

LoopOptions short_run(double seconds) {
  LoopOptions o;
  o.duration_s = seconds;
  o.realtime = false;
  o.watchdog_ms = 1000.0;  // the machine is shared: only the watchdog test tests it
  return o;
}

TEST(HapticLoop, RunsItsTicksAndEndsWithNoForce) {
  RecordingDevice device;
  FixedModel model(Vec3(1.0, 2.0, 0.0));
  HapticLoop loop(device, model, short_run(0.2));
  loop.start();
  const LoopReport r = loop.wait();
  EXPECT_EQ(r.ticks, 200u);
  EXPECT_EQ(r.stop_reason, "duration reached");
  EXPECT_FALSE(r.faulted);
  ASSERT_EQ(device.forces_.size(), 201u);           // every tick, then the final zero
  EXPECT_EQ(device.forces_.front(), Vec3::Zero());  // nothing computed yet
  EXPECT_EQ(device.forces_[100], Vec3(1.0, 2.0, 0.0));
  EXPECT_EQ(device.forces_.back(), Vec3::Zero());
  EXPECT_FALSE(loop.running());
  // Every tick's event reached the queue, in order.
  ContactEvent e;
  std::uint64_t expected = 0;
  while (loop.contacts().try_pop(e)) EXPECT_EQ(e.tick, expected++);
  EXPECT_EQ(expected, 200u);
  EXPECT_EQ(loop.display().read().tick, 199u);
  EXPECT_GT(r.step_compute_us.max, 0.0);
}

TEST(HapticLoop, ForcesAreClampedAndNeverNaN) {
  const double nan = std::nan("");
  for (const Vec3& asked :
       {Vec3(30.0, 40.0, 0.0), Vec3(nan, 0.0, 0.0), Vec3(1e300, 1e300, 1e300)}) {
    RecordingDevice device;
    FixedModel model(asked);
    HapticLoop loop(device, model, short_run(0.02));
    loop.start();
    loop.wait();
    for (const Vec3& f : device.forces_) {
      ASSERT_TRUE(f.allFinite()) << asked.transpose();
      EXPECT_LE(f.norm(), 5.0 + 1e-12) << asked.transpose();
    }
    if (asked.allFinite()) {
      EXPECT_NEAR(device.forces_[5].norm(), 5.0, 1e-12);
      EXPECT_TRUE(device.forces_[5].normalized().isApprox((asked / asked.maxCoeff()).normalized()));
    } else {
      EXPECT_EQ(device.forces_[5], Vec3::Zero());
    }
  }
}

TEST(HapticLoop, NoForceUntilTheDeviceIsReady) {
  RecordingDevice device(SIZE_MAX, /*ready=*/false);
  FixedModel model(Vec3(1.0, 0.0, 0.0));
  HapticLoop loop(device, model, short_run(0.02));
  loop.start();
  loop.wait();
  for (const Vec3& f : device.forces_) EXPECT_EQ(f, Vec3::Zero());
}

TEST(HapticLoop, AnUnpluggedDeviceStopsTheLoopAndSaysSo) {
  RecordingDevice device(/*fail_after=*/50);
  FixedModel model(Vec3(1.0, 0.0, 0.0));
  HapticLoop loop(device, model, short_run(1.0));
  loop.start();
  const LoopReport r = loop.wait();
  EXPECT_TRUE(r.faulted);
  EXPECT_EQ(r.ticks, 50u);
  EXPECT_NE(r.stop_reason.find("unplugged"), std::string::npos) << r.stop_reason;
}

TEST(HapticLoop, TheWatchdogStopsALoopThatFallsBehind) {
  RecordingDevice device;
  FixedModel model(Vec3(1.0, 0.0, 0.0), /*stall_at=*/20);  // one tick takes 120 ms
  LoopOptions o = short_run(2.0);
  o.watchdog_ms = 60.0;  // far above what a loaded test machine adds, far below the stall
  HapticLoop loop(device, model, o);
  loop.start();
  const LoopReport r = loop.wait();
  EXPECT_TRUE(r.faulted);
  EXPECT_NE(r.stop_reason.find("missed its deadlines"), std::string::npos) << r.stop_reason;
  EXPECT_EQ(r.ticks, 21u);  // ticks 0..20; the next one woke 120 ms late
  EXPECT_EQ(device.forces_.back(), Vec3::Zero());
}

TEST(HapticLoop, StopsWhenAsked) {
  RecordingDevice device;
  FixedModel model(Vec3::Zero());
  LoopOptions o = short_run(0.0);  // until stopped
  HapticLoop loop(device, model, o);
  loop.start();
  EXPECT_THROW(loop.start(), DeviceError);
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  loop.stop();
  const LoopReport r = loop.wait();
  EXPECT_EQ(r.stop_reason, "stopped");
  EXPECT_GT(r.ticks, 0u);
  EXPECT_FALSE(r.faulted);
}

TEST(HapticLoop, RealTimeIsAskedForAndTheOutcomeReported) {
  RecordingDevice device;
  FixedModel model(Vec3::Zero());
  LoopOptions o = short_run(0.02);
  o.realtime = true;
  HapticLoop loop(device, model, o);
  loop.start();
  const LoopReport r = loop.wait();
  // Either it got SCHED_FIFO, or the note says why not.
  if (!r.realtime) {
    EXPECT_NE(r.realtime_note.find("refused"), std::string::npos) << r.realtime_note;
  } else {
    EXPECT_TRUE(r.realtime_note.empty()) << r.realtime_note;
  }
  EXPECT_EQ(r.ticks, 20u);
}

TEST(HapticLoop, BadOptionsAreRefused) {
  RecordingDevice device;
  FixedModel model(Vec3::Zero());
  for (double bad : {0.0, -1.0, std::nan("")}) {
    LoopOptions rate;
    rate.rate_hz = bad;
    EXPECT_THROW(HapticLoop(device, model, rate), InvalidInputError);
    LoopOptions watchdog;
    watchdog.watchdog_ms = bad;
    EXPECT_THROW(HapticLoop(device, model, watchdog), InvalidInputError);
  }
}

}  // namespace
}  // namespace shotpaint::haptics
