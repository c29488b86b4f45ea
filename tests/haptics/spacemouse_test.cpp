#include "shotpaint/haptics/spacemouse.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <initializer_list>
#include <memory>
#include <string>
#include <vector>

#include "shotpaint/haptics/libusb_transport.h"

namespace shotpaint::haptics {
namespace {

using Bytes = std::vector<std::uint8_t>;

// A report: id, then int16 values little-endian.
Bytes axes_report(std::uint8_t id, std::initializer_list<int> values) {
  Bytes bytes{id};
  for (const int v : values) {
    const auto u = static_cast<std::uint16_t>(static_cast<std::int16_t>(v));
    bytes.push_back(static_cast<std::uint8_t>(u & 0xff));
    bytes.push_back(static_cast<std::uint8_t>(u >> 8));
  }
  return bytes;
}

SpaceMouseReport parse(const Bytes& bytes) { return parse_spacemouse_report(bytes); }

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// What the scripted transport was asked, shared with the test after the
// device took ownership of the transport.
struct Script {
  std::deque<Bytes> reports;
  bool unplug_when_empty = false;
  int reads = 0;
  int longest_timeout_ms = -1;
  int closes = 0;
};

// Hands out one queued report per read, then 0 (nothing pending), or throws
// as libusb_transport does when the device is gone.
class ScriptedTransport : public UsbTransport {
 public:
  explicit ScriptedTransport(std::shared_ptr<Script> script) : script_(std::move(script)) {}
  void control_out(std::uint8_t, std::uint8_t, std::uint16_t, std::uint16_t) override {
    ADD_FAILURE() << "the SpaceMouse sends no control requests";
  }
  void write(std::span<const std::uint8_t>, int) override {
    ADD_FAILURE() << "the SpaceMouse writes nothing";
  }
  std::size_t read(std::span<std::uint8_t> buffer, int timeout_ms) override {
    ++script_->reads;
    script_->longest_timeout_ms = std::max(script_->longest_timeout_ms, timeout_ms);
    if (script_->reports.empty()) {
      if (script_->unplug_when_empty) {
        throw DeviceError("3Dconnexion SpaceMouse (256f:c635) was unplugged");
      }
      return 0;
    }
    const Bytes report = script_->reports.front();
    script_->reports.pop_front();
    EXPECT_LE(report.size(), buffer.size());
    const std::size_t n = std::min(report.size(), buffer.size());
    std::copy_n(report.begin(), n, buffer.begin());
    return n;
  }
  void close() noexcept override { ++script_->closes; }

 private:
  std::shared_ptr<Script> script_;
};

constexpr double kTick = 0.001;

struct Rig {
  std::shared_ptr<Script> script = std::make_shared<Script>();
  std::unique_ptr<SpaceMouseDevice> device;
  explicit Rig(const SpaceMouseOptions& options = {}) {
    device = std::make_unique<SpaceMouseDevice>(std::make_unique<ScriptedTransport>(script), kTick,
                                                options);
  }
};

// ---- report parser ----

TEST(SpaceMouseReport, TranslationReportGivesXYZ) {
  const SpaceMouseReport r = parse(axes_report(1, {100, -30, 350}));
  ASSERT_TRUE(r.ok()) << describe_report_error(r);
  EXPECT_TRUE(r.has_translation);
  EXPECT_FALSE(r.has_rotation);
  EXPECT_FALSE(r.has_buttons);
  EXPECT_EQ(r.id, 1);
  EXPECT_EQ(r.length, 7u);
  EXPECT_EQ(r.axes[kAxisX], 100);
  EXPECT_EQ(r.axes[kAxisY], -30);
  EXPECT_EQ(r.axes[kAxisZ], 350);
  EXPECT_EQ(describe_report_error(r), "");
}

TEST(SpaceMouseReport, NegativeBytesAreTwosComplementLittleEndian) {
  // 0xffe2 = -30 as the SpaceNavigator sends it; extremes of int16 too.
  const SpaceMouseReport r = parse(Bytes{2, 0xe2, 0xff, 0x00, 0x80, 0xff, 0x7f});
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r.has_rotation);
  EXPECT_FALSE(r.has_translation);
  EXPECT_EQ(r.axes[kAxisRx], -30);
  EXPECT_EQ(r.axes[kAxisRy], -32768);
  EXPECT_EQ(r.axes[kAxisRz], 32767);
  EXPECT_EQ(r.axes[kAxisX], 0);  // a rotation report leaves translation untouched
}

TEST(SpaceMouseReport, ThirteenByteReportOneCarriesAllSixAxes) {
  const SpaceMouseReport r = parse(axes_report(1, {-1, 2, -3, 4, -5, 300}));
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.length, 13u);
  EXPECT_TRUE(r.has_translation);
  EXPECT_TRUE(r.has_rotation);
  const std::array<std::int16_t, 6> expected{-1, 2, -3, 4, -5, 300};
  EXPECT_EQ(r.axes, expected);
}

