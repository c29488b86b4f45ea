// OpenHapticsDevice through the fake HD runtime (tests/haptics/fake_hd_runtime.cpp),
// which the device loads with dlopen as it would libHD.so. The test opens the
// same file itself to reach the fake's controls: the same handle, the same state.
#include "shotpaint/haptics/openhaptics_device.h"

#include <dlfcn.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <thread>

namespace shotpaint::haptics {
namespace {

using namespace std::chrono_literals;

struct FakeHd {
  void* handle = nullptr;
  void (*reset)() = nullptr;
  void (*set_state)(const double*, const double*, int) = nullptr;
  void (*set_nominal)(double, double, double, const double*) = nullptr;
  void (*last_force)(double*) = nullptr;
  unsigned long (*frames)() = nullptr;
  int (*initialized)() = nullptr;
  int (*scheduler_running)() = nullptr;
  int (*scheduled_callbacks)() = nullptr;
  void (*init_name)(char*, unsigned long) = nullptr;
  void (*fail_init)(unsigned, int) = nullptr;
  void (*fail_start)(int) = nullptr;
  void (*inject_error)(unsigned, int) = nullptr;
  void (*stall_scheduler)(int) = nullptr;
  void (*set_calibration)(unsigned) = nullptr;
  int (*updated_calibration_style)() = nullptr;
  const char* (*error_string)(unsigned) = nullptr;  // the runtime's own hdGetErrorString

  template <class F>
  void bind(F& slot, const char* name) {
    slot = reinterpret_cast<F>(::dlsym(handle, name));
    if (slot == nullptr) throw std::runtime_error(std::string("fake HD runtime lacks ") + name);
  }

  static FakeHd& get() {
    static FakeHd fake = [] {
      FakeHd f;
      f.handle = ::dlopen(SHOTPAINT_FAKE_HD, RTLD_NOW | RTLD_LOCAL);
      if (f.handle == nullptr)
        throw std::runtime_error(std::string("cannot load ") + SHOTPAINT_FAKE_HD);
      f.bind(f.reset, "fake_hd_reset");
      f.bind(f.set_state, "fake_hd_set_state");
      f.bind(f.set_nominal, "fake_hd_set_nominal");
      f.bind(f.last_force, "fake_hd_last_force");
      f.bind(f.frames, "fake_hd_frames");
      f.bind(f.initialized, "fake_hd_initialized");
      f.bind(f.scheduler_running, "fake_hd_scheduler_running");
      f.bind(f.scheduled_callbacks, "fake_hd_scheduled_callbacks");
      f.bind(f.init_name, "fake_hd_init_name");
      f.bind(f.fail_init, "fake_hd_fail_init");
      f.bind(f.fail_start, "fake_hd_fail_start");
      f.bind(f.inject_error, "fake_hd_inject_error");
      f.bind(f.stall_scheduler, "fake_hd_stall_scheduler");
      f.bind(f.set_calibration, "fake_hd_set_calibration");
      f.bind(f.updated_calibration_style, "fake_hd_updated_calibration_style");
      f.bind(f.error_string, "hdGetErrorString");
      return f;
    }();
    return fake;
  }

