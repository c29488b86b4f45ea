// The 3D Systems Touch / Phantom (the papers' device) as a HapticDevice,
// through the vendor's OpenHaptics HD runtime (libHD.so), which is loaded with
// dlopen when the device is opened: never linked, never needed to build.
// OpenHaptics runs its own 1 kHz servo thread; one callback on it reads the
// stylus and writes our latest force, and hands both over lock-free, so
// exchange() never waits for that thread.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>

#include "shotpaint/haptics/device.h"
#include "shotpaint/haptics/triple_buffer.h"

namespace shotpaint::haptics {

struct OpenHapticsOptions {
  // The HD runtime: a name the dynamic linker searches for, or a path.
  std::string library_path = "libHD.so";
  // The device's configuration name (as set up in the Touch's setup tool);
  // empty: the default device.
  std::string device_name;
  // Our loop's tick, for the caller's bookkeeping; the servo thread keeps
  // the runtime's own rate.
  double tick_period_s = 0.001;
  // exchange() throws when the servo thread has not called back for longer.
  double stall_timeout_ms = 10.0;
  // The servo callback sends zero force when exchange() has not given a new
  // force for longer (our loop stalled or died without close()).
  double force_hold_ms = 20.0;
  // How long opening waits for the servo thread's first frame.
  double startup_timeout_ms = 1000.0;
};

// Where the stylus stands with the runtime's calibration.
enum class OpenHapticsCalibration { kOk, kUpdating, kNeedsManualInput };

class OpenHapticsDevice : public HapticDevice {
 public:
  // Loads the runtime, initialises the device, reads its capabilities,
  // enables force output, schedules the servo callback, starts the scheduler
  // and waits for its first frame. Throws DeviceError (one sentence) when the
  // runtime is not found (with the dynamic linker's message), lacks an entry
  // point (named), hdInitDevice fails (the runtime's error string and code),
  // the device reports unusable limits, or the scheduler does not start.
  // Throws InvalidInputError for options that are not positive and finite.
  explicit OpenHapticsDevice(const OpenHapticsOptions& options = {});
  ~OpenHapticsDevice() override;
  OpenHapticsDevice(const OpenHapticsDevice&) = delete;
  OpenHapticsDevice& operator=(const OpenHapticsDevice&) = delete;

  // Name "<model> (OpenHaptics)"; the nominal max force; stiffness and
  // damping converted from the runtime's N/mm and N s/mm to N/m and N s/m;
  // the workspace radius is half the smallest side of the usable workspace
  // box (a sphere that fits inside it); 2 buttons (the HD API has no query
  // for the count; Touch and Omni styli have two).
  const DeviceCapabilities& capabilities() const override { return capabilities_; }

  // Tick-safe: no allocation, lock or I/O (atomics and a triple buffer).
  // Publishes `force_n` (non-finite: zero; else clamped to the nominal max)
  // for the servo thread's next frame and returns its newest reading: metres
  // about the usable workspace's centre, in the runtime's frame (x right,
  // y up, z toward the user, as ours). ready is false while the runtime's
  // calibration is not OK (no force is sent then). Throws DeviceError with
  // the runtime's error string after an error in a servo frame, when the
  // servo thread has not called back for stall_timeout_ms, and after close().
  DeviceState exchange(const Vec3& force_n) override;

  // Sends zero force, stops the scheduler, unschedules the callback,
  // disables the device and unloads the runtime. Safe twice; never throws.
  void close() noexcept override;

  OpenHapticsCalibration calibration() const;
  // Servo frames seen so far (diagnostics).
  std::uint64_t servo_frames() const;

 private:
  struct Runtime;  // the HD entry points (in the .cpp)
  struct ServoSample {
    double position_mm[3] = {0, 0, 0};
    double velocity_mm_s[3] = {0, 0, 0};
    std::uint32_t buttons = 0;
    std::int64_t clock_ns = 0;  // CLOCK_MONOTONIC when the frame ran
    bool calibrated = false;
  };
  struct ForceCommand {
    double force_n[3] = {0, 0, 0};
    std::int64_t clock_ns = 0;  // when exchange() published it; 0: never
  };

  static unsigned int servo_callback(void* self);
  unsigned int servo_frame();
  void release() noexcept;

  OpenHapticsOptions options_;
  DeviceCapabilities capabilities_;
  std::unique_ptr<Runtime> hd_;
  void* library_ = nullptr;
  unsigned int handle_ = 0xFFFFFFFFu;  // HD_INVALID_HANDLE
  unsigned long callback_ = 0;         // the scheduler's handle, when scheduled_
  bool scheduled_ = false;
  bool scheduler_started_ = false;
  double workspace_centre_mm_[3] = {0, 0, 0};
  unsigned int calibration_style_ = 0;  // the style hdUpdateCalibration gets; 0: none automatic
  std::int64_t stall_timeout_ns_ = 0, force_hold_ns_ = 0;

  TripleBuffer<ServoSample> samples_;  // servo thread -> exchange()
  TripleBuffer<ForceCommand> forces_;  // exchange() -> servo thread
  std::atomic<std::uint64_t> frames_{0};
  std::atomic<std::uint32_t> error_code_{0};  // first error a servo frame saw
  std::atomic<int> error_internal_{0};
  std::atomic<int> calibration_{0};      // OpenHapticsCalibration
  std::atomic<bool> zero_force_{false};  // closing: frames send zero
  std::string failure_;                  // exchange() failed: it throws this again
  bool closed_ = false;
};

// True when `library` loads and exports hdInitDevice (for `haptics list`).
// Never throws.
bool openhaptics_runtime_present(const std::string& library = "libHD.so");

}  // namespace shotpaint::haptics
