#include "shotpaint/haptics/spacemouse.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "shotpaint/haptics/libusb_transport.h"

namespace shotpaint::haptics {
namespace {

constexpr std::uint8_t kTranslationReport = 1;
constexpr std::uint8_t kRotationReport = 2;
constexpr std::uint8_t kButtonReport = 3;
constexpr std::size_t kThreeAxisLength = 7;  // id + 3 int16
constexpr std::size_t kSixAxisLength = 13;   // id + 6 int16
constexpr std::size_t kMinButtonLength = 2;  // id + one bitmask byte
constexpr std::size_t kMaxButtonBytes = 4;   // what fits DeviceState::buttons

std::int16_t int16_le(std::span<const std::uint8_t> bytes, std::size_t at) {
  return static_cast<std::int16_t>(static_cast<std::uint16_t>(bytes[at]) |
                                   static_cast<std::uint16_t>(bytes[at + 1] << 8));
}

void read_axes(std::span<const std::uint8_t> bytes, std::size_t first_axis, std::size_t count,
               SpaceMouseReport& report) {
  for (std::size_t i = 0; i < count; ++i) report.axes[first_axis + i] = int16_le(bytes, 1 + 2 * i);
}

SpaceMouseReport rejected(SpaceMouseReport report, SpaceMouseReportError error) {
  report.error = error;
  return report;
}

const char* axis_name(std::size_t axis) {
  static constexpr const char* kNames[kSpaceMouseAxes] = {"X", "Y", "Z", "Rx", "Ry", "Rz"};
  return kNames[axis];
}

bool finite_at_least(double value, double low) { return std::isfinite(value) && value >= low; }

DeviceCapabilities spacemouse_capabilities(const SpaceMouseOptions& options) {
  DeviceCapabilities capabilities;
  capabilities.name = "3Dconnexion SpaceMouse";
  capabilities.force_output = false;
  capabilities.max_force_n = 0.0;
  capabilities.max_stiffness_n_per_m = 0.0;
  capabilities.max_damping_ns_per_m = 0.0;
  capabilities.workspace_radius_m = options.workspace_radius_m;
  capabilities.buttons = options.buttons;
  return capabilities;
}

}  // namespace

SpaceMouseReport parse_spacemouse_report(std::span<const std::uint8_t> bytes) noexcept {
  SpaceMouseReport report;
  report.length = bytes.size();
  if (bytes.empty()) return rejected(report, SpaceMouseReportError::kEmpty);
  report.id = bytes[0];
  switch (report.id) {
    case kTranslationReport:
      if (bytes.size() < kThreeAxisLength) {
        return rejected(report, SpaceMouseReportError::kTooShort);
      }
      // Newer models send all six axes in one report 1 and no report 2.
      if (bytes.size() >= kSixAxisLength) {
        read_axes(bytes, kAxisX, 6, report);
        report.has_rotation = true;
      } else {
        read_axes(bytes, kAxisX, 3, report);
      }
      report.has_translation = true;
      return report;
    case kRotationReport:
      if (bytes.size() < kThreeAxisLength) {
        return rejected(report, SpaceMouseReportError::kTooShort);
      }
      read_axes(bytes, kAxisRx, 3, report);
      report.has_rotation = true;
      return report;
    case kButtonReport: {
      if (bytes.size() < kMinButtonLength) {
        return rejected(report, SpaceMouseReportError::kTooShort);
      }
      const std::size_t mask_bytes = std::min(bytes.size() - 1, kMaxButtonBytes);
      for (std::size_t i = 0; i < mask_bytes; ++i) {
        report.buttons |= static_cast<std::uint32_t>(bytes[1 + i]) << (8 * i);
      }
      report.has_buttons = true;
      return report;
    }
    default:
      return rejected(report, SpaceMouseReportError::kUnknownId);
  }
}

std::string describe_report_error(const SpaceMouseReport& report) {
  const std::string id = std::to_string(report.id);
  const std::string has = " has " + std::to_string(report.length) + " byte" +
                          (report.length == 1 ? "" : "s") + "; it needs at least ";
  switch (report.error) {
    case SpaceMouseReportError::kNone:
      return "";
    case SpaceMouseReportError::kEmpty:
      return "SpaceMouse report is empty (no report id byte)";
    case SpaceMouseReportError::kTooShort:
      if (report.id == kButtonReport) {
        return "SpaceMouse report 3" + has + "2 (id and a button bitmask byte)";
      }
      return "SpaceMouse report " + id + has + "7 (" +
             (report.id == kTranslationReport ? "X, Y, Z" : "Rx, Ry, Rz") + " as int16)";
    case SpaceMouseReportError::kUnknownId:
      return "SpaceMouse report has unknown report id " + id + " (" +
             std::to_string(report.length) + " bytes); known are 1 (translation), " +
             "2 (rotation) and 3 (buttons)";
  }
  return "SpaceMouse report is invalid";
}

void validate(const SpaceMouseOptions& options) {
  if (options.dead_zone_counts < 0) {
    throw InvalidInputError("SpaceMouse dead_zone_counts must be >= 0, got " +
                            std::to_string(options.dead_zone_counts));
  }
  if (!std::isfinite(options.full_scale_counts) ||
      options.full_scale_counts <= options.dead_zone_counts) {
    throw InvalidInputError("SpaceMouse full_scale_counts (" +
                            std::to_string(options.full_scale_counts) +
                            ") must be finite and exceed dead_zone_counts (" +
                            std::to_string(options.dead_zone_counts) + ")");
  }
  for (std::size_t axis = 0; axis < kSpaceMouseAxes; ++axis) {
    if (!std::isfinite(options.axes[axis].scale)) {
      throw InvalidInputError(std::string("SpaceMouse scale of axis ") + axis_name(axis) +
                              " must be finite");
    }
  }
  if (!finite_at_least(options.max_speed_m_s, 0.0)) {
    throw InvalidInputError("SpaceMouse max_speed_m_s must be finite and >= 0");
  }
  if (!finite_at_least(options.max_angular_speed_rad_s, 0.0)) {
    throw InvalidInputError("SpaceMouse max_angular_speed_rad_s must be finite and >= 0");
  }
  if (!std::isfinite(options.workspace_radius_m) || options.workspace_radius_m <= 0.0) {
    throw InvalidInputError("SpaceMouse workspace_radius_m must be finite and > 0");
  }
  if (options.buttons < 0) throw InvalidInputError("SpaceMouse buttons must be >= 0");
}

std::array<double, kSpaceMouseAxes> axis_deflections(
    const std::array<std::int16_t, kSpaceMouseAxes>& raw, const SpaceMouseOptions& options) {
  std::array<double, kSpaceMouseAxes> deflection{};
  const double dead = options.dead_zone_counts;
  // Measured from the dead zone's edge, so the output starts at 0 there
  // instead of jumping to dead / full_scale.
  const double span = options.full_scale_counts - dead;
  for (std::size_t axis = 0; axis < kSpaceMouseAxes; ++axis) {
    const SpaceMouseAxisOptions& flags = options.axes[axis];
    const double counts = raw[axis];
    const double beyond = std::abs(counts) - dead;
    if (flags.disabled || beyond <= 0.0) continue;
    double value = std::min(beyond / span, 1.0);
    if (counts < 0) value = -value;
    if (flags.invert) value = -value;
    deflection[axis] = value * flags.scale;
  }
  return deflection;
}

Vec3 hid_to_device_frame(const Vec3& hid) { return Vec3(hid.x(), -hid.z(), hid.y()); }

SpaceMouseDevice::SpaceMouseDevice(std::unique_ptr<UsbTransport> transport, double tick_period_s,
                                   const SpaceMouseOptions& options)
    : transport_(std::move(transport)), tick_period_s_(tick_period_s), options_(options) {
  if (!transport_) throw InvalidInputError("SpaceMouseDevice needs a transport, got none");
  if (!std::isfinite(tick_period_s) || tick_period_s <= 0.0) {
    throw InvalidInputError("SpaceMouseDevice tick period must be finite and > 0 s, got " +
                            std::to_string(tick_period_s));
  }
  validate(options_);
  capabilities_ = spacemouse_capabilities(options_);
}

std::unique_ptr<SpaceMouseDevice> SpaceMouseDevice::open(double tick_period_s,
                                                         const SpaceMouseOptions& options) {
  validate(options);
  std::string unavailable;
  const std::vector<UsbDeviceInfo> devices = list_known_devices(&unavailable);
  const auto found = std::find_if(devices.begin(), devices.end(), [](const UsbDeviceInfo& d) {
    return d.kind == DeviceKind::kSpaceMouse;
  });
  if (found == devices.end()) {
    throw DeviceError("no 3Dconnexion SpaceMouse (046d:c603-c62b or 256f:c62e-c63a) is plugged in" +
                      (unavailable.empty() ? std::string() : "; " + unavailable));
  }
  // usbhid holds the HID interface; the interrupt IN endpoint carries the reports.
  auto transport = LibusbTransport::open(found->vendor, found->product, /*interface_number=*/0,
                                         /*in_endpoint=*/0, /*out_endpoint=*/0,
                                         /*detach_kernel_driver=*/true);
  return std::make_unique<SpaceMouseDevice>(std::move(transport), tick_period_s, options);
}

SpaceMouseDevice::~SpaceMouseDevice() { close(); }

const DeviceCapabilities& SpaceMouseDevice::capabilities() const { return capabilities_; }

DeviceState SpaceMouseDevice::exchange(const Vec3& /*force_n*/) {
  if (closed_) throw DeviceError("3Dconnexion SpaceMouse is closed");
  try {
    for (int i = 0; i < kMaxReportsPerTick; ++i) {
      const std::size_t n = transport_->read(report_buffer_, /*timeout_ms=*/0);
      if (n == 0) break;
      const SpaceMouseReport report =
          parse_spacemouse_report(std::span<const std::uint8_t>(report_buffer_.data(), n));
      if (!report.ok()) {
        ++ignored_reports_;
        continue;
      }
      if (report.has_translation) std::copy_n(report.axes.begin(), 3, raw_.begin());
      if (report.has_rotation) std::copy_n(report.axes.begin() + 3, 3, raw_.begin() + 3);
      if (report.has_buttons) buttons_ = report.buttons;
    }
  } catch (const DeviceError&) {
    close();
    throw;
  }

  const std::array<double, kSpaceMouseAxes> d = axis_deflections(raw_, options_);
  const Vec3 velocity =
      options_.max_speed_m_s * hid_to_device_frame(Vec3(d[kAxisX], d[kAxisY], d[kAxisZ]));
  angular_velocity_ = options_.max_angular_speed_rad_s *
                      hid_to_device_frame(Vec3(d[kAxisRx], d[kAxisRy], d[kAxisRz]));

  Vec3 next = position_ + velocity * tick_period_s_;
  const double reach = next.norm();
  if (reach > options_.workspace_radius_m) next *= options_.workspace_radius_m / reach;

  DeviceState state;
  state.velocity_m_s = (next - position_) / tick_period_s_;
  state.position_m = next;
  state.buttons = buttons_;
  state.ready = true;
  position_ = next;
  return state;
}

void SpaceMouseDevice::close() noexcept {
  if (closed_) return;
  closed_ = true;
  if (transport_) transport_->close();
}

}  // namespace shotpaint::haptics
