#include "shotpaint/haptics/haptic_loop.h"

#include <pthread.h>
#include <sched.h>
#include <sys/prctl.h>
#include <time.h>

#include <cerrno>
#include <cmath>
#include <cstring>

namespace shotpaint::haptics {

std::int64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return std::int64_t(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

namespace {

std::int64_t now_ns() { return monotonic_ns(); }

void sleep_until_ns(std::int64_t deadline) {
  timespec ts{};
  ts.tv_sec = deadline / 1000000000;
  ts.tv_nsec = deadline % 1000000000;
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

bool positive(double x) { return x > 0.0 && std::isfinite(x); }

}  // namespace

struct HapticLoop::Thread {
  pthread_t handle{};
  bool joinable = false;
};

Vec3 safe_force(const Vec3& force_n, const DeviceCapabilities& caps, bool ready) {
  if (!ready || !caps.force_output || !force_n.allFinite() || !(caps.max_force_n > 0.0)) {
    return Vec3::Zero();
  }
  // Scaled first, so that a huge force keeps its direction instead of
  // overflowing to an infinite length.
  const double largest = force_n.cwiseAbs().maxCoeff();
  if (largest == 0.0) return Vec3::Zero();
  const Vec3 scaled = force_n / largest;
  const double magnitude = largest * scaled.norm();
  return magnitude > caps.max_force_n ? Vec3(scaled.normalized() * caps.max_force_n) : force_n;
}

namespace {
const LoopOptions& checked(const LoopOptions& o) {
  if (!positive(o.rate_hz) || !positive(o.watchdog_ms) || !(o.duration_s >= 0.0) ||
      !std::isfinite(o.duration_s)) {
    throw InvalidInputError(
        "haptic loop: the rate and the watchdog must be positive, the "
        "duration non-negative");
  }
  return o;
}
}  // namespace

HapticLoop::HapticLoop(HapticDevice& device, TickModel& model, const LoopOptions& options)
    : device_(device),
      model_(model),
      options_(checked(options)),
      timing_(options.timing_ticks > 0 ? options.timing_ticks
              : options.duration_s > 0.0
                  ? std::size_t(std::ceil(options.duration_s * options.rate_hz)) + 1000
                  : std::size_t(600.0 * options.rate_hz)),
      contacts_(std::make_unique<SpscRing<ContactEvent, kContactCapacity>>()),
      thread_(std::make_unique<Thread>()) {}

HapticLoop::~HapticLoop() {
  stop();
  if (thread_->joinable) wait();
}

void HapticLoop::start() {
  if (thread_->joinable) throw DeviceError("haptic loop: already started");
  stop_.store(false);
  running_.store(true, std::memory_order_release);
  const auto entry = [](void* self) -> void* {
    static_cast<HapticLoop*>(self)->run();
    return nullptr;
  };
  int error = EPERM;
  if (options_.realtime) {
    // Explicit scheduling, or the attribute's policy is silently ignored and
    // the thread inherits the caller's.
    pthread_attr_t attr;
    pthread_attr_init(&attr);
    pthread_attr_setinheritsched(&attr, PTHREAD_EXPLICIT_SCHED);
    pthread_attr_setschedpolicy(&attr, SCHED_FIFO);
    sched_param param{};
    param.sched_priority = options_.realtime_priority;
    pthread_attr_setschedparam(&attr, &param);
    error = pthread_create(&thread_->handle, &attr, entry, this);
    pthread_attr_destroy(&attr);
    if (error != 0) {
      report_.realtime_note = std::string("real-time priority (SCHED_FIFO ") +
                              std::to_string(options_.realtime_priority) +
                              ") refused: " + std::strerror(error) + "; running at normal priority";
    }
  } else {
    report_.realtime_note = "real-time priority not asked for";
  }
  if (error != 0) error = pthread_create(&thread_->handle, nullptr, entry, this);
  if (error != 0) {
    running_.store(false);
    throw DeviceError(std::string("haptic loop: cannot start its thread: ") + std::strerror(error));
  }
  thread_->joinable = true;
}

void HapticLoop::stop() { stop_.store(true, std::memory_order_release); }

LoopReport HapticLoop::wait() {
  if (thread_->joinable) {
    pthread_join(thread_->handle, nullptr);
    thread_->joinable = false;
    report_.ticks = timing_.ticks();
    report_.period_error_us = timing_.period_error();
    report_.step_compute_us = timing_.compute();
    report_.events_dropped = contacts_->dropped();
  }
  return report_;
}

void HapticLoop::run() {
  // Without real-time priority, at least ask the scheduler not to round
  // sleeps up by its default 50 us slack.
  int policy = SCHED_OTHER;
  sched_param param{};
  report_.realtime =
      pthread_getschedparam(pthread_self(), &policy, &param) == 0 && policy == SCHED_FIFO;
  if (!report_.realtime) prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);
  const DeviceCapabilities& caps = device_.capabilities();
  const auto period = std::int64_t(std::llround(1e9 / options_.rate_hz));
  const double dt = 1.0 / options_.rate_hz;
  const auto watchdog = std::int64_t(options_.watchdog_ms * 1e6);
  const std::uint64_t last_tick =
      options_.duration_s > 0.0
          ? std::uint64_t(std::llround(options_.duration_s * options_.rate_hz))
          : UINT64_MAX;
  const std::int64_t start = now_ns();
  std::int64_t deadline = start;
  Vec3 force = Vec3::Zero();
  ContactEvent event;
  std::string reason = "stopped";
  for (std::uint64_t tick = 0;; ++tick) {
    if (stop_.load(std::memory_order_acquire)) break;
    if (tick >= last_tick) {
      reason = "duration reached";
      break;
    }
    const std::int64_t woke = now_ns();
    const std::int64_t late = woke - deadline;
    if (late > watchdog) {
      reason = "the loop missed its deadlines for " + std::to_string(late / 1000) +
               " us (watchdog " + std::to_string(watchdog / 1000) + " us); forces set to zero";
      report_.faulted = true;
      break;
    }
    if (late > period) {
      // Behind by more than a tick: count the ticks lost and start again
      // from now rather than running them back to back.
      report_.missed_deadlines += std::size_t(late / period);
      deadline = woke;
    }
    DeviceState state;
    try {
      state = device_.exchange(force);
    } catch (const Error& e) {
      reason = std::string("the device stopped: ") + e.what();
      report_.faulted = true;
      force = Vec3::Zero();
      break;
    }
    event = ContactEvent{};
    event.tick = tick;
    event.t_s = double(woke - start) * 1e-9;
    event.clock_ns = woke;
    event.device_m = state.position_m;
    event.buttons = state.buttons;
    force = safe_force(model_.tick(state, dt, event), caps, state.ready);
    event.force_n = force;
    display_.write(event);
    contacts_->try_push(event);
    timing_.record(double(late) * 1e-3, double(now_ns() - woke) * 1e-3);
    deadline += period;
    sleep_until_ns(deadline);
  }
  report_.stop_reason = reason;
  // Whatever stopped the loop, the device's last command is no force.
  try {
    device_.exchange(Vec3::Zero());
  } catch (...) {
  }
  running_.store(false, std::memory_order_release);
}

}  // namespace shotpaint::haptics
