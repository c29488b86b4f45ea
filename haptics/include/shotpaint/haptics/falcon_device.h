// The Novint Falcon as a HapticDevice over any UsbTransport (libusb in the
// product, a mock or a recorded trace in tests). Opening sets up the FTDI
// chip, wakes the TMS320 boot loader and streams the user's firmware file
// (never bundled: its licence forbids it), checking every echoed byte.
// After that each exchange() is one 16-byte command and one reply.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>

#include "shotpaint/haptics/device.h"
#include "shotpaint/haptics/falcon_protocol.h"
#include "shotpaint/haptics/usb_ids.h"
#include "shotpaint/haptics/usb_transport.h"

namespace shotpaint::haptics {

// Firmware goes out in chunks of this many bytes, each echoed back.
inline constexpr std::size_t kFalconFirmwareChunkBytes = 62;

struct FalconOptions {
  // The user's own copy of the Novint firmware (e.g. novint.bin). Required.
  std::filesystem::path firmware_path;
  // Check that the file is a complete 8-bit TMS320 boot table (key AA 08,
  // header, blocks, a zero-size end block) before sending a byte of it.
  bool check_boot_table = true;
  // Boot loader wake-up: tries of the 0A 43 0D probe, and the read timeout
  // while waiting for its answer.
  int bootloader_attempts = 20;
  int probe_timeout_ms = 100;
  // Timeout of every set-up and firmware transfer.
  int io_timeout_ms = 1000;
  // After loading, exchanges (zero force) that may pass before the firmware
  // must have sent its first frame.
  int confirm_exchanges = 50;
  // exchange(): reads per tick while waiting for the reply, and the timeout
  // of the command's write and of each read.
  int reads_per_exchange = 4;
  int tick_timeout_ms = 1;
  // Consecutive exchanges without a valid reply frame before the device
  // counts as gone.
  int max_silent_exchanges = 100;
  // Nominal tick, for the velocity's finite difference.
  double tick_period_s = 0.001;
  // LEDs while homing and once homed.
  std::uint8_t homing_leds = kFalconLedRed;
  std::uint8_t ready_leds = kFalconLedGreen;
};

class FalconDevice : public HapticDevice {
 public:
  // Sets the device up and loads the firmware (see falcon_device.cpp for the
  // request sequence). Throws DeviceError saying which step failed: a
  // missing, unreadable or truncated firmware file (with the byte offset), an
  // echo mismatch (offset, sent and echoed byte), a silent boot loader, or a
  // transport failure. Precondition: transport is not null.
  FalconDevice(std::unique_ptr<UsbTransport> transport, FalconOptions options);
  ~FalconDevice() override;
  FalconDevice(const FalconDevice&) = delete;
  FalconDevice& operator=(const FalconDevice&) = delete;

  // "Novint Falcon", 8 N, 3000 N/m, 20 N s/m, 0.04 m, 4 buttons.
  const DeviceCapabilities& capabilities() const override { return capabilities_; }

  // Tick-safe (no allocation, no locks; I/O is one write and a few reads).
  // Non-finite forces become zero, larger ones are clamped to 8 N. Until all
  // three axes report homed (and while the encoders give no reachable
  // position) it sends zero force with the homing bit set and returns
  // ready = false with a zero position. Throws DeviceError("... stopped
  // answering ...") when the transport fails or max_silent_exchanges pass
  // without a reply, and DeviceError after close().
  DeviceState exchange(const Vec3& force_n) override;

  // Sends one zero-force frame (errors ignored) and closes the transport.
  void close() noexcept override;

  // Diagnostics: the newest decoded reply and the frame reader's counters.
  const FalconReply& last_reply() const { return reader_.latest(); }
  const FalconFrameReader& reader() const { return reader_; }

 private:
  void set_up_serial();
  void wake_boot_loader();
  void stream_firmware(std::span<const std::uint8_t> firmware);
  void set_normal_mode();
  void confirm_firmware();
  void control(std::uint8_t request, std::uint16_t value);
  std::size_t read_payload(int timeout_ms);
  bool send_and_receive(const FalconCommand& command);
  [[noreturn]] void stopped_answering(const char* why);

  std::unique_ptr<UsbTransport> transport_;
  FalconOptions options_;
  DeviceCapabilities capabilities_;
  FalconFrameReader reader_;
  std::array<std::uint8_t, 4 * kFtdiPacketBytes> raw_{};
  std::array<std::uint8_t, 4 * kFtdiPacketBytes> payload_{};
  std::size_t last_raw_size_ = 0;  // bytes of the last read, status included
  DeviceState state_;
  Vec3 last_position_m_ = Vec3::Zero();  // last valid forward-kinematics result
  bool have_position_ = false;
  int ticks_since_position_ = 0;
  int silent_exchanges_ = 0;
  bool closed_ = false;
};

}  // namespace shotpaint::haptics
