// The 3Dconnexion SpaceMouse as a brush mover: its HID reports parsed
// (report 1 = X, Y, Z and, in 13-byte reports, Rx, Ry, Rz as int16
// little-endian; report 2 = Rx, Ry, Rz; report 3 = button bitmask), shaped
// by a dead zone and per-axis flags, and integrated as rate control: the
// puck's deflection is the brush's velocity. Input only, no force output.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "shotpaint/haptics/device.h"
#include "shotpaint/haptics/usb_transport.h"

namespace shotpaint::haptics {

// Axis order of the raw counts, as the HID reports carry them. The HID frame
// is x right, y toward the user, z down (pushing the puck down is +z).
enum SpaceMouseAxis : std::size_t { kAxisX, kAxisY, kAxisZ, kAxisRx, kAxisRy, kAxisRz };
inline constexpr std::size_t kSpaceMouseAxes = 6;

enum class SpaceMouseReportError { kNone, kEmpty, kTooShort, kUnknownId };

struct SpaceMouseReport {
  std::uint8_t id = 0;           // first byte: the HID report id
  std::size_t length = 0;        // bytes, id included
  bool has_translation = false;  // axes X, Y, Z are valid
  bool has_rotation = false;     // axes Rx, Ry, Rz are valid
  bool has_buttons = false;
  std::array<std::int16_t, kSpaceMouseAxes> axes{};  // raw counts, SpaceMouseAxis order
  std::uint32_t buttons = 0;                         // bit k: button k held
  SpaceMouseReportError error = SpaceMouseReportError::kNone;
  bool ok() const { return error == SpaceMouseReportError::kNone; }
};

// Parses one HID report (one interrupt packet, id byte first). Report 1 needs
// 7 bytes (13 for all six axes), report 2 needs 7, report 3 at least 2 (up
// to 4 bitmask bytes are read, little-endian). Anything else comes back with
// `error` set and no valid field. Tick-safe.
SpaceMouseReport parse_spacemouse_report(std::span<const std::uint8_t> bytes) noexcept;

// Why a report was rejected, e.g. "SpaceMouse report 1 has 5 bytes; it needs
// at least 7 (X, Y, Z as int16)"; empty for a good report. Allocates.
std::string describe_report_error(const SpaceMouseReport& report);

struct SpaceMouseAxisOptions {
  bool invert = false;
  bool disabled = false;  // the axis always reads 0
  double scale = 1.0;     // applied after the dead zone; finite
};

struct SpaceMouseOptions {
  // Counts around rest that read as 0 (the puck never rests exactly at 0);
  // outside it the deflection rises linearly from 0, without a jump.
  int dead_zone_counts = 8;
  // Counts of a full deflection (about 350 on every model); larger counts
  // clamp to it. Must exceed dead_zone_counts.
  double full_scale_counts = 350.0;
  std::array<SpaceMouseAxisOptions, kSpaceMouseAxes> axes{};  // SpaceMouseAxis order
  double max_speed_m_s = 0.1;                                 // brush speed at full deflection
  double max_angular_speed_rad_s = 1.5;                       // rotation rate at full deflection
  double workspace_radius_m = 0.05;                           // the brush stays within this sphere
  // The model's button count, for capabilities() (2 on the SpaceNavigator).
  int buttons = 2;
};

// Throws InvalidInputError naming the first bad field.
void validate(const SpaceMouseOptions& options);

// Each axis's deflection: 0 within the dead zone, then linear to +-1 at full
// scale (clamped), negated if inverted, times its scale; 0 if disabled.
// SpaceMouseAxis order. Tick-safe.
std::array<double, kSpaceMouseAxes> axis_deflections(
    const std::array<std::int16_t, kSpaceMouseAxes>& raw, const SpaceMouseOptions& options);

// A vector from the HID frame (x right, y toward the user, z down) to the
// device frame of every Shotpaint device (x right, y up, z toward the user);
// a proper rotation, so it maps rotation axes too. Tick-safe.
Vec3 hid_to_device_frame(const Vec3& hid);

// A SpaceMouse driven through any UsbTransport whose read() delivers one HID
// report per call. Tick-safe: exchange(), angular_velocity_rad_s(),
// raw_axes(), recenter(). Not thread-safe: the haptic thread owns it.
class SpaceMouseDevice : public HapticDevice {
 public:
  // Reads from `transport` (non-null, open) once per exchange(), which the
  // loop calls every `tick_period_s` (> 0) seconds. Throws InvalidInputError
  // for a null transport, a bad period or bad options.
  SpaceMouseDevice(std::unique_ptr<UsbTransport> transport, double tick_period_s,
                   const SpaceMouseOptions& options = {});
  // Opens the first SpaceMouse on the bus over libusb (interface 0, its
  // first IN endpoint, usbhid detached while open). Throws DeviceError when
  // none is plugged in, naming the vendor:product ranges, or when it cannot
  // be opened.
  static std::unique_ptr<SpaceMouseDevice> open(double tick_period_s,
                                                const SpaceMouseOptions& options = {});
  ~SpaceMouseDevice() override;

  const DeviceCapabilities& capabilities() const override;
  // Ignores the force. Takes every report pending (up to kMaxReportsPerTick)
  // without waiting, then moves the brush by the velocity the latest axes
  // give for one tick, kept inside the workspace sphere. The reported
  // velocity is the motion actually made. Rejected reports are skipped and
  // counted. Throws DeviceError when the device is gone (it is then closed).
  DeviceState exchange(const Vec3& force_n) override;
  void close() noexcept override;

  // The brush's rotation rate from the latest Rx, Ry, Rz (device frame,
  // rad/s, right-handed about each axis).
  Vec3 angular_velocity_rad_s() const { return angular_velocity_; }
  // Latest raw counts, SpaceMouseAxis order (held until the next report).
  const std::array<std::int16_t, kSpaceMouseAxes>& raw_axes() const { return raw_; }
  // Reports skipped as empty, short or of an unknown id (battery level, ...).
  std::uint64_t ignored_reports() const { return ignored_reports_; }
  // Moves the brush back to the workspace centre.
  void recenter() { position_ = Vec3::Zero(); }

  static constexpr int kMaxReportsPerTick = 16;

 private:
  std::unique_ptr<UsbTransport> transport_;
  double tick_period_s_;
  SpaceMouseOptions options_;
  DeviceCapabilities capabilities_;
  std::array<std::uint8_t, 64> report_buffer_{};
  std::array<std::int16_t, kSpaceMouseAxes> raw_{};
  std::uint32_t buttons_ = 0;
  Vec3 position_ = Vec3::Zero();
  Vec3 angular_velocity_ = Vec3::Zero();
  std::uint64_t ignored_reports_ = 0;
  bool closed_ = false;
};

}  // namespace shotpaint::haptics
