#include "shotpaint/haptics/falcon_device.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <fstream>
#include <iterator>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

// Opening follows the sequence that libnifalcon found to work with the
// Falcon's FTDI chip and the TMS320 serial boot loader behind it:
//
//   FTDI vendor requests (type 0x40, index 0)      request  value
//     reset the chip                                 0x00   0x0000
//     purge RX, purge TX                             0x00   0x0001, 0x0002
//     latency timer 16 ms (shorter fails the probe)  0x09   0x0010
//     9600 baud                                      0x03   0x4138
//     8 data bits, no parity, 1 stop bit             0x04   0x0008
//     no flow control                                0x02   0x0000
//     RTS low, DTR low, DTR high (resets the MCU)    0x01   0x0200, 0x0100, 0x0101
//   probe: send 0A 43 0D, expect 0A 44 2C 0D (some hosts see a leading 00)
//     DTR low                                        0x01   0x0100
//     140 kbaud (3 MHz / 0x15)                       0x03   0x0015
//   autobaud: send 'A' (0x41), expect 'A' back
//   firmware: 62-byte chunks, every byte echoed by the boot loader
//   normal mode:
//     latency timer 1 ms                             0x09   0x0001
//     ~1.5 Mbaud (3 MHz / 2)                         0x03   0x0002
//     purge RX, purge TX                             0x00   0x0001, 0x0002
//
// Every IN packet starts with two FTDI modem-status bytes, stripped here.

namespace shotpaint::haptics {
namespace {

constexpr std::uint8_t kVendorOut = 0x40;
constexpr std::uint8_t kSioReset = 0x00;
constexpr std::uint8_t kSioModemCtrl = 0x01;
constexpr std::uint8_t kSioFlowCtrl = 0x02;
constexpr std::uint8_t kSioBaudRate = 0x03;
constexpr std::uint8_t kSioData = 0x04;
constexpr std::uint8_t kSioLatency = 0x09;

constexpr std::uint16_t kResetSio = 0x0000;
constexpr std::uint16_t kPurgeRx = 0x0001;
constexpr std::uint16_t kPurgeTx = 0x0002;
constexpr std::uint16_t kBaud9600 = 0x4138;
constexpr std::uint16_t kBaud140k = 0x0015;
constexpr std::uint16_t kBaud1M5 = 0x0002;
constexpr std::uint16_t kData8N1 = 0x0008;
constexpr std::uint16_t kRtsLow = 0x0200;
constexpr std::uint16_t kDtrLow = 0x0100;
constexpr std::uint16_t kDtrHigh = 0x0101;

constexpr std::uint8_t kProbe[] = {0x0A, 0x43, 0x0D};
constexpr std::uint8_t kProbeAnswer[] = {0x0A, 0x44, 0x2C, 0x0D};
constexpr std::uint8_t kAutobaud = 0x41;

// Reads that bring no payload (a timeout, or modem status alone) while a
// set-up answer is awaited.
constexpr int kMaxEmptyReads = 16;

// An 8-bit TMS320 boot table: key, 8 reserved words, a 32-bit entry point.
constexpr std::size_t kBootHeaderBytes = 22;

std::string hex_bytes(std::span<const std::uint8_t> bytes) {
  std::string out;
  char buffer[4];
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    std::snprintf(buffer, sizeof buffer, i ? " %02X" : "%02X", bytes[i]);
    out += buffer;
  }
  return out.empty() ? "nothing" : out;
}

std::string hex_byte(std::uint8_t b) {
  char buffer[8];
  std::snprintf(buffer, sizeof buffer, "0x%02X", b);
  return buffer;
}

std::vector<std::uint8_t> read_firmware(const std::filesystem::path& path) {
  const std::string where = "Novint Falcon firmware '" + path.string() + "'";
  if (path.empty()) {
    throw DeviceError(
        "Novint Falcon: no firmware file given; the Falcon needs the user's own copy of the "
        "Novint firmware (it cannot be bundled)");
  }
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw DeviceError(where + ": is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DeviceError(where + ": cannot open: " + std::strerror(errno));
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                  std::istreambuf_iterator<char>());
  if (in.bad()) throw DeviceError(where + ": read failed");
  return bytes;
}

// The device would swallow a truncated table and never start, so say where
// it ends instead of finding out from a silent device.
void check_boot_table(std::span<const std::uint8_t> fw, const std::filesystem::path& path) {
  const std::string where = "Novint Falcon firmware '" + path.string() + "'";
  const std::string size = std::to_string(fw.size());
  if (fw.size() < kBootHeaderBytes + 2) {
    throw DeviceError(where + ": file is too short (" + size +
                      " bytes); a boot table needs at least " +
                      std::to_string(kBootHeaderBytes + 2));
  }
  if (fw[0] != 0xAA || fw[1] != 0x08) {
    throw DeviceError(where + ": byte offset 0 holds " + hex_bytes(fw.subspan(0, 2)) +
                      ", not the 8-bit boot key AA 08");
  }
  std::size_t offset = kBootHeaderBytes;
  while (true) {
    if (offset + 2 > fw.size()) {
      throw DeviceError(where + ": file is short: it ends at byte offset " + size +
                        " where a block size is due (no end-of-table block)");
    }
    const std::size_t words = fw[offset] | (static_cast<std::size_t>(fw[offset + 1]) << 8);
    if (words == 0) return;
    const std::size_t end = offset + 2 + 4 + 2 * words;
    if (end > fw.size()) {
      throw DeviceError(where + ": file is short: the block at byte offset " +
                        std::to_string(offset) + " declares " + std::to_string(words) +
                        " words (to byte offset " + std::to_string(end) + ") but the file has " +
                        size + " bytes");
    }
    offset = end;
  }
}

}  // namespace