TEST(SpaceMouseReport, ButtonsAreALittleEndianBitmask) {
  const SpaceMouseReport two = parse(Bytes{3, 0x05, 0x01});
  ASSERT_TRUE(two.ok());
  EXPECT_TRUE(two.has_buttons);
  EXPECT_FALSE(two.has_translation || two.has_rotation);
  EXPECT_EQ(two.buttons, 0x105u);
  // Bytes past the 32 bits of DeviceState::buttons are dropped.
  const SpaceMouseReport wide = parse(Bytes{3, 0x01, 0x02, 0x03, 0x84, 0xff});
  ASSERT_TRUE(wide.ok());
  EXPECT_EQ(wide.buttons, 0x84030201u);
  EXPECT_EQ(parse(Bytes{3, 0x00, 0x00}).buttons, 0u);
}

TEST(SpaceMouseReport, ShortReportsAreRejectedWithTheirLength) {
  Bytes six = axes_report(1, {1, 2, 3});
  six.pop_back();
  const SpaceMouseReport r1 = parse(six);
  EXPECT_EQ(r1.error, SpaceMouseReportError::kTooShort);
  EXPECT_FALSE(r1.has_translation);
  const std::string m1 = describe_report_error(r1);
  EXPECT_TRUE(contains(m1, "report 1")) << m1;
  EXPECT_TRUE(contains(m1, "6 bytes")) << m1;
  EXPECT_TRUE(contains(m1, "7")) << m1;

  const SpaceMouseReport r2 = parse(Bytes{2, 0, 0});
  EXPECT_EQ(r2.error, SpaceMouseReportError::kTooShort);
  EXPECT_FALSE(r2.has_rotation);
  EXPECT_TRUE(contains(describe_report_error(r2), "Rx, Ry, Rz"));

  const SpaceMouseReport r3 = parse(Bytes{3});
  EXPECT_EQ(r3.error, SpaceMouseReportError::kTooShort);
  EXPECT_FALSE(r3.has_buttons);
  EXPECT_TRUE(contains(describe_report_error(r3), "1 byte;"));

  const SpaceMouseReport empty = parse(Bytes{});
  EXPECT_EQ(empty.error, SpaceMouseReportError::kEmpty);
  EXPECT_TRUE(contains(describe_report_error(empty), "empty"));
}

TEST(SpaceMouseReport, UnknownReportIdsAreRejected) {
  for (const std::uint8_t id : {0, 4, 23, 255}) {
    const SpaceMouseReport r = parse(Bytes{id, 1, 2, 3, 4, 5, 6});
    EXPECT_EQ(r.error, SpaceMouseReportError::kUnknownId);
    EXPECT_FALSE(r.has_translation || r.has_rotation || r.has_buttons);
    const std::string m = describe_report_error(r);
    EXPECT_TRUE(contains(m, "unknown report id " + std::to_string(id))) << m;
  }
}

// ---- dead zone, flags, frame ----

TEST(SpaceMouseShaping, DeadZoneStartsAtZeroAndReachesOneAtFullScale) {
  SpaceMouseOptions o;
  o.dead_zone_counts = 10;
  o.full_scale_counts = 350.0;
  const double span = 350.0 - 10.0;
  const auto d = axis_deflections({10, -10, 11, -11, 180, 350}, o);
  EXPECT_EQ(d[0], 0.0);
  EXPECT_EQ(d[1], 0.0);
  EXPECT_DOUBLE_EQ(d[2], 1.0 / span);
  EXPECT_DOUBLE_EQ(d[3], -1.0 / span);
  EXPECT_DOUBLE_EQ(d[4], (180.0 - 10.0) / span);
  EXPECT_DOUBLE_EQ(d[5], 1.0);
  // Beyond full scale the deflection stays at 1.
  const auto beyond = axis_deflections({500, -32768, 0, 0, 0, 0}, o);
  EXPECT_DOUBLE_EQ(beyond[0], 1.0);
  EXPECT_DOUBLE_EQ(beyond[1], -1.0);
}

