// A scripted UsbTransport for device tests. It records every control
// request and write, and answers reads from a queue of IN transfers that a
// test fills directly, from a write handler (a small device emulator), by
// echoing writes (firmware upload), or from a recorded packet trace. It can
// fail a control request, or unplug after a number of calls.
#pragma once

#include <algorithm>
#include <array>
#include <cctype>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <ostream>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "shotpaint/haptics/device.h"
#include "shotpaint/haptics/usb_transport.h"

namespace shotpaint::haptics::test {

struct ControlRequest {
  std::uint8_t request_type = 0;
  std::uint8_t request = 0;
  std::uint16_t value = 0;
  std::uint16_t index = 0;
  bool operator==(const ControlRequest&) const = default;
};

inline std::ostream& operator<<(std::ostream& out, const ControlRequest& r) {
  return out << "{type " << int(r.request_type) << ", request " << int(r.request) << ", value "
             << r.value << ", index " << r.index << "}";
}

// The two modem-status bytes an idle FTDI chip puts before each IN packet.
inline constexpr std::array<std::uint8_t, 2> kFtdiIdleStatus = {0x31, 0x60};

// Payload as an FTDI chip delivers it: 62-byte pieces, each behind the two
// status bytes (a 64-byte packet). An empty payload gives status alone.
inline std::vector<std::uint8_t> ftdi_wrap(std::span<const std::uint8_t> payload,
                                           std::array<std::uint8_t, 2> status = kFtdiIdleStatus) {
  std::vector<std::uint8_t> raw;
  std::size_t i = 0;
  do {
    raw.push_back(status[0]);
    raw.push_back(status[1]);
    for (std::size_t k = 0; k < 62 && i < payload.size(); ++k) raw.push_back(payload[i++]);
  } while (i < payload.size());
  return raw;
}

// A recorded exchange: transfers in the order they happened.
struct TraceRecord {
  bool in = true;  // IN (device to host, raw, status bytes included) or OUT
  std::vector<std::uint8_t> bytes;
};
using PacketTrace = std::vector<TraceRecord>;

// Text form of a trace: one transfer a line, "in" or "out" then hex bytes;
// '#' starts a comment, blank lines are ignored. Throws std::invalid_argument
// naming the line for anything else.
inline PacketTrace parse_trace(std::string_view text) {
  PacketTrace trace;
  std::size_t line_no = 0;
  while (!text.empty()) {
    const std::size_t eol = text.find('\n');
    std::string_view line = text.substr(0, eol);
    text = eol == std::string_view::npos ? std::string_view() : text.substr(eol + 1);
    ++line_no;
    if (const std::size_t hash = line.find('#'); hash != std::string_view::npos) {
      line = line.substr(0, hash);
    }
    std::vector<std::string> words;
    std::string word;
    for (char ch : line) {
      if (std::isspace(static_cast<unsigned char>(ch))) {
        if (!word.empty()) words.push_back(std::move(word)), word.clear();
      } else {
        word += ch;
      }
    }
    if (!word.empty()) words.push_back(std::move(word));
    if (words.empty()) continue;
    const auto bad = [&](const std::string& why) {
      return std::invalid_argument("trace line " + std::to_string(line_no) + ": " + why);
    };
    TraceRecord record;
    if (words[0] == "in") {
      record.in = true;
    } else if (words[0] == "out") {
      record.in = false;
    } else {
      throw bad("expected 'in' or 'out', found '" + words[0] + "'");
    }
    for (std::size_t k = 1; k < words.size(); ++k) {
      const std::string& hex = words[k];
      if (hex.size() != 2 || !std::isxdigit(static_cast<unsigned char>(hex[0])) ||
          !std::isxdigit(static_cast<unsigned char>(hex[1]))) {
        throw bad("'" + hex + "' is not a hex byte");
      }
      record.bytes.push_back(static_cast<std::uint8_t>(std::stoi(hex, nullptr, 16)));
    }
    trace.push_back(std::move(record));
  }
  return trace;
}

inline std::string format_trace(const PacketTrace& trace) {
  static const char* digits = "0123456789abcdef";
  std::string text;
  for (const TraceRecord& record : trace) {
    text += record.in ? "in" : "out";
    for (std::uint8_t b : record.bytes) {
      text += ' ';
      text += digits[b >> 4];
      text += digits[b & 0xF];
    }
    text += '\n';
  }
  return text;
}

enum class UnplugMode {
  kThrow,   // every call throws DeviceError, as libusb reports LIBUSB_ERROR_NO_DEVICE
  kSilent,  // writes vanish and reads time out with nothing
};

class MockTransport : public UsbTransport {
 public:
  using WriteHandler =
      std::function<void(std::span<const std::uint8_t> bytes, MockTransport& mock)>;