FalconDevice::FalconDevice(std::unique_ptr<UsbTransport> transport, FalconOptions options)
    : transport_(std::move(transport)), options_(std::move(options)) {
  if (!transport_) throw InvalidInputError("Novint Falcon: no USB transport");
  if (options_.reads_per_exchange < 1 || options_.max_silent_exchanges < 1 ||
      options_.bootloader_attempts < 1 || options_.confirm_exchanges < 1 ||
      !(options_.tick_period_s > 0.0)) {
    throw InvalidInputError(
        "Novint Falcon: reads_per_exchange, max_silent_exchanges, bootloader_attempts, "
        "confirm_exchanges and tick_period_s must be positive");
  }
  capabilities_.name = "Novint Falcon";
  capabilities_.force_output = true;
  capabilities_.max_force_n = 8.0;
  capabilities_.max_stiffness_n_per_m = 3000.0;
  capabilities_.max_damping_ns_per_m = 20.0;
  capabilities_.workspace_radius_m = 0.04;
  capabilities_.buttons = 4;
  state_.ready = false;

  try {
    // The file is read and checked before the device is touched, so a wrong
    // path costs nothing.
    const std::vector<std::uint8_t> firmware = read_firmware(options_.firmware_path);
    if (firmware.empty()) {
      throw DeviceError("Novint Falcon firmware '" + options_.firmware_path.string() +
                        "': file is empty");
    }
    if (options_.check_boot_table) check_boot_table(firmware, options_.firmware_path);
    set_up_serial();
    wake_boot_loader();
    stream_firmware(firmware);
    set_normal_mode();
    confirm_firmware();
  } catch (...) {
    closed_ = true;
    transport_->close();
    throw;
  }
}

FalconDevice::~FalconDevice() { close(); }

void FalconDevice::control(std::uint8_t request, std::uint16_t value) {
  try {
    transport_->control_out(kVendorOut, request, value, 0);
  } catch (const std::exception& e) {
    char what[64];
    std::snprintf(what, sizeof what, "FTDI request 0x%02X (value 0x%04X) failed: ", request, value);
    throw DeviceError(std::string("Novint Falcon: ") + what + e.what());
  }
}

std::size_t FalconDevice::read_payload(int timeout_ms) {
  last_raw_size_ = std::min(transport_->read(raw_, timeout_ms), raw_.size());
  return strip_ftdi_status(std::span<const std::uint8_t>(raw_.data(), last_raw_size_), payload_);
}

void FalconDevice::set_up_serial() {
  control(kSioReset, kResetSio);
  control(kSioReset, kPurgeRx);
  control(kSioReset, kPurgeTx);
  control(kSioLatency, 16);
  control(kSioBaudRate, kBaud9600);
  control(kSioData, kData8N1);
  control(kSioFlowCtrl, 0);
  control(kSioModemCtrl, kRtsLow);
  control(kSioModemCtrl, kDtrLow);
  control(kSioModemCtrl, kDtrHigh);
}

