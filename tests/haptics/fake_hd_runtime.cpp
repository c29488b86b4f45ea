// A stand-in for the vendor's OpenHaptics HD runtime (libHD.so), for tests on
// machines without a Touch. It exports the HD entry points that
// OpenHapticsDevice uses, with the HD API's C signatures and constant values,
// and simulates a device: a scheduler thread at about 1 kHz that runs the
// scheduled callbacks, a stylus position, velocity and buttons the test sets,
// the last force a frame sent, a calibration state, and injected errors.
// The fake_hd_* functions are for the tests only; they reach them with dlsym
// on their own dlopen of this file (the same handle, so the same state).
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <string>
#include <thread>
#include <utility>

#include "hd_abi.h"

namespace {

using namespace shotpaint::haptics::hd;  // the HD API, as the real runtime has it

constexpr HHD kHandle = 1;

struct Device {
  std::mutex mutex;  // guards everything below but the atomics
  // What the test sets.
  std::array<double, 3> position_mm{}, velocity_mm_s{};
  int buttons = 0;
  double max_force_n = 3.3, max_stiffness_n_per_mm = 0.4, max_damping_ns_per_mm = 0.004;
  std::array<double, 6> usable_mm{-80.0, -60.0, -35.0, 80.0, 60.0, 35.0};
  int calibration_style = static_cast<int>(HD_CALIBRATION_INKWELL);  // as a Touch
  HDenum calibration = HD_CALIBRATION_OK;
  HDerror fail_init = HD_SUCCESS;
  int fail_init_internal = 0;
  bool fail_start = false;
  HDerror inject = HD_SUCCESS;  // pushed by the next hdEndFrame
  int inject_internal = 0;
  // What the runtime keeps.
  bool initialized = false, force_output = false, in_frame = false;
  std::string init_name;
  std::array<double, 3> pending_force{}, last_force{};
  std::array<HDErrorInfo, 16> errors{};
  std::size_t error_count = 0;
  int updated_calibration_style = -1;
  struct Slot {
    HDSchedulerCallback callback = nullptr;
    void* data = nullptr;
    HDushort priority = 0;
    HDSchedulerHandle handle = 0;
  };
  std::array<Slot, 8> slots{};
  HDSchedulerHandle next_handle = 1;
  std::atomic<bool> running{false}, stalled{false};
  std::atomic<unsigned long> frames{0};
  std::thread scheduler;

  void push_error(HDerror code, int internal) {
    if (error_count == errors.size()) return;  // the oldest stay: the stack is full
    errors[error_count++] = HDErrorInfo{code, internal, initialized ? kHandle : HD_INVALID_HANDLE};
  }
  void stop() {
    running = false;
    if (scheduler.joinable()) scheduler.join();
  }
  ~Device() { stop(); }
};

Device& device() {
  static Device d;
  return d;
}

// One servo tick: every scheduled callback, highest priority first; a
// callback that returns HD_CALLBACK_DONE is unscheduled.
void run_callbacks(Device& d) {
  std::array<Device::Slot, 8> due{};
  {
    std::lock_guard lock(d.mutex);
    due = d.slots;
  }
  // Insertion sort: stable, and no heap (std::stable_sort's buffer would be).
  for (std::size_t i = 1; i < due.size(); ++i) {
    for (std::size_t j = i; j > 0 && due[j].priority > due[j - 1].priority; --j)
      std::swap(due[j], due[j - 1]);
  }
  for (const Device::Slot& s : due) {
    if (s.callback == nullptr) continue;
    if (s.callback(s.data) == HD_CALLBACK_DONE) {
      std::lock_guard lock(d.mutex);
      for (Device::Slot& live : d.slots) {
        if (live.handle == s.handle) live = Device::Slot{};
      }
    }
  }
}

void scheduler_thread(Device* d) {
  using clock = std::chrono::steady_clock;
  auto next = clock::now();
  while (d->running.load()) {
    next += std::chrono::milliseconds(1);
    std::this_thread::sleep_until(next);
    if (clock::now() - next > std::chrono::milliseconds(5)) next = clock::now();  // no bursts
    if (d->stalled.load()) continue;
    run_callbacks(*d);
    d->frames.fetch_add(1);
  }
}

}  // namespace

