#include "shotpaint/haptics/openhaptics_device.h"

#include <dlfcn.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>

#include "hd_abi.h"

namespace shotpaint::haptics {
namespace {

using namespace hd;  // the HD API's names, as its C headers spell them

constexpr int kButtons = 2;

std::int64_t now_ns() {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

std::string hex(unsigned value) {
  char text[16];
  std::snprintf(text, sizeof text, "0x%04X", value);
  return text;
}

std::string number(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", x);
  return text;
}

void require_positive(const char* what, double value) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    throw InvalidInputError(std::string("OpenHapticsOptions::") + what +
                            " must be positive and finite, got " + number(value));
  }
}

// `force` made safe to send: zero if not finite, else at most `max_n` long.
void safe_copy(const double* force, double max_n, double* out) {
  const double x = force[0], y = force[1], z = force[2];
  const double norm = std::sqrt(x * x + y * y + z * z);
  if (!std::isfinite(norm) || !(max_n > 0.0)) {
    out[0] = out[1] = out[2] = 0.0;
    return;
  }
  const double scale = norm > max_n ? max_n / norm : 1.0;
  out[0] = x * scale;
  out[1] = y * scale;
  out[2] = z * scale;
}

}  // namespace

struct OpenHapticsDevice::Runtime {
  HHD (*hdInitDevice)(HDstring) = nullptr;
  void (*hdDisableDevice)(HHD) = nullptr;
  void (*hdMakeCurrentDevice)(HHD) = nullptr;
  HDErrorInfo (*hdGetError)() = nullptr;
  HDstring (*hdGetErrorString)(HDerror) = nullptr;
  void (*hdEnable)(HDenum) = nullptr;
  void (*hdStartScheduler)() = nullptr;
  void (*hdStopScheduler)() = nullptr;
  HDSchedulerHandle (*hdScheduleAsynchronous)(HDSchedulerCallback, void*, HDushort) = nullptr;
  void (*hdUnschedule)(HDSchedulerHandle) = nullptr;
  void (*hdBeginFrame)(HHD) = nullptr;
  void (*hdEndFrame)(HHD) = nullptr;
  void (*hdGetDoublev)(HDenum, HDdouble*) = nullptr;
  void (*hdGetIntegerv)(HDenum, HDint*) = nullptr;
  void (*hdSetDoublev)(HDenum, const HDdouble*) = nullptr;
  HDstring (*hdGetString)(HDenum) = nullptr;
  HDenum (*hdCheckCalibration)() = nullptr;
  void (*hdUpdateCalibration)(HDenum) = nullptr;

  template <class F>
  static void bind_one(void* library, const std::string& path, const char* name, F& slot) {
    void* symbol = ::dlsym(library, name);
    if (symbol == nullptr) {
      throw DeviceError("the OpenHaptics runtime \"" + path + "\" lacks the entry point " + name +
                        ": it is not libHD.so, or a version without the HD API");
    }
    slot = reinterpret_cast<F>(symbol);
  }

  void bind(void* library, const std::string& path) {
    bind_one(library, path, "hdInitDevice", hdInitDevice);
    bind_one(library, path, "hdDisableDevice", hdDisableDevice);
    bind_one(library, path, "hdMakeCurrentDevice", hdMakeCurrentDevice);
    bind_one(library, path, "hdGetError", hdGetError);
    bind_one(library, path, "hdGetErrorString", hdGetErrorString);
    bind_one(library, path, "hdEnable", hdEnable);
    bind_one(library, path, "hdStartScheduler", hdStartScheduler);
    bind_one(library, path, "hdStopScheduler", hdStopScheduler);
    bind_one(library, path, "hdScheduleAsynchronous", hdScheduleAsynchronous);
    bind_one(library, path, "hdUnschedule", hdUnschedule);
    bind_one(library, path, "hdBeginFrame", hdBeginFrame);
    bind_one(library, path, "hdEndFrame", hdEndFrame);
    bind_one(library, path, "hdGetDoublev", hdGetDoublev);
    bind_one(library, path, "hdGetIntegerv", hdGetIntegerv);
    bind_one(library, path, "hdSetDoublev", hdSetDoublev);
    bind_one(library, path, "hdGetString", hdGetString);
    bind_one(library, path, "hdCheckCalibration", hdCheckCalibration);
    bind_one(library, path, "hdUpdateCalibration", hdUpdateCalibration);
  }