TEST(SpaceMouseShaping, InvertDisableAndScaleActPerAxis) {
  SpaceMouseOptions o;
  o.dead_zone_counts = 0;
  o.full_scale_counts = 100.0;
  o.axes[kAxisX].invert = true;
  o.axes[kAxisY].disabled = true;
  o.axes[kAxisZ].scale = 2.5;
  o.axes[kAxisRx].invert = true;
  o.axes[kAxisRx].scale = 0.5;
  const auto d = axis_deflections({50, 100, -40, 20, 30, -100}, o);
  EXPECT_DOUBLE_EQ(d[kAxisX], -0.5);
  EXPECT_EQ(d[kAxisY], 0.0);
  EXPECT_DOUBLE_EQ(d[kAxisZ], -1.0);
  EXPECT_DOUBLE_EQ(d[kAxisRx], -0.1);
  EXPECT_DOUBLE_EQ(d[kAxisRy], 0.3);  // untouched axes keep the plain value
  EXPECT_DOUBLE_EQ(d[kAxisRz], -1.0);
}

TEST(SpaceMouseShaping, HidFrameMapsToDeviceFrameAsAProperRotation) {
  // Puck right -> +x, pushed down (HID +z) -> -y, pulled toward the user (HID +y) -> +z.
  EXPECT_TRUE(hid_to_device_frame(Vec3(1, 0, 0)).isApprox(Vec3(1, 0, 0)));
  EXPECT_TRUE(hid_to_device_frame(Vec3(0, 0, 1)).isApprox(Vec3(0, -1, 0)));
  EXPECT_TRUE(hid_to_device_frame(Vec3(0, 1, 0)).isApprox(Vec3(0, 0, 1)));
  const Vec3 a(0.3, -1.2, 2.0), b(-0.7, 0.4, 1.1);
  EXPECT_TRUE(hid_to_device_frame(a.cross(b))
                  .isApprox(hid_to_device_frame(a).cross(hid_to_device_frame(b))));
  EXPECT_NEAR(hid_to_device_frame(a).norm(), a.norm(), 1e-15);
}

TEST(SpaceMouseShaping, BadOptionsAreRejected) {
  SpaceMouseOptions o;
  o.full_scale_counts = o.dead_zone_counts;
  EXPECT_THROW(validate(o), InvalidInputError);
  o = {};
  o.workspace_radius_m = 0.0;
  EXPECT_THROW(validate(o), InvalidInputError);
  o = {};
  o.max_speed_m_s = -1.0;
  EXPECT_THROW(validate(o), InvalidInputError);
  o = {};
  o.axes[kAxisRz].scale = std::nan("");
  try {
    validate(o);
    ADD_FAILURE() << "a NaN scale was accepted";
  } catch (const InvalidInputError& e) {
    EXPECT_TRUE(contains(e.what(), "Rz")) << e.what();
  }
  EXPECT_NO_THROW(validate(SpaceMouseOptions{}));
  EXPECT_THROW(SpaceMouseDevice(nullptr, kTick), InvalidInputError);
  auto script = std::make_shared<Script>();
  EXPECT_THROW(SpaceMouseDevice(std::make_unique<ScriptedTransport>(script), 0.0),
               InvalidInputError);
}

// ---- the device: rate control over a scripted transport ----

TEST(SpaceMouseDevice, IsInputOnly) {
  SpaceMouseOptions o;
  o.workspace_radius_m = 0.08;
  Rig rig(o);
  const DeviceCapabilities& c = rig.device->capabilities();
  EXPECT_FALSE(c.force_output);
  EXPECT_EQ(c.max_force_n, 0.0);
  EXPECT_EQ(c.workspace_radius_m, 0.08);
  EXPECT_TRUE(contains(c.name, "SpaceMouse"));
}