  Vec3 force() const {
    double f[3];
    last_force(f);
    return Vec3(f[0], f[1], f[2]);
  }
  // Waits until the servo thread has run `n` more frames (or 2 s).
  void wait_frames(unsigned long n) const {
    const unsigned long target = frames() + n;
    const auto give_up = std::chrono::steady_clock::now() + 2s;
    while (frames() < target && std::chrono::steady_clock::now() < give_up)
      std::this_thread::sleep_for(1ms);
  }
};

// Generous timeouts: the machine is shared, and only the test that is about
// a timeout sets a short one.
OpenHapticsOptions fake_options() {
  OpenHapticsOptions o;
  o.library_path = SHOTPAINT_FAKE_HD;
  o.stall_timeout_ms = 500.0;
  o.force_hold_ms = 1000.0;
  return o;
}

// exchange(), then again once the servo thread has taken the force and
// read the stylus anew.
DeviceState settle(OpenHapticsDevice& device, const Vec3& force) {
  device.exchange(force);
  FakeHd::get().wait_frames(3);
  return device.exchange(force);
}

std::string libm_path() {
  void* libm = ::dlopen("libm.so.6", RTLD_NOW | RTLD_LOCAL);
  if (libm == nullptr) return {};
  Dl_info info{};
  const bool found = ::dladdr(::dlsym(libm, "cos"), &info) != 0 && info.dli_fname != nullptr;
  std::string path = found ? info.dli_fname : "";
  ::dlclose(libm);
  return path;
}

std::string message_of(const OpenHapticsOptions& o) {
  try {
    OpenHapticsDevice device(o);
  } catch (const DeviceError& e) {
    return e.what();
  }
  return "(no DeviceError)";
}

class OpenHapticsDeviceTest : public ::testing::Test {
 protected:
  void SetUp() override { FakeHd::get().reset(); }
  void TearDown() override { FakeHd::get().reset(); }
  FakeHd& fake = FakeHd::get();
};

TEST_F(OpenHapticsDeviceTest, CapabilitiesComeFromTheRuntimeInSiUnits) {
  const double box_mm[6] = {-100.0, -40.0, -30.0, 120.0, 80.0, 50.0};
  fake.set_nominal(2.5, 0.8, 0.005, box_mm);
  OpenHapticsDevice device(fake_options());
  const DeviceCapabilities& caps = device.capabilities();
  EXPECT_NE(caps.name.find("Touch"), std::string::npos) << caps.name;
  EXPECT_TRUE(caps.force_output);
  EXPECT_DOUBLE_EQ(caps.max_force_n, 2.5);
  EXPECT_DOUBLE_EQ(caps.max_stiffness_n_per_m, 800.0);  // 0.8 N/mm
  EXPECT_DOUBLE_EQ(caps.max_damping_ns_per_m, 5.0);     // 0.005 N s/mm
  EXPECT_DOUBLE_EQ(caps.workspace_radius_m, 0.040);     // half the 80 mm side
  EXPECT_EQ(caps.buttons, 2);
  EXPECT_EQ(fake.initialized(), 1);
  EXPECT_EQ(fake.scheduler_running(), 1);
  EXPECT_EQ(fake.scheduled_callbacks(), 1);
  char name[64];
  fake.init_name(name, sizeof name);
  EXPECT_STREQ(name, "<default>");
  EXPECT_GT(device.servo_frames(), 0u);
}

TEST_F(OpenHapticsDeviceTest, TheDeviceNameReachesTheRuntime) {
  OpenHapticsOptions o = fake_options();
  o.device_name = "Left Touch";
  OpenHapticsDevice device(o);
  char name[64];
  fake.init_name(name, sizeof name);
  EXPECT_STREQ(name, "Left Touch");
}

TEST_F(OpenHapticsDeviceTest, StylusStateArrivesInMetresAboutTheWorkspaceCentre) {
  const double box_mm[6] = {-70.0, -40.0, -30.0, 90.0, 80.0, 50.0};  // centre (10, 20, 10) mm
  fake.set_nominal(3.3, 0.4, 0.004, box_mm);
  OpenHapticsDevice device(fake_options());
  const double p_mm[3] = {30.0, -5.0, 12.5}, v_mm_s[3] = {100.0, -200.0, 50.0};
  fake.set_state(p_mm, v_mm_s, 0b11);
  const DeviceState s = settle(device, Vec3::Zero());
  EXPECT_NEAR(s.position_m.x(), 0.020, 1e-12);
  EXPECT_NEAR(s.position_m.y(), -0.025, 1e-12);
  EXPECT_NEAR(s.position_m.z(), 0.0025, 1e-12);
  EXPECT_NEAR(s.velocity_m_s.x(), 0.1, 1e-12);
  EXPECT_NEAR(s.velocity_m_s.y(), -0.2, 1e-12);
  EXPECT_NEAR(s.velocity_m_s.z(), 0.05, 1e-12);
  EXPECT_EQ(s.buttons, 0b11u);
  EXPECT_TRUE(s.ready);
}

TEST_F(OpenHapticsDeviceTest, ForcesArriveFiniteAndWithinTheNominalMaximum) {
  const double box_mm[6] = {-80.0, -60.0, -35.0, 80.0, 60.0, 35.0};
  fake.set_nominal(2.5, 0.4, 0.004, box_mm);
  OpenHapticsDevice device(fake_options());
  settle(device, Vec3(1.0, -0.5, 0.25));
  Vec3 f = fake.force();
  EXPECT_NEAR((f - Vec3(1.0, -0.5, 0.25)).norm(), 0.0, 1e-12) << f.transpose();

  settle(device, Vec3(30.0, 0.0, 40.0));  // 50 N: scaled down to 2.5 N, same direction
  f = fake.force();
  EXPECT_NEAR((f - Vec3(1.5, 0.0, 2.0)).norm(), 0.0, 1e-12) << f.transpose();

  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (const Vec3& bad : {Vec3(nan, 1.0, 1.0), Vec3(inf, 0.0, 0.0), Vec3(0.5, -inf, 0.0)}) {
    settle(device, Vec3(1.0, 1.0, 1.0));
    ASSERT_GT(fake.force().norm(), 0.5);
    settle(device, bad);
    f = fake.force();
    EXPECT_TRUE(f.allFinite()) << bad.transpose();
    EXPECT_EQ(f, Vec3::Zero()) << bad.transpose();
  }
}

TEST_F(OpenHapticsDeviceTest, AForceIsDroppedWhenExchangeStopsComing) {
  OpenHapticsOptions o = fake_options();
  o.force_hold_ms = 20.0;
  OpenHapticsDevice device(o);
  settle(device, Vec3(0.0, 1.0, 0.0));
  ASSERT_NEAR(fake.force().y(), 1.0, 1e-12);
  std::this_thread::sleep_for(100ms);  // our loop "stalls"
  fake.wait_frames(2);
  EXPECT_EQ(fake.force(), Vec3::Zero());
}

TEST_F(OpenHapticsDeviceTest, AnAbsentRuntimeIsNamedWithItsPath) {
  OpenHapticsOptions o = fake_options();
  o.library_path = SHOTPAINT_TEST_TMP "/no-such-dir/libHD.so";
  const std::string m = message_of(o);
  EXPECT_NE(m.find("not found"), std::string::npos) << m;
  EXPECT_NE(m.find(o.library_path), std::string::npos) << m;
  EXPECT_FALSE(openhaptics_runtime_present(o.library_path));
}

TEST_F(OpenHapticsDeviceTest, ALibraryWithoutTheHdApiNamesTheMissingEntryPoint) {
  const std::string libm = libm_path();
  ASSERT_FALSE(libm.empty()) << "the test needs libm's path";
  OpenHapticsOptions o = fake_options();
  o.library_path = libm;
  const std::string m = message_of(o);
  EXPECT_NE(m.find("lacks the entry point hdInitDevice"), std::string::npos) << m;
  EXPECT_NE(m.find(libm), std::string::npos) << m;
  EXPECT_FALSE(openhaptics_runtime_present(libm));
  EXPECT_TRUE(openhaptics_runtime_present(SHOTPAINT_FAKE_HD));
}

TEST_F(OpenHapticsDeviceTest, AFailedInitCarriesTheRuntimesMessageAndCodes) {
  fake.fail_init(0x0302, 42);  // HD_COMM_ERROR
  const std::string m = message_of(fake_options());
  EXPECT_NE(m.find("hdInitDevice failed"), std::string::npos) << m;
  EXPECT_NE(m.find(fake.error_string(0x0302)), std::string::npos) << m;
  EXPECT_NE(m.find("0x0302"), std::string::npos) << m;
  EXPECT_NE(m.find("internal 42"), std::string::npos) << m;
  EXPECT_EQ(fake.scheduler_running(), 0);
  EXPECT_EQ(fake.scheduled_callbacks(), 0);
}

TEST_F(OpenHapticsDeviceTest, ASchedulerThatWillNotStartIsReportedAndEverythingReleased) {
  fake.fail_start(1);
  const std::string m = message_of(fake_options());
  EXPECT_NE(m.find("scheduler would not start"), std::string::npos) << m;
  EXPECT_NE(m.find(fake.error_string(0x0304)), std::string::npos) << m;  // HD_TIMER_ERROR
  EXPECT_EQ(fake.initialized(), 0);
  EXPECT_EQ(fake.scheduled_callbacks(), 0);
  fake.fail_start(0);
  OpenHapticsDevice again(fake_options());  // the device was disabled: it opens again
  EXPECT_EQ(fake.initialized(), 1);
}

TEST_F(OpenHapticsDeviceTest, AnErrorInAServoFrameMakesExchangeThrowAndZeroesTheForce) {
  OpenHapticsDevice device(fake_options());
  settle(device, Vec3(0.0, 0.0, 1.0));
  ASSERT_NEAR(fake.force().z(), 1.0, 1e-12);
  fake.inject_error(0x0300, 9);  // HD_DEVICE_FAULT
  fake.wait_frames(3);
  try {
    device.exchange(Vec3(0.0, 0.0, 1.0));
    FAIL() << "exchange did not throw after a servo error";
  } catch (const DeviceError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(fake.error_string(0x0300)), std::string::npos) << m;
    EXPECT_NE(m.find("0x0300"), std::string::npos) << m;
  }
  fake.wait_frames(3);
  EXPECT_EQ(fake.force(), Vec3::Zero());
  EXPECT_THROW(device.exchange(Vec3::Zero()), DeviceError);  // and it stays failed
}

TEST_F(OpenHapticsDeviceTest, AStalledSchedulerMakesExchangeThrowWithinBoundedTicks) {
  OpenHapticsOptions o = fake_options();
  o.stall_timeout_ms = 50.0;
  OpenHapticsDevice device(o);
  for (int i = 0; i < 30; ++i) {  // a running servo thread: no complaint
    ASSERT_NO_THROW(device.exchange(Vec3::Zero()));
    std::this_thread::sleep_for(1ms);
  }
  fake.stall_scheduler(1);
  const auto stalled = std::chrono::steady_clock::now();
  int ticks = 0;
  std::string message;
  while (ticks < 5000 && message.empty()) {
    try {
      device.exchange(Vec3::Zero());
      ++ticks;
      std::this_thread::sleep_for(1ms);
    } catch (const DeviceError& e) {
      message = e.what();
    }
  }
  const double waited_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - stalled).count();
  EXPECT_NE(message.find("stopped answering"), std::string::npos) << message;
  EXPECT_LE(ticks, 500);  // about 50 at 1 kHz (fewer when sleeps overrun)
  EXPECT_LT(waited_ms, 2000.0);
  EXPECT_THROW(device.exchange(Vec3::Zero()), DeviceError);  // it stays failed
  fake.stall_scheduler(0);
  fake.wait_frames(2);
  EXPECT_THROW(device.exchange(Vec3::Zero()), DeviceError);  // even when frames resume
}