  // The runtime's own words for `e`, with its codes.
  std::string describe(const HDErrorInfo& e) const {
    const char* text = hdGetErrorString(e.errorCode);
    return std::string("\"") + (text != nullptr ? text : "no description") + "\" (HD error " +
           hex(e.errorCode) + ", internal " + std::to_string(e.internalErrorCode) + ")";
  }

  // Clears errors left from earlier calls; the stack is finite, so is this.
  void drain_errors() const {
    for (int i = 0; i < 64 && hdGetError().errorCode != HD_SUCCESS; ++i) {
    }
  }
};

OpenHapticsDevice::OpenHapticsDevice(const OpenHapticsOptions& options) : options_(options) {
  require_positive("tick_period_s", options_.tick_period_s);
  require_positive("stall_timeout_ms", options_.stall_timeout_ms);
  require_positive("force_hold_ms", options_.force_hold_ms);
  require_positive("startup_timeout_ms", options_.startup_timeout_ms);
  stall_timeout_ns_ = static_cast<std::int64_t>(options_.stall_timeout_ms * 1e6);
  force_hold_ns_ = static_cast<std::int64_t>(options_.force_hold_ms * 1e6);
  calibration_.store(static_cast<int>(OpenHapticsCalibration::kUpdating));
  const std::string& path = options_.library_path;
  const std::string device = options_.device_name.empty() ? std::string("the default device")
                                                          : "\"" + options_.device_name + "\"";
  try {
    ::dlerror();
    library_ = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (library_ == nullptr) {
      const char* why = ::dlerror();
      throw DeviceError("OpenHaptics runtime not found: cannot load \"" + path + "\" (" +
                        (why != nullptr ? why : "no reason given") +
                        "); install the OpenHaptics runtime or give the path of its libHD.so");
    }
    auto runtime = std::make_unique<Runtime>();
    runtime->bind(library_, path);
    hd_ = std::move(runtime);  // only a fully bound runtime is ever called
    Runtime& hd = *hd_;
    hd.drain_errors();

    handle_ =
        hd.hdInitDevice(options_.device_name.empty() ? nullptr : options_.device_name.c_str());
    HDErrorInfo e = hd.hdGetError();
    if (e.errorCode != HD_SUCCESS || handle_ == HD_INVALID_HANDLE) {
      throw DeviceError(
          "OpenHaptics could not open " + device + ": hdInitDevice failed with " +
          (e.errorCode != HD_SUCCESS ? hd.describe(e) : std::string("no error given")));
    }
    hd.hdMakeCurrentDevice(handle_);

    double max_force = 0.0, stiffness = 0.0, damping = 0.0, box[6] = {0, 0, 0, 0, 0, 0};
    int style = 0;
    hd.hdGetDoublev(HD_NOMINAL_MAX_FORCE, &max_force);
    hd.hdGetDoublev(HD_NOMINAL_MAX_STIFFNESS, &stiffness);
    hd.hdGetDoublev(HD_NOMINAL_MAX_DAMPING, &damping);
    hd.hdGetDoublev(HD_USABLE_WORKSPACE_DIMENSIONS, box);
    hd.hdGetIntegerv(HD_CALIBRATION_STYLE, &style);
    const char* model = hd.hdGetString(HD_DEVICE_MODEL_TYPE);
    if ((e = hd.hdGetError()).errorCode != HD_SUCCESS) {
      throw DeviceError("OpenHaptics could not read the limits of " + device + ": " +
                        hd.describe(e));
    }
    capabilities_.name =
        std::string(model != nullptr && *model != '\0' ? model : "OpenHaptics device") +
        " (OpenHaptics)";
    double smallest_side_mm = INFINITY;
    for (int k = 0; k < 3; ++k) {
      workspace_centre_mm_[k] = 0.5 * (box[k] + box[k + 3]);
      smallest_side_mm = std::min(smallest_side_mm, box[k + 3] - box[k]);
    }
    if (!(max_force > 0.0) || !std::isfinite(max_force) || !(stiffness >= 0.0) ||
        !std::isfinite(stiffness) || !(damping >= 0.0) || !std::isfinite(damping) ||
        !(smallest_side_mm > 0.0) || !std::isfinite(smallest_side_mm) ||
        !std::isfinite(workspace_centre_mm_[0] + workspace_centre_mm_[1] +
                       workspace_centre_mm_[2])) {
      throw DeviceError("OpenHaptics device " + capabilities_.name +
                        " reports unusable limits: max force " + number(max_force) +
                        " N, stiffness " + number(stiffness) + " N/mm, damping " + number(damping) +
                        " N s/mm, smallest workspace side " + number(smallest_side_mm) + " mm");
    }
    capabilities_.force_output = true;
    capabilities_.max_force_n = max_force;
    capabilities_.max_stiffness_n_per_m = 1000.0 * stiffness;
    capabilities_.max_damping_ns_per_m = 1000.0 * damping;
    capabilities_.workspace_radius_m = 0.5e-3 * smallest_side_mm;
    capabilities_.buttons = kButtons;
    // Only styles the runtime completes by itself are updated automatically:
    // an encoder reset needs the arm held in its reset pose, which only the
    // user can do (they are told through calibration()).
    const auto s = static_cast<HDenum>(style);
    calibration_style_ = (s & HD_CALIBRATION_AUTO) != 0      ? HD_CALIBRATION_AUTO
                         : (s & HD_CALIBRATION_INKWELL) != 0 ? HD_CALIBRATION_INKWELL
                                                             : 0;

    hd.hdEnable(HD_FORCE_OUTPUT);
    hd.hdEnable(HD_MAX_FORCE_CLAMPING);  // the runtime's own clamp, behind ours
    callback_ = hd.hdScheduleAsynchronous(&OpenHapticsDevice::servo_callback, this,
                                          HD_MAX_SCHEDULER_PRIORITY);
    if ((e = hd.hdGetError()).errorCode != HD_SUCCESS) {
      throw DeviceError("OpenHaptics could not schedule the servo callback for " + device + ": " +
                        hd.describe(e));
    }
    scheduled_ = true;
    hd.hdStartScheduler();
    scheduler_started_ = true;  // even on error: stopping a stopped scheduler is harmless
    if ((e = hd.hdGetError()).errorCode != HD_SUCCESS) {
      throw DeviceError("the OpenHaptics scheduler would not start: " + hd.describe(e));
    }
    const std::int64_t deadline =
        now_ns() + static_cast<std::int64_t>(options_.startup_timeout_ms * 1e6);
    while (frames_.load(std::memory_order_acquire) == 0) {
      if (now_ns() > deadline) {
        throw DeviceError(
            "the OpenHaptics scheduler started but its servo thread did not call back within " +
            number(options_.startup_timeout_ms) + " ms");
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    if (const std::uint32_t code = error_code_.load(std::memory_order_acquire); code != 0) {
      throw DeviceError("OpenHaptics: the first servo frame of " + device + " failed with " +
                        hd.describe(HDErrorInfo{code, error_internal_.load(), handle_}));
    }
  } catch (...) {
    release();
    throw;
  }
}

OpenHapticsDevice::~OpenHapticsDevice() { close(); }

unsigned int OpenHapticsDevice::servo_callback(void* self) {
  return static_cast<OpenHapticsDevice*>(self)->servo_frame();
}

// Runs on the runtime's servo thread, once per servo tick.
unsigned int OpenHapticsDevice::servo_frame() {
  const Runtime& hd = *hd_;
  ServoSample sample;
  int buttons = 0;
  double force[3] = {0.0, 0.0, 0.0};
  const std::int64_t now = now_ns();
  const bool calibrated =
      calibration_.load(std::memory_order_relaxed) == static_cast<int>(OpenHapticsCalibration::kOk);
  hd.hdBeginFrame(handle_);
  hd.hdGetDoublev(HD_CURRENT_POSITION, sample.position_mm);
  hd.hdGetDoublev(HD_CURRENT_VELOCITY, sample.velocity_mm_s);
  hd.hdGetIntegerv(HD_CURRENT_BUTTONS, &buttons);
  const ForceCommand& command = forces_.read();
  // Zero unless everything is well and exchange() spoke recently: a loop
  // that stalls must not leave the stylus pushing.
  if (calibrated && !zero_force_.load() && error_code_.load(std::memory_order_relaxed) == 0 &&
      command.clock_ns != 0 && now - command.clock_ns <= force_hold_ns_) {
    safe_copy(command.force_n, capabilities_.max_force_n, force);
  }
  hd.hdSetDoublev(HD_CURRENT_FORCE, force);
  hd.hdEndFrame(handle_);
  const HDErrorInfo e = hd.hdGetError();
  if (e.errorCode != HD_SUCCESS) {
    std::uint32_t none = 0;
    error_internal_.store(e.internalErrorCode, std::memory_order_relaxed);
    error_code_.compare_exchange_strong(none, e.errorCode, std::memory_order_release);
  }
  if (!calibrated) {
    const HDenum status = hd.hdCheckCalibration();
    OpenHapticsCalibration next = OpenHapticsCalibration::kNeedsManualInput;
    if (status == HD_CALIBRATION_OK) {
      next = OpenHapticsCalibration::kOk;
    } else if (status == HD_CALIBRATION_NEEDS_UPDATE && calibration_style_ != 0) {
      hd.hdUpdateCalibration(calibration_style_);
      next = OpenHapticsCalibration::kUpdating;
    }
    calibration_.store(static_cast<int>(next), std::memory_order_relaxed);
    sample.calibrated = next == OpenHapticsCalibration::kOk;
  } else {
    sample.calibrated = true;
  }
  sample.buttons = static_cast<std::uint32_t>(buttons);
  sample.clock_ns = now;
  samples_.write(sample);
  frames_.fetch_add(1, std::memory_order_release);
  return HD_CALLBACK_CONTINUE;
}

DeviceState OpenHapticsDevice::exchange(const Vec3& force_n) {
  if (closed_) throw DeviceError("the OpenHaptics device " + capabilities_.name + " is closed");
  if (!failure_.empty()) throw DeviceError(failure_);
  if (const std::uint32_t code = error_code_.load(std::memory_order_acquire); code != 0) {
    zero_force_.store(true);
    failure_ =
        "the OpenHaptics device " + capabilities_.name + " stopped: a servo frame failed with " +
        hd_->describe(HDErrorInfo{code, error_internal_.load(std::memory_order_relaxed), handle_});
    throw DeviceError(failure_);
  }
  const std::int64_t now = now_ns();
  ForceCommand command;
  const double wanted[3] = {force_n.x(), force_n.y(), force_n.z()};
  safe_copy(wanted, capabilities_.max_force_n, command.force_n);
  command.clock_ns = now;
  forces_.write(command);

  const ServoSample& sample = samples_.read();
  if (now - sample.clock_ns > stall_timeout_ns_) {
    zero_force_.store(true);
    failure_ = "the OpenHaptics device " + capabilities_.name +
               " stopped answering: no servo frame for " +
               number(1e-6 * static_cast<double>(now - sample.clock_ns)) + " ms";
    throw DeviceError(failure_);
  }
  DeviceState state;
  for (int k = 0; k < 3; ++k) {
    state.position_m[k] = 1e-3 * (sample.position_mm[k] - workspace_centre_mm_[k]);
    state.velocity_m_s[k] = 1e-3 * sample.velocity_mm_s[k];
  }
  state.buttons = sample.buttons;
  state.ready = sample.calibrated;
  return state;
}

void OpenHapticsDevice::close() noexcept {
  if (closed_) return;
  closed_ = true;
  release();
}

void OpenHapticsDevice::release() noexcept {
  zero_force_.store(true);
  if (hd_ != nullptr && scheduled_ && scheduler_started_) {
    // Let a zero-force frame go out; bounded, as the servo thread may be gone.
    const std::uint64_t seen = frames_.load(std::memory_order_acquire);
    const std::int64_t deadline = now_ns() + 100'000'000;
    while (frames_.load(std::memory_order_acquire) < seen + 2 && now_ns() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
  if (hd_ != nullptr) {
    // The vendor's order: stop the servo thread, then unschedule, then disable.
    if (scheduler_started_) hd_->hdStopScheduler();
    if (scheduled_) hd_->hdUnschedule(callback_);
    if (handle_ != HD_INVALID_HANDLE) hd_->hdDisableDevice(handle_);
    hd_->drain_errors();
  }
  scheduler_started_ = false;
  scheduled_ = false;
  handle_ = HD_INVALID_HANDLE;
  hd_.reset();
  if (library_ != nullptr) ::dlclose(library_);
  library_ = nullptr;
}

OpenHapticsCalibration OpenHapticsDevice::calibration() const {
  return static_cast<OpenHapticsCalibration>(calibration_.load(std::memory_order_relaxed));
}

std::uint64_t OpenHapticsDevice::servo_frames() const {
  return frames_.load(std::memory_order_acquire);
}

bool openhaptics_runtime_present(const std::string& library) {
  void* handle = ::dlopen(library.c_str(), RTLD_LAZY | RTLD_LOCAL);
  if (handle == nullptr) return false;
  const bool has_hd = ::dlsym(handle, "hdInitDevice") != nullptr;
  ::dlclose(handle);
  return has_hd;
}

}  // namespace shotpaint::haptics