TEST(SpaceMouseDevice, ConstantDeflectionMovesTheBrushAtTheSetSpeed) {
  SpaceMouseOptions o;
  o.max_speed_m_s = 0.1;
  o.workspace_radius_m = 1.0;
  Rig rig(o);
  rig.script->reports.push_back(axes_report(1, {350, 0, 0}));  // sent once, held after
  const int ticks = 200;
  DeviceState s;
  for (int i = 0; i < ticks; ++i) s = rig.device->exchange(Vec3::Zero());
  EXPECT_NEAR(s.position_m.x(), 0.1 * ticks * kTick, 1e-12);
  EXPECT_NEAR(s.position_m.y(), 0.0, 1e-15);
  EXPECT_NEAR(s.position_m.z(), 0.0, 1e-15);
  EXPECT_TRUE(s.velocity_m_s.isApprox(Vec3(0.1, 0, 0), 1e-9));
  EXPECT_TRUE(s.ready);

  // Half deflection on HID y (toward the user) and full on HID z (down).
  const double half = o.dead_zone_counts + (o.full_scale_counts - o.dead_zone_counts) / 2;
  rig.script->reports.push_back(axes_report(1, {0, static_cast<int>(half), 350}));
  const Vec3 start = s.position_m;
  for (int i = 0; i < ticks; ++i) s = rig.device->exchange(Vec3::Zero());
  const Vec3 moved = s.position_m - start;
  EXPECT_NEAR(moved.x(), 0.0, 1e-15);
  EXPECT_NEAR(moved.y(), -0.1 * ticks * kTick, 1e-12);
  EXPECT_NEAR(moved.z(), 0.05 * ticks * kTick, 1e-12);
}

TEST(SpaceMouseDevice, BrushStopsAtTheWorkspaceSphere) {
  SpaceMouseOptions o;
  o.max_speed_m_s = 0.1;
  o.workspace_radius_m = 0.01;  // reached after 100 ticks at full speed
  Rig rig(o);
  rig.script->reports.push_back(axes_report(1, {-350, 0, 0}));
  DeviceState s;
  for (int i = 0; i < 300; ++i) {
    s = rig.device->exchange(Vec3::Zero());
    ASSERT_LE(s.position_m.norm(), o.workspace_radius_m + 1e-15);
  }
  EXPECT_NEAR(s.position_m.x(), -0.01, 1e-15);
  EXPECT_NEAR(s.velocity_m_s.norm(), 0.0, 1e-9);  // pushing outward moves nothing

  // A sideways push slides along the sphere and stays on it.
  rig.script->reports.push_back(axes_report(1, {-350, 0, 350}));
  for (int i = 0; i < 50; ++i) s = rig.device->exchange(Vec3::Zero());
  EXPECT_NEAR(s.position_m.norm(), 0.01, 1e-12);
  EXPECT_LT(s.position_m.y(), -1e-3);

  rig.device->recenter();
  rig.script->reports.push_back(axes_report(1, {0, 0, 0}));
  s = rig.device->exchange(Vec3::Zero());
  EXPECT_EQ(s.position_m, Vec3::Zero());
}

TEST(SpaceMouseDevice, ReleaseStopsTheBrush) {
  Rig rig;
  rig.script->reports.push_back(axes_report(1, {200, 200, 200}));
  DeviceState s = rig.device->exchange(Vec3::Zero());
  ASSERT_GT(s.velocity_m_s.norm(), 0.0);
  rig.script->reports.push_back(axes_report(1, {3, -2, 0}));  // inside the dead zone
  const DeviceState held = rig.device->exchange(Vec3::Zero());
  EXPECT_EQ(held.velocity_m_s, Vec3::Zero());
  EXPECT_EQ(held.position_m, s.position_m);
}