extern "C" {

// ---- The HD API ------------------------------------------------------------

HHD hdInitDevice(const char* config_name) {
  Device& d = device();
  std::lock_guard lock(d.mutex);
  d.init_name = config_name == nullptr ? "<default>" : config_name;
  if (d.fail_init != HD_SUCCESS) {
    d.push_error(d.fail_init, d.fail_init_internal);
    return HD_INVALID_HANDLE;
  }
  if (d.initialized) {
    d.push_error(HD_DEVICE_ALREADY_INITIATED, 0);
    return HD_INVALID_HANDLE;
  }
  d.initialized = true;
  return kHandle;
}

void hdDisableDevice(HHD hhd) {
  Device& d = device();
  std::lock_guard lock(d.mutex);
  if (hhd != kHandle) return;
  d.initialized = false;
  d.force_output = false;
}

void hdMakeCurrentDevice(HHD) {}

HDErrorInfo hdGetError() {
  Device& d = device();
  std::lock_guard lock(d.mutex);
  if (d.error_count == 0) return HDErrorInfo{HD_SUCCESS, 0, HD_INVALID_HANDLE};
  return d.errors[--d.error_count];  // the most recent first, as the HD API does
}

const char* hdGetErrorString(HDerror code) {
  switch (code) {
    case HD_SUCCESS:
      return "fake HD: no error";
    case HD_INVALID_ENUM:
      return "fake HD: invalid parameter";
    case HD_INVALID_OPERATION:
      return "fake HD: invalid operation";
    case HD_DEVICE_ALREADY_INITIATED:
      return "fake HD: device already initiated";
    case HD_TIMER_ERROR:
      return "fake HD: the servo timer could not be started";
    case HD_ILLEGAL_BEGIN:
      return "fake HD: frame begun twice";
    default:
      return "fake HD: device fault";
  }
}

void hdEnable(HDenum cap) {
  Device& d = device();
  std::lock_guard lock(d.mutex);
  if (cap == HD_FORCE_OUTPUT)
    d.force_output = true;
  else if (cap != HD_MAX_FORCE_CLAMPING)
    d.push_error(HD_INVALID_ENUM, 0);
}

void hdStartScheduler() {
  Device& d = device();
  std::lock_guard lock(d.mutex);
  if (d.fail_start) {
    d.push_error(HD_TIMER_ERROR, 7);
    return;
  }
  if (d.running.exchange(true)) return;
  d.scheduler = std::thread(scheduler_thread, &d);
}

void hdStopScheduler() { device().stop(); }

HDSchedulerHandle hdScheduleAsynchronous(HDSchedulerCallback callback, void* data,
                                         HDushort priority) {
  Device& d = device();
  std::lock_guard lock(d.mutex);
  for (Device::Slot& s : d.slots) {
    if (s.callback == nullptr) {
      s = Device::Slot{callback, data, priority, d.next_handle++};
      return s.handle;
    }
  }
  d.push_error(HD_SCHEDULER_FULL, 0);
  return 0;
}

void hdUnschedule(HDSchedulerHandle handle) {
  Device& d = device();
  std::lock_guard lock(d.mutex);
  for (Device::Slot& s : d.slots) {
    if (s.handle == handle) s = Device::Slot{};
  }
}

void hdBeginFrame(HHD) {
  Device& d = device();
  std::lock_guard lock(d.mutex);
  if (d.in_frame) d.push_error(HD_ILLEGAL_BEGIN, 0);
  d.in_frame = true;
}

void hdEndFrame(HHD) {
  Device& d = device();
  std::lock_guard lock(d.mutex);
  d.in_frame = false;
  d.last_force = d.force_output ? d.pending_force : std::array<double, 3>{};
  if (d.inject != HD_SUCCESS) {
    d.push_error(d.inject, d.inject_internal);
    d.inject = HD_SUCCESS;
  }
}

void hdGetDoublev(HDenum name, double* out) {
  Device& d = device();
  std::lock_guard lock(d.mutex);
  switch (name) {
    case HD_CURRENT_POSITION:
      std::copy(d.position_mm.begin(), d.position_mm.end(), out);
      break;
    case HD_CURRENT_VELOCITY:
      std::copy(d.velocity_mm_s.begin(), d.velocity_mm_s.end(), out);
      break;
    case HD_CURRENT_FORCE:
      std::copy(d.pending_force.begin(), d.pending_force.end(), out);
      break;
    case HD_NOMINAL_MAX_FORCE:
      *out = d.max_force_n;
      break;
    case HD_NOMINAL_MAX_STIFFNESS:
      *out = d.max_stiffness_n_per_mm;
      break;
    case HD_NOMINAL_MAX_DAMPING:
      *out = d.max_damping_ns_per_mm;
      break;
    case HD_USABLE_WORKSPACE_DIMENSIONS:
      std::copy(d.usable_mm.begin(), d.usable_mm.end(), out);
      break;
    default:
      d.push_error(HD_INVALID_ENUM, 0);
  }
}

void hdGetIntegerv(HDenum name, int* out) {
  Device& d = device();
  std::lock_guard lock(d.mutex);
  if (name == HD_CURRENT_BUTTONS)
    *out = d.buttons;
  else if (name == HD_CALIBRATION_STYLE)
    *out = d.calibration_style;
  else
    d.push_error(HD_INVALID_ENUM, 0);
}

void hdSetDoublev(HDenum name, const double* in) {
  Device& d = device();
  std::lock_guard lock(d.mutex);
  if (name != HD_CURRENT_FORCE) return d.push_error(HD_INVALID_ENUM, 0);
  if (!d.in_frame) return d.push_error(HD_INVALID_OPERATION, 0);
  std::copy(in, in + 3, d.pending_force.begin());
}

const char* hdGetString(HDenum name) {
  if (name == HD_DEVICE_MODEL_TYPE) return "Touch";
  Device& d = device();
  std::lock_guard lock(d.mutex);
  d.push_error(HD_INVALID_ENUM, 0);
  return nullptr;
}

HDenum hdCheckCalibration() {
  Device& d = device();
  std::lock_guard lock(d.mutex);
  return d.calibration;
}

void hdUpdateCalibration(HDenum style) {
  Device& d = device();
  std::lock_guard lock(d.mutex);
  d.updated_calibration_style = static_cast<int>(style);
  if (d.calibration == HD_CALIBRATION_NEEDS_UPDATE) d.calibration = HD_CALIBRATION_OK;
}

// ---- Test controls ---------------------------------------------------------

// Back to a fresh, idle Touch: scheduler stopped, nothing scheduled.
void fake_hd_reset() {
  Device& d = device();
  d.stop();
  std::lock_guard lock(d.mutex);
  d.position_mm = {};
  d.velocity_mm_s = {};
  d.buttons = 0;
  d.max_force_n = 3.3;
  d.max_stiffness_n_per_mm = 0.4;
  d.max_damping_ns_per_mm = 0.004;
  d.usable_mm = {-80.0, -60.0, -35.0, 80.0, 60.0, 35.0};
  d.calibration_style = static_cast<int>(HD_CALIBRATION_INKWELL);
  d.calibration = HD_CALIBRATION_OK;
  d.fail_init = HD_SUCCESS;
  d.fail_start = false;
  d.inject = HD_SUCCESS;
  d.initialized = d.force_output = d.in_frame = false;
  d.init_name.clear();
  d.pending_force = d.last_force = {};
  d.error_count = 0;
  d.updated_calibration_style = -1;
  d.slots = {};
  d.stalled = false;
  d.frames = 0;
}

void fake_hd_set_state(const double position_mm[3], const double velocity_mm_s[3], int buttons) {
  Device& d = device();
  std::lock_guard lock(d.mutex);
  std::copy(position_mm, position_mm + 3, d.position_mm.begin());
  std::copy(velocity_mm_s, velocity_mm_s + 3, d.velocity_mm_s.begin());
  d.buttons = buttons;
}

void fake_hd_set_nominal(double max_force_n, double stiffness_n_per_mm, double damping_ns_per_mm,
                         const double usable_mm[6]) {
  Device& d = device();
  std::lock_guard lock(d.mutex);
  d.max_force_n = max_force_n;
  d.max_stiffness_n_per_mm = stiffness_n_per_mm;
  d.max_damping_ns_per_mm = damping_ns_per_mm;
  std::copy(usable_mm, usable_mm + 6, d.usable_mm.begin());
}

void fake_hd_last_force(double out[3]) {
  Device& d = device();
  std::lock_guard lock(d.mutex);
  std::copy(d.last_force.begin(), d.last_force.end(), out);
}

unsigned long fake_hd_frames() { return device().frames.load(); }

int fake_hd_initialized() {
  Device& d = device();
  std::lock_guard lock(d.mutex);
  return d.initialized ? 1 : 0;
}

int fake_hd_scheduler_running() { return device().running.load() ? 1 : 0; }

int fake_hd_scheduled_callbacks() {
  Device& d = device();
  std::lock_guard lock(d.mutex);
  return static_cast<int>(std::count_if(
      d.slots.begin(), d.slots.end(), [](const Device::Slot& s) { return s.callback != nullptr; }));
}

// Writes the name hdInitDevice was last given ("<default>" for NULL).
void fake_hd_init_name(char* out, unsigned long size) {
  Device& d = device();
  std::lock_guard lock(d.mutex);
  std::snprintf(out, size, "%s", d.init_name.c_str());
}

void fake_hd_fail_init(HDerror code, int internal) {
  Device& d = device();
  std::lock_guard lock(d.mutex);
  d.fail_init = code;
  d.fail_init_internal = internal;
}

void fake_hd_fail_start(int fail) {
  Device& d = device();
  std::lock_guard lock(d.mutex);
  d.fail_start = fail != 0;
}

void fake_hd_inject_error(HDerror code, int internal) {
  Device& d = device();
  std::lock_guard lock(d.mutex);
  d.inject = code;
  d.inject_internal = internal;
}

void fake_hd_stall_scheduler(int stall) { device().stalled = stall != 0; }

void fake_hd_set_calibration(HDenum status) {
  Device& d = device();
  std::lock_guard lock(d.mutex);
  d.calibration = status;
}

int fake_hd_updated_calibration_style() {
  Device& d = device();
  std::lock_guard lock(d.mutex);
  return d.updated_calibration_style;
}

}  // extern "C"