TEST_F(OpenHapticsDeviceTest, CloseZeroesTheForceReleasesEverythingAndIsSafeTwice) {
  OpenHapticsDevice device(fake_options());
  settle(device, Vec3(1.0, 0.0, 0.0));
  ASSERT_NEAR(fake.force().x(), 1.0, 1e-12);
  device.close();
  EXPECT_EQ(fake.force(), Vec3::Zero());
  EXPECT_EQ(fake.scheduler_running(), 0);
  EXPECT_EQ(fake.scheduled_callbacks(), 0);
  EXPECT_EQ(fake.initialized(), 0);
  device.close();
  EXPECT_THROW(device.exchange(Vec3::Zero()), DeviceError);
}

TEST_F(OpenHapticsDeviceTest, ACalibrationTheRuntimeCanUpdateIsUpdated) {
  fake.set_calibration(0x5001);  // HD_CALIBRATION_NEEDS_UPDATE; the fake is an inkwell Touch
  OpenHapticsDevice device(fake_options());
  const DeviceState s = settle(device, Vec3::Zero());
  EXPECT_EQ(fake.updated_calibration_style(), 4);  // HD_CALIBRATION_INKWELL
  EXPECT_TRUE(s.ready);
  EXPECT_EQ(device.calibration(), OpenHapticsCalibration::kOk);
}