void FalconDevice::wake_boot_loader() {
  // Transport failures get the step's name; our own findings are thrown
  // outside the try blocks so that they keep theirs.
  std::vector<std::uint8_t> answer;
  bool answered = false;
  try {
    for (int attempt = 0; attempt < options_.bootloader_attempts && !answered; ++attempt) {
      transport_->write(kProbe, options_.io_timeout_ms);
      answer.clear();
      // The answer is 4 bytes, or 5 when the host also sees a leading 00.
      // Status-only packets come every latency period; a read that times out
      // with nothing at all means no answer to this probe.
      for (int r = 0; r < 8; ++r) {
        const std::size_t expected = (!answer.empty() && answer[0] == 0x00) ? 5 : 4;
        if (answer.size() >= expected) break;
        const std::size_t n = read_payload(options_.probe_timeout_ms);
        if (last_raw_size_ == 0) break;
        answer.insert(answer.end(), payload_.begin(), payload_.begin() + n);
      }
      const std::size_t skip = (!answer.empty() && answer[0] == 0x00) ? 1 : 0;
      answered =
          answer.size() == skip + 4 &&
          std::equal(std::begin(kProbeAnswer), std::end(kProbeAnswer), answer.begin() + skip);
    }
  } catch (const std::exception& e) {
    throw DeviceError(std::string("Novint Falcon: boot loader probe failed: ") + e.what());
  }
  if (!answered) {
    throw DeviceError("Novint Falcon: the boot loader did not answer the 0A 43 0D probe in " +
                      std::to_string(options_.bootloader_attempts) + " tries (last answer: " +
                      hex_bytes(answer) + "); is the Falcon's power supply plugged in?");
  }

  control(kSioModemCtrl, kDtrLow);
  control(kSioBaudRate, kBaud140k);
  try {
    const std::uint8_t autobaud[] = {kAutobaud};
    transport_->write(autobaud, options_.io_timeout_ms);
    answer.clear();
    for (int r = 0; r < kMaxEmptyReads && answer.empty(); ++r) {
      const std::size_t n = read_payload(options_.io_timeout_ms);
      answer.insert(answer.end(), payload_.begin(), payload_.begin() + n);
    }
  } catch (const std::exception& e) {
    throw DeviceError(std::string("Novint Falcon: autobaud 'A' failed: ") + e.what());
  }
  if (answer.size() != 1 || answer[0] != kAutobaud) {
    throw DeviceError(
        "Novint Falcon: the boot loader did not echo the autobaud byte 41 ('A'); got " +
        hex_bytes(answer));
  }
}

void FalconDevice::stream_firmware(std::span<const std::uint8_t> firmware) {
  const std::string where = "Novint Falcon firmware '" + options_.firmware_path.string() + "'";
  std::size_t offset = 0;  // bytes sent and echoed correctly so far
  const auto failed = [&](const std::exception& e) {
    return DeviceError(where + ": transfer failed at byte offset " + std::to_string(offset) + ": " +
                       e.what());
  };
  for (std::size_t start = 0; start < firmware.size(); start += kFalconFirmwareChunkBytes) {
    const std::span<const std::uint8_t> chunk =
        firmware.subspan(start, std::min(kFalconFirmwareChunkBytes, firmware.size() - start));
    try {
      transport_->write(chunk, options_.io_timeout_ms);
    } catch (const std::exception& e) {
      throw failed(e);
    }
    std::size_t echoed = 0;
    for (int empty = 0; echoed < chunk.size() && empty < kMaxEmptyReads;) {
      std::size_t n = 0;
      try {
        n = read_payload(options_.io_timeout_ms);
      } catch (const std::exception& e) {
        throw failed(e);
      }
      empty = n == 0 ? empty + 1 : 0;
      for (std::size_t i = 0; i < n; ++i, ++echoed, offset = start + echoed) {
        if (echoed >= chunk.size()) {
          throw DeviceError(where +
                            ": the device echoed more bytes than were sent, at byte offset " +
                            std::to_string(start + echoed));
        }
        if (payload_[i] != chunk[echoed]) {
          throw DeviceError(where + ": echo mismatch at byte offset " +
                            std::to_string(start + echoed) + ": sent " + hex_byte(chunk[echoed]) +
                            ", device echoed " + hex_byte(payload_[i]));
        }
      }
    }
    if (echoed < chunk.size()) {
      throw DeviceError(where + ": no echo from byte offset " + std::to_string(start + echoed) +
                        " (" + std::to_string(echoed) + " of " + std::to_string(chunk.size()) +
                        " bytes of the chunk at offset " + std::to_string(start) + " came back)");
    }
  }
}