TEST(SpaceMouseDevice, TakesAllPendingReportsWithoutWaitingAndIgnoresForce) {
  SpaceMouseOptions o;
  o.max_angular_speed_rad_s = 2.0;
  Rig rig(o);
  rig.script->reports.push_back(axes_report(1, {350, 0, 0}));
  rig.script->reports.push_back(axes_report(2, {0, 0, -350}));
  rig.script->reports.push_back(Bytes{3, 0x02, 0x00});
  const DeviceState s = rig.device->exchange(Vec3(1e6, -1e6, 1e6));
  EXPECT_TRUE(rig.script->reports.empty());
  EXPECT_EQ(rig.script->reads, 4);  // three reports and the empty poll that ends the tick
  EXPECT_LE(rig.script->longest_timeout_ms, 1);
  EXPECT_EQ(s.buttons, 0x2u);
  EXPECT_NEAR(s.position_m.x(), o.max_speed_m_s * kTick, 1e-15);
  // HID -Rz (about the down axis) is a rotation about device +y.
  EXPECT_TRUE(rig.device->angular_velocity_rad_s().isApprox(Vec3(0, 2.0, 0)));
  EXPECT_EQ(rig.device->raw_axes()[kAxisRz], -350);
}

TEST(SpaceMouseDevice, ReadsAtMostABoundedNumberOfReportsPerTick) {
  Rig rig;
  for (int i = 0; i < SpaceMouseDevice::kMaxReportsPerTick + 4; ++i) {
    rig.script->reports.push_back(axes_report(1, {i, 0, 0}));
  }
  rig.device->exchange(Vec3::Zero());
  EXPECT_EQ(rig.script->reports.size(), 4u);
  EXPECT_EQ(rig.device->raw_axes()[kAxisX], SpaceMouseDevice::kMaxReportsPerTick - 1);
}

TEST(SpaceMouseDevice, BadReportsAreSkippedAndCounted) {
  Rig rig;
  rig.script->reports.push_back(axes_report(1, {350, 0, 0}));
  rig.script->reports.push_back(Bytes{1, 0x10});  // short
  rig.script->reports.push_back(Bytes{23, 87});   // battery level: not ours
  rig.script->reports.push_back(Bytes{3});        // short buttons
  const DeviceState s = rig.device->exchange(Vec3::Zero());
  EXPECT_EQ(rig.device->ignored_reports(), 3u);
  EXPECT_EQ(rig.device->raw_axes()[kAxisX], 350);
  EXPECT_EQ(s.buttons, 0u);
}

TEST(SpaceMouseDevice, UnplugThrowsDeviceErrorAndClosesTheTransport) {
  Rig rig;
  rig.script->reports.push_back(axes_report(1, {100, 0, 0}));
  EXPECT_NO_THROW(rig.device->exchange(Vec3::Zero()));
  rig.script->unplug_when_empty = true;
  try {
    rig.device->exchange(Vec3::Zero());
    ADD_FAILURE() << "no DeviceError after the unplug";
  } catch (const DeviceError& e) {
    EXPECT_TRUE(contains(e.what(), "unplugged")) << e.what();
  }
  EXPECT_EQ(rig.script->closes, 1);
  const int reads = rig.script->reads;
  EXPECT_THROW(rig.device->exchange(Vec3::Zero()), DeviceError);
  EXPECT_EQ(rig.script->reads, reads);  // a closed device does not touch the transport
  rig.device->close();
  rig.device.reset();
  EXPECT_EQ(rig.script->closes, 1);
}

// ---- known devices and the libusb transport on this machine ----

TEST(KnownUsbDevices, RangeEdges) {
  EXPECT_EQ(known_device_kind(0x0403, 0xcb48), DeviceKind::kNovintFalcon);
  EXPECT_EQ(known_device_kind(0x0403, 0xcb47), std::nullopt);
  EXPECT_EQ(known_device_kind(0x0403, 0xcb49), std::nullopt);
  EXPECT_EQ(known_device_kind(0x0402, 0xcb48), std::nullopt);
  EXPECT_EQ(known_device_kind(0x0404, 0xcb48), std::nullopt);

  EXPECT_EQ(known_device_kind(0x046d, 0xc602), std::nullopt);
  EXPECT_EQ(known_device_kind(0x046d, 0xc603), DeviceKind::kSpaceMouse);
  EXPECT_EQ(known_device_kind(0x046d, 0xc62b), DeviceKind::kSpaceMouse);
  EXPECT_EQ(known_device_kind(0x046d, 0xc62c), std::nullopt);
  EXPECT_EQ(known_device_kind(0x046c, 0xc610), std::nullopt);
  EXPECT_EQ(known_device_kind(0x046e, 0xc610), std::nullopt);

  EXPECT_EQ(known_device_kind(0x256f, 0xc62d), std::nullopt);
  EXPECT_EQ(known_device_kind(0x256f, 0xc62e), DeviceKind::kSpaceMouse);
  EXPECT_EQ(known_device_kind(0x256f, 0xc63a), DeviceKind::kSpaceMouse);
  EXPECT_EQ(known_device_kind(0x256f, 0xc63b), std::nullopt);
  EXPECT_EQ(known_device_kind(0x256e, 0xc630), std::nullopt);
  EXPECT_EQ(known_device_kind(0x2570, 0xc630), std::nullopt);

  // The two vendors' ranges do not leak into each other.
  EXPECT_EQ(known_device_kind(0x046d, 0xc62e), std::nullopt);
  EXPECT_EQ(known_device_kind(0x256f, 0xc603), std::nullopt);
}