TEST_F(OpenHapticsDeviceTest, NoForceUntilTheUserCalibrates) {
  fake.set_calibration(0x5002);  // HD_CALIBRATION_NEEDS_MANUAL_INPUT
  OpenHapticsDevice device(fake_options());
  DeviceState s = settle(device, Vec3(1.0, 0.0, 0.0));
  EXPECT_FALSE(s.ready);
  EXPECT_EQ(device.calibration(), OpenHapticsCalibration::kNeedsManualInput);
  EXPECT_EQ(fake.force(), Vec3::Zero());
  EXPECT_EQ(fake.updated_calibration_style(), -1);
  fake.set_calibration(0x5000);  // the stylus went into the inkwell
  settle(device, Vec3(1.0, 0.0, 0.0));
  s = settle(device, Vec3(1.0, 0.0, 0.0));
  EXPECT_TRUE(s.ready);
  EXPECT_NEAR(fake.force().x(), 1.0, 1e-12);
}

TEST_F(OpenHapticsDeviceTest, OptionsMustBePositive) {
  OpenHapticsOptions o = fake_options();
  o.stall_timeout_ms = 0.0;
  EXPECT_THROW(OpenHapticsDevice{o}, InvalidInputError);
  o = fake_options();
  o.tick_period_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(OpenHapticsDevice{o}, InvalidInputError);
  EXPECT_EQ(fake.initialized(), 0);
}

}  // namespace
}  // namespace shotpaint::haptics