void FalconDevice::set_normal_mode() {
  control(kSioLatency, 1);
  control(kSioBaudRate, kBaud1M5);
  control(kSioReset, kPurgeRx);
  control(kSioReset, kPurgeTx);
}

void FalconDevice::confirm_firmware() {
  reader_.clear();
  FalconCommand idle;
  idle.homing_mode = true;
  idle.leds = options_.homing_leds;
  try {
    for (int i = 0; i < options_.confirm_exchanges; ++i) {
      if (send_and_receive(idle)) return;
    }
  } catch (const std::exception& e) {
    throw DeviceError(std::string("Novint Falcon: no answer after loading the firmware: ") +
                      e.what());
  }
  throw DeviceError("Novint Falcon: the firmware from '" + options_.firmware_path.string() +
                    "' was loaded but the device sent no valid frame in " +
                    std::to_string(options_.confirm_exchanges) +
                    " exchanges; is it the Novint firmware?");
}

bool FalconDevice::send_and_receive(const FalconCommand& command) {
  const FalconFrame frame = encode_command(command);
  const std::uint64_t before = reader_.frames();
  transport_->write(frame, options_.tick_timeout_ms);
  for (int r = 0; r < options_.reads_per_exchange; ++r) {
    const std::size_t n = read_payload(options_.tick_timeout_ms);
    reader_.feed(std::span<const std::uint8_t>(payload_.data(), n));
    if (reader_.frames() > before) return true;
  }
  return false;
}

void FalconDevice::stopped_answering(const char* why) {
  throw DeviceError(std::string("Novint Falcon stopped answering: ") + why);
}

DeviceState FalconDevice::exchange(const Vec3& force_n) {
  if (closed_) throw DeviceError("Novint Falcon: exchange() after close()");

  Vec3 force = force_n.allFinite() ? force_n : Vec3::Zero();
  const double magnitude = force.norm();
  if (magnitude > capabilities_.max_force_n) force *= capabilities_.max_force_n / magnitude;

  FalconCommand command;
  command.homing_mode = true;  // keeps the firmware reporting the homed axes
  if (state_.ready) {
    command.motor = falcon_motor_commands(last_position_m_, force);
    command.leds = options_.ready_leds;
  } else {
    command.leds = options_.homing_leds;
  }

  bool answered = false;
  try {
    answered = send_and_receive(command);
  } catch (const std::exception& e) {
    stopped_answering(e.what());
  }
  ++ticks_since_position_;
  if (!answered) {
    if (++silent_exchanges_ >= options_.max_silent_exchanges) {
      char why[96];
      std::snprintf(why, sizeof why, "no reply frame in %d consecutive exchanges",
                    silent_exchanges_);
      stopped_answering(why);
    }
    state_.velocity_m_s.setZero();
    return state_;
  }
  silent_exchanges_ = 0;

  const FalconReply& reply = reader_.latest();
  state_.buttons = reply.buttons;
  Vec3 position;
  const FalconAngles angles = falcon_angles_from_encoders(reply.encoder);
  const bool located =
      reply.all_homed() &&
      ((have_position_ && falcon_forward_kinematics(angles, last_position_m_, position)) ||
       falcon_forward_kinematics(angles, Vec3::Zero(), position));
  if (!located) {
    // Counts before homing are relative to power-up and mean nothing.
    state_.ready = false;
    state_.position_m.setZero();
    state_.velocity_m_s.setZero();
    have_position_ = false;
    return state_;
  }
  if (have_position_) {
    state_.velocity_m_s =
        (position - last_position_m_) / (options_.tick_period_s * ticks_since_position_);
  } else {
    state_.velocity_m_s.setZero();
  }
  last_position_m_ = position;
  have_position_ = true;
  ticks_since_position_ = 0;
  state_.position_m = position;
  state_.ready = true;
  return state_;
}

void FalconDevice::close() noexcept {
  if (closed_) return;
  closed_ = true;
  try {
    FalconCommand idle;
    idle.homing_mode = true;
    const FalconFrame frame = encode_command(idle);
    transport_->write(frame, options_.tick_timeout_ms);
  } catch (...) {
    // The device may be gone already; closing must still release it.
  }
  transport_->close();
}

}  // namespace shotpaint::haptics
