// The 1 kHz force loop on its own thread: each tick one device exchange, one
// force computation, and a hand-off of the result to the display (the latest
// state, lock-free) and to the paint loop (every tick's contact, through a
// lock-free queue). Ticks sleep to absolute deadlines; real-time priority is
// asked for and the outcome reported. Safety: forces are finite and clamped
// to the device's maximum, zero until the device is ready, and zero when the
// loop stops for any reason (asked, device lost, deadlines missed too long).
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>

#include "shotpaint/haptics/device.h"
#include "shotpaint/haptics/loop_timing.h"
#include "shotpaint/haptics/spsc_ring.h"
#include "shotpaint/haptics/triple_buffer.h"

namespace shotpaint::haptics {

// One tick's outcome, for the display and the paint loop.
struct ContactEvent {
  std::uint64_t tick = 0;
  double t_s = 0.0;                  // since the loop started
  std::int64_t clock_ns = 0;         // CLOCK_MONOTONIC when the tick woke (for latencies)
  Vec3 device_m = Vec3::Zero();      // device frame
  Vec3 force_n = Vec3::Zero();       // sent, device frame, after clamping
  Vec3 tool = Vec3::Zero();          // model frame: the proxy, on the surface when in contact
  Vec3 device_model = Vec3::Zero();  // the device point in the model frame
  Vec3 normal = Vec3::Zero();        // contact normal used (model frame), zero out of contact
  std::uint32_t triangle = 0xFFFFFFFFu;
  std::uint32_t buttons = 0;
  bool contact = false;
};

// What the loop computes each tick from the device's state.
class TickModel {
 public:
  virtual ~TickModel() = default;
  // Tick-safe (no allocation, locks or I/O). Returns the force to send
  // (device frame, newtons; the loop clamps it) and fills the model-frame
  // fields of `event`.
  virtual Vec3 tick(const DeviceState& state, double dt_s, ContactEvent& event) = 0;
};

struct LoopOptions {
  double rate_hz = 1000.0;
  bool realtime = true;          // ask for SCHED_FIFO (needs CAP_SYS_NICE or an rtprio limit)
  int realtime_priority = 80;    // not 99: leave room above for the kernel's own threads
  double watchdog_ms = 5.0;      // a tick later than this past its deadline stops the loop
  double duration_s = 0.0;       // 0: until stop()
  std::size_t timing_ticks = 0;  // ticks whose timings are kept; 0: duration, else 10 min
};

struct LoopReport {
  std::size_t ticks = 0;
  std::size_t missed_deadlines = 0;  // ticks that woke more than a period late
  std::size_t events_dropped = 0;    // contact events the paint loop had no room for
  Percentiles period_error_us;       // how late each tick woke
  Percentiles step_compute_us;       // exchange + force computation
  bool realtime = false;
  std::string realtime_note;  // why not, when not
  std::string stop_reason;    // "duration reached", "stopped", or the fault
  bool faulted = false;       // device lost or watchdog: the user must be told
};

class HapticLoop {
 public:
  static constexpr std::size_t kContactCapacity = 8192;  // 8 s of ticks at 1 kHz

  // The device and model must outlive the loop. Throws InvalidInputError
  // for a rate, watchdog or duration that is not positive and finite.
  HapticLoop(HapticDevice& device, TickModel& model, const LoopOptions& options = {});
  ~HapticLoop();  // stops and joins
  HapticLoop(const HapticLoop&) = delete;
  HapticLoop& operator=(const HapticLoop&) = delete;

  // Starts the thread; throws DeviceError if it cannot be started, or when
  // called twice.
  void start();
  void stop();  // asks the loop to stop; returns at once
  bool running() const { return running_.load(std::memory_order_acquire); }
  // Waits for the thread to end and returns what it measured.
  LoopReport wait();

  TripleBuffer<ContactEvent>& display() { return display_; }
  SpscRing<ContactEvent, kContactCapacity>& contacts() { return *contacts_; }

 private:
  struct Thread;
  void run();

  HapticDevice& device_;
  TickModel& model_;
  LoopOptions options_;
  LoopTiming timing_;
  LoopReport report_;
  TripleBuffer<ContactEvent> display_;
  std::unique_ptr<SpscRing<ContactEvent, kContactCapacity>> contacts_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> running_{false};
  std::unique_ptr<Thread> thread_;
};

// CLOCK_MONOTONIC in nanoseconds, the loop's clock.
std::int64_t monotonic_ns();

// The force a device may be sent: zero if not finite, if the device is not
// ready or renders no force, else clamped to its maximum magnitude.
Vec3 safe_force(const Vec3& force_n, const DeviceCapabilities& caps, bool ready);

}  // namespace shotpaint::haptics