  // ---- script ----
  // One IN transfer, raw (status bytes included); a read returns one queued
  // transfer, or its first part when the caller's buffer is smaller.
  void queue_in(std::vector<std::uint8_t> raw) { in_.push_back(std::move(raw)); }
  // Payload as one transfer of FTDI packets.
  void queue_payload(std::span<const std::uint8_t> payload) { queue_in(ftdi_wrap(payload)); }
  // Called after each write is recorded (unless unplugged); may queue replies.
  void on_write(WriteHandler handler) { on_write_ = std::move(handler); }
  // Queue every write back as payload, after the write handler.
  void echo_writes(bool on) { echo_ = on; }
  // Queue the trace's IN transfers in order; its OUT transfers become
  // expected_writes() for the test to compare.
  void replay(const PacketTrace& trace) {
    for (const TraceRecord& record : trace) {
      if (record.in) {
        queue_in(record.bytes);
      } else {
        expected_writes_.push_back(record.bytes);
      }
    }
  }
  // After `calls` more calls (control_out, write, read) the device is gone.
  void unplug_after(std::size_t calls, UnplugMode mode = UnplugMode::kThrow) {
    unplug_at_ = calls_ + calls;
    unplug_mode_ = mode;
  }
  // The control request with this 0-based number throws DeviceError.
  void fail_control_at(std::size_t index) { fail_control_at_ = index; }
  // What a read returns when nothing is queued: by default nothing (a
  // timeout); ftdi_wrap({}) makes it status-only, as a live FTDI chip does.
  void set_idle_read(std::vector<std::uint8_t> raw) { idle_read_ = std::move(raw); }

  // ---- records ----
  const std::vector<ControlRequest>& controls() const { return controls_; }
  const std::vector<std::vector<std::uint8_t>>& writes() const { return writes_; }
  std::vector<std::uint8_t> written_bytes() const {
    std::vector<std::uint8_t> all;
    for (const auto& w : writes_) all.insert(all.end(), w.begin(), w.end());
    return all;
  }
  const std::vector<std::vector<std::uint8_t>>& expected_writes() const { return expected_writes_; }
  std::size_t reads() const { return reads_; }
  std::size_t calls() const { return calls_; }
  std::size_t pending_in() const { return in_.size(); }
  int close_count() const { return close_count_; }
  bool used_after_close() const { return used_after_close_; }
  bool unplugged() const { return calls_ >= unplug_at_; }

  // ---- UsbTransport ----
  void control_out(std::uint8_t request_type, std::uint8_t request, std::uint16_t value,
                   std::uint16_t index) override {
    const bool gone = begin_call();
    if (gone && unplug_mode_ == UnplugMode::kThrow) throw DeviceError("mock: device unplugged");
    const std::size_t number = controls_.size();
    controls_.push_back({request_type, request, value, index});
    if (number == fail_control_at_) throw DeviceError("mock: control request refused");
  }

  void write(std::span<const std::uint8_t> bytes, int /*timeout_ms*/) override {
    const bool gone = begin_call();
    if (gone && unplug_mode_ == UnplugMode::kThrow) throw DeviceError("mock: device unplugged");
    writes_.emplace_back(bytes.begin(), bytes.end());
    if (gone) return;
    if (on_write_) on_write_(bytes, *this);
    if (echo_) queue_payload(bytes);
  }

  std::size_t read(std::span<std::uint8_t> buffer, int /*timeout_ms*/) override {
    const bool gone = begin_call();
    ++reads_;
    if (gone) {
      if (unplug_mode_ == UnplugMode::kThrow) throw DeviceError("mock: device unplugged");
      return 0;
    }
    if (in_.empty()) {
      const std::size_t n = std::min(buffer.size(), idle_read_.size());
      std::copy_n(idle_read_.begin(), n, buffer.begin());
      return n;
    }
    std::vector<std::uint8_t>& front = in_.front();
    const std::size_t n = std::min(buffer.size(), front.size());
    std::copy_n(front.begin(), n, buffer.begin());
    if (n == front.size()) {
      in_.pop_front();
    } else {
      front.erase(front.begin(), front.begin() + static_cast<std::ptrdiff_t>(n));
    }
    return n;
  }

  void close() noexcept override { ++close_count_; }

  // A transport that forwards to this mock, for handing to a device that
  // takes ownership while the test keeps reading the records (also after the
  // device, and the handle with it, was destroyed).
  std::unique_ptr<UsbTransport> handle();

 private:
  // Counts the call; true when the device is unplugged for it.
  bool begin_call() {
    if (close_count_ > 0) used_after_close_ = true;
    return calls_++ >= unplug_at_;
  }

  std::deque<std::vector<std::uint8_t>> in_;
  std::vector<std::uint8_t> idle_read_;
  WriteHandler on_write_;
  bool echo_ = false;
  std::vector<ControlRequest> controls_;
  std::vector<std::vector<std::uint8_t>> writes_;
  std::vector<std::vector<std::uint8_t>> expected_writes_;
  std::size_t reads_ = 0;
  std::size_t calls_ = 0;
  std::size_t unplug_at_ = static_cast<std::size_t>(-1);
  UnplugMode unplug_mode_ = UnplugMode::kThrow;
  std::size_t fail_control_at_ = static_cast<std::size_t>(-1);
  int close_count_ = 0;
  bool used_after_close_ = false;
};

namespace detail {
class MockHandle : public UsbTransport {
 public:
  explicit MockHandle(MockTransport& mock) : mock_(mock) {}
  void control_out(std::uint8_t request_type, std::uint8_t request, std::uint16_t value,
                   std::uint16_t index) override {
    mock_.control_out(request_type, request, value, index);
  }
  void write(std::span<const std::uint8_t> bytes, int timeout_ms) override {
    mock_.write(bytes, timeout_ms);
  }
  std::size_t read(std::span<std::uint8_t> buffer, int timeout_ms) override {
    return mock_.read(buffer, timeout_ms);
  }
  void close() noexcept override { mock_.close(); }

 private:
  MockTransport& mock_;
};
}  // namespace detail

inline std::unique_ptr<UsbTransport> MockTransport::handle() {
  return std::make_unique<detail::MockHandle>(*this);
}

}  // namespace shotpaint::haptics::test