TEST(KnownUsbDevices, EveryProductOfTheKnownVendors) {
  struct Range {
    std::uint16_t vendor;
    unsigned first, last;
    DeviceKind kind;
  };
  const Range ranges[] = {{0x0403, 0xcb48, 0xcb48, DeviceKind::kNovintFalcon},
                          {0x046d, 0xc603, 0xc62b, DeviceKind::kSpaceMouse},
                          {0x256f, 0xc62e, 0xc63a, DeviceKind::kSpaceMouse}};
  for (const Range& r : ranges) {
    for (unsigned product = 0; product <= 0xffff; ++product) {
      const bool inside = product >= r.first && product <= r.last;
      const auto kind = known_device_kind(r.vendor, static_cast<std::uint16_t>(product));
      ASSERT_EQ(kind.has_value(), inside) << std::hex << r.vendor << ":" << product;
      if (inside) {
        ASSERT_EQ(*kind, r.kind);
      }
    }
  }
}

TEST(KnownUsbDevices, DescriptionNamesDeviceAndPlace) {
  EXPECT_EQ(describe_usb_device({0x256f, 0xc635, 1, 7, DeviceKind::kSpaceMouse}),
            "3Dconnexion SpaceMouse (256f:c635) on bus 1, address 7");
  EXPECT_EQ(describe_usb_device({0x0403, 0xcb48, 3, 12, DeviceKind::kNovintFalcon}),
            "Novint Falcon (0403:cb48) on bus 3, address 12");
}

TEST(KnownUsbDevices, NoneArePluggedInHere) {
  std::string reason = "stale";
  std::vector<UsbDeviceInfo> devices;
  ASSERT_NO_THROW(devices = list_known_devices(&reason));
  EXPECT_TRUE(devices.empty()) << describe_usb_device(devices.front());
  EXPECT_NE(reason, "stale");  // cleared when listing worked, or says why it could not
  if (!reason.empty()) {
    EXPECT_TRUE(contains(reason, "USB")) << reason;
  }
  EXPECT_NO_THROW(list_known_devices());
}

TEST(LibusbTransport, OpeningAnAbsentFalconNamesItAndItsIds) {
  try {
    LibusbTransport::open(0x0403, 0xcb48, 0, 0x81, 0x02, false);
    ADD_FAILURE() << "opened a Falcon that is not there";
  } catch (const DeviceError& e) {
    EXPECT_TRUE(contains(e.what(), "Novint Falcon (0403:cb48)")) << e.what();
  }
}

TEST(LibusbTransport, OpeningAnUnknownAbsentDeviceNamesItsIds) {
  try {
    LibusbTransport::open(0x1234, 0xabcd, 0, 0, 0, true);
    ADD_FAILURE() << "opened a device that is not there";
  } catch (const DeviceError& e) {
    EXPECT_TRUE(contains(e.what(), "USB device 1234:abcd")) << e.what();
  }
}

TEST(SpaceMouseDevice, OpeningWhenNoneIsPluggedInNamesTheIdRanges) {
  try {
    SpaceMouseDevice::open(kTick);
    ADD_FAILURE() << "opened a SpaceMouse that is not there";
  } catch (const DeviceError& e) {
    const std::string m = e.what();
    EXPECT_TRUE(contains(m, "3Dconnexion SpaceMouse")) << m;
    EXPECT_TRUE(contains(m, "046d:c603-c62b")) << m;
    EXPECT_TRUE(contains(m, "256f:c62e-c63a")) << m;
  }
}

}  // namespace
}  // namespace shotpaint::haptics
