#include "shotpaint/haptics/falcon_device.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "haptics/mock_transport.h"

namespace shotpaint::haptics {
namespace {

namespace fs = std::filesystem;
using test::ControlRequest;
using test::MockTransport;
using test::UnplugMode;

// A small Falcon behind the mock: the TMS320 boot loader (probe, autobaud,
// byte echo) and then the Novint firmware (one reply frame per command).
struct FalconEmulator {
  enum class Stage { kBoot, kAutobaud, kLoading, kRunning };
  Stage stage = Stage::kBoot;
  std::size_t firmware_size = 0;
  std::size_t loaded = 0;
  int probes_to_ignore = 0;
  bool leading_zero = false;
  std::optional<std::size_t> corrupt_echo_at;
  std::optional<std::size_t> stop_echo_at;
  bool answer_frames = true;
  int frames_before_homed = 0;
  std::function<Vec3(int frame)> path = [](int) { return Vec3::Zero(); };
  std::uint8_t buttons = 0;
  std::vector<FalconCommand> commands;  // decoded frames from the host

  void attach(MockTransport& mock) {
    mock.on_write(
        [this](std::span<const std::uint8_t> bytes, MockTransport& m) { handle(bytes, m); });
  }

  void handle(std::span<const std::uint8_t> bytes, MockTransport& mock) {
    const std::vector<std::uint8_t> data(bytes.begin(), bytes.end());
    switch (stage) {
      case Stage::kBoot:
        if (data == std::vector<std::uint8_t>{0x0A, 0x43, 0x0D}) {
          if (probes_to_ignore > 0) {
            --probes_to_ignore;
            return;
          }
          std::vector<std::uint8_t> answer = {0x0A, 0x44, 0x2C, 0x0D};
          if (leading_zero) answer.insert(answer.begin(), 0x00);
          mock.queue_payload(answer);
          stage = Stage::kAutobaud;
        }
        return;
      case Stage::kAutobaud:
        if (data == std::vector<std::uint8_t>{0x41}) {
          mock.queue_payload(data);
          stage = Stage::kLoading;
        }
        return;
      case Stage::kLoading: {
        std::vector<std::uint8_t> echo;
        for (std::uint8_t b : data) {
          if (stop_echo_at && loaded >= *stop_echo_at) break;
          echo.push_back(corrupt_echo_at && loaded == *corrupt_echo_at ? b ^ 0x5A : b);
          ++loaded;
        }
        // An echo may come back in two pieces.
        const std::size_t half = echo.size() / 2;
        mock.queue_payload(std::span<const std::uint8_t>(echo.data(), half));
        mock.queue_payload(std::span<const std::uint8_t>(echo.data() + half, echo.size() - half));
        if (loaded >= firmware_size) stage = Stage::kRunning;
        return;
      }
      case Stage::kRunning: {
        if (data.size() != kFalconFrameBytes) return;
        FalconCommand command;
        if (!decode_command(std::span<const std::uint8_t, kFalconFrameBytes>(data.data(), 16),
                            command)
                 .ok()) {
          return;
        }
        const int frame = static_cast<int>(commands.size());
        commands.push_back(command);
        if (!answer_frames) return;
        FalconReply reply;
        reply.homed = frame >= frames_before_homed ? 7 : (frame % 3);
        reply.buttons = buttons;
        FalconAngles angles;
        if (falcon_inverse_kinematics(path(frame), angles)) {
          for (int i = 0; i < 3; ++i) {
            reply.encoder[i] =
                static_cast<std::int16_t>(std::lround(falcon_count_from_angle(angles[i])));
          }
        }
        mock.queue_payload(encode_reply(reply));
        return;
      }
    }
  }
};

// A synthetic 8-bit boot table: key, 8 reserved words, entry point, a
// 100-word block, a 3-word block and the end block: 242 bytes.
std::vector<std::uint8_t> boot_table() {
  std::vector<std::uint8_t> fw = {0xAA, 0x08};
  fw.insert(fw.end(), 16, 0x00);
  fw.insert(fw.end(), {0x3F, 0x00, 0x00, 0x80});
  fw.insert(fw.end(), {100, 0, 0x3F, 0x00, 0x00, 0x90});
  for (int i = 0; i < 200; ++i) fw.push_back(static_cast<std::uint8_t>(i * 7 + 3));
  fw.insert(fw.end(), {3, 0, 0x3F, 0x00, 0x00, 0x80, 0x01, 0x02, 0x03, 0x04, 0x05, 0x06});
  fw.insert(fw.end(), {0, 0});
  return fw;
}

// In a folder of the running test's own: ctest runs the tests of this file
// in parallel, and one test rewriting another's firmware file while it is
// being read made it look empty.
fs::path write_scratch(const std::string& name, const std::vector<std::uint8_t>& bytes) {
  const fs::path dir = fs::path(SHOTPAINT_TEST_TMP) / "falcon" /
                       ::testing::UnitTest::GetInstance()->current_test_info()->name();
  fs::create_directories(dir);
  const fs::path path = dir / name;
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(bytes.data()),
             static_cast<std::streamsize>(bytes.size()));
  return path;
}

struct Rig {
  std::unique_ptr<MockTransport> owned = std::make_unique<MockTransport>();
  MockTransport* mock = owned.get();  // outlives the device
  FalconEmulator emulator;
  FalconOptions options;
  std::vector<std::uint8_t> firmware = boot_table();

  explicit Rig(const std::string& name = "firmware.bin") {
    options.firmware_path = write_scratch(name, firmware);
    options.bootloader_attempts = 3;
    emulator.firmware_size = firmware.size();
    emulator.attach(*mock);
  }
  std::unique_ptr<FalconDevice> open() {
    return std::make_unique<FalconDevice>(mock->handle(), options);
  }
};

// Opening must fail with a DeviceError whose message holds every piece.
void expect_open_error(Rig& rig, const std::vector<std::string>& mentions) {
  try {
    rig.open();
    ADD_FAILURE() << "no DeviceError";
  } catch (const DeviceError& e) {
    for (const std::string& m : mentions) {
      EXPECT_NE(std::string(e.what()).find(m), std::string::npos) << e.what() << "\nmissing: " << m;
    }
  }
}

FalconCommand decoded(const std::vector<std::uint8_t>& frame) {
  FalconCommand command;
  EXPECT_EQ(frame.size(), kFalconFrameBytes);
  EXPECT_TRUE(
      decode_command(std::span<const std::uint8_t, kFalconFrameBytes>(frame.data(), 16), command)
          .ok());
  return command;
}

// Exchanges zero force until the device reports ready.
DeviceState home(FalconDevice& device, int limit = 20) {
  DeviceState state = device.exchange(Vec3::Zero());
  for (int i = 1; i < limit && !state.ready; ++i) state = device.exchange(Vec3::Zero());
  EXPECT_TRUE(state.ready);
  return state;
}

TEST(FalconDeviceTest, HandshakeFollowsTheDocumentedSequence) {
  Rig rig;
  auto device = rig.open();
  constexpr std::uint8_t T = 0x40;
  const std::vector<ControlRequest> expected = {
      {T, 0x00, 0x0000, 0},  // reset
      {T, 0x00, 0x0001, 0},  // purge RX
      {T, 0x00, 0x0002, 0},  // purge TX
      {T, 0x09, 16, 0},      // latency 16 ms
      {T, 0x03, 0x4138, 0},  // 9600 baud
      {T, 0x04, 0x0008, 0},  // 8N1
      {T, 0x02, 0x0000, 0},  // no flow control
      {T, 0x01, 0x0200, 0},  // RTS low
      {T, 0x01, 0x0100, 0},  // DTR low
      {T, 0x01, 0x0101, 0},  // DTR high
      {T, 0x01, 0x0100, 0},  // DTR low (after the probe)
      {T, 0x03, 0x0015, 0},  // 140 kbaud
      {T, 0x09, 1, 0},       // latency 1 ms
      {T, 0x03, 0x0002, 0},  // ~1.5 Mbaud
      {T, 0x00, 0x0001, 0},  // purge RX
      {T, 0x00, 0x0002, 0},  // purge TX
  };
  EXPECT_EQ(rig.mock->controls(), expected);

  const auto& writes = rig.mock->writes();
  ASSERT_GE(writes.size(), 7u);
  EXPECT_EQ(writes[0], (std::vector<std::uint8_t>{0x0A, 0x43, 0x0D}));
  EXPECT_EQ(writes[1], (std::vector<std::uint8_t>{0x41}));
  std::vector<std::uint8_t> streamed;
  for (std::size_t i = 2; i < 6; ++i) {
    EXPECT_EQ(writes[i].size(), i < 5 ? 62u : 242u - 3 * 62u) << i;
    streamed.insert(streamed.end(), writes[i].begin(), writes[i].end());
  }
  EXPECT_EQ(streamed, rig.firmware);
  // Then the firmware is confirmed with an idle frame, homing bit set.
  const FalconCommand idle = decoded(writes[6]);
  EXPECT_TRUE(idle.homing_mode);
  EXPECT_EQ(idle.motor, (std::array<std::int16_t, 3>{}));

  const DeviceCapabilities& caps = device->capabilities();
  EXPECT_EQ(caps.name, "Novint Falcon");
  EXPECT_TRUE(caps.force_output);
  EXPECT_DOUBLE_EQ(caps.max_force_n, 8.0);
  EXPECT_DOUBLE_EQ(caps.max_stiffness_n_per_m, 3000.0);
  EXPECT_DOUBLE_EQ(caps.max_damping_ns_per_m, 20.0);
  EXPECT_DOUBLE_EQ(caps.workspace_radius_m, 0.04);
}

TEST(FalconDeviceTest, ProbeIsRetriedAndMayCarryALeadingZero) {
  Rig rig;
  rig.emulator.probes_to_ignore = 2;
  rig.emulator.leading_zero = true;
  auto device = rig.open();
  const auto& writes = rig.mock->writes();
  ASSERT_GE(writes.size(), 4u);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(writes[i], (std::vector<std::uint8_t>{0x0A, 0x43, 0x0D}));
  EXPECT_EQ(writes[3], (std::vector<std::uint8_t>{0x41}));
}

TEST(FalconDeviceTest, SilentBootLoader) {
  Rig rig;
  rig.emulator.probes_to_ignore = 100;
  expect_open_error(rig, {"boot loader", "0A 43 0D", "3 tries", "power"});
  EXPECT_EQ(rig.mock->close_count(), 1);
}

TEST(FalconDeviceTest, FirmwareEchoMismatch) {
  Rig rig;
  rig.emulator.corrupt_echo_at = 100;
  const std::uint8_t sent = rig.firmware[100];
  char bytes[64];
  std::snprintf(bytes, sizeof bytes, "sent 0x%02X, device echoed 0x%02X", sent, sent ^ 0x5A);
  expect_open_error(rig, {"echo mismatch at byte offset 100", bytes, "firmware.bin"});
  EXPECT_EQ(rig.mock->close_count(), 1);
  // Nothing was sent after the chunk holding the bad byte.
  EXPECT_EQ(rig.mock->writes().size(), 2u + 2u);
}

TEST(FalconDeviceTest, FirmwareEchoStops) {
  Rig rig;
  rig.emulator.stop_echo_at = 130;
  expect_open_error(rig, {"no echo from byte offset 130", "chunk at offset 124"});
}

TEST(FalconDeviceTest, UnplugDuringFirmwareUpload) {
  Rig rig;
  // 10 set-up requests, probe and its read, 2 requests, 'A' and its read,
  // chunk 0 and its two echo reads, chunk 1: the next read fails.
  rig.mock->unplug_after(20, UnplugMode::kThrow);
  expect_open_error(rig, {"firmware.bin", "transfer failed at byte offset 62", "unplugged"});
  EXPECT_EQ(rig.mock->close_count(), 1);
}

TEST(FalconDeviceTest, ShortFirmwareFile) {
  Rig rig("short.bin");
  std::vector<std::uint8_t> cut(rig.firmware.begin(), rig.firmware.begin() + 150);
  rig.options.firmware_path = write_scratch("short.bin", cut);
  expect_open_error(rig, {"short.bin", "file is short", "block at byte offset 22",
                          "declares 100 words", "the file has 150 bytes"});
  EXPECT_TRUE(rig.mock->controls().empty()) << "the device is touched before the file is checked";

  Rig no_end("no_end.bin");
  std::vector<std::uint8_t> open_table(no_end.firmware.begin(), no_end.firmware.end() - 2);
  no_end.options.firmware_path = write_scratch("no_end.bin", open_table);
  expect_open_error(no_end, {"ends at byte offset 240", "no end-of-table block"});

  Rig tiny("tiny.bin");
  tiny.options.firmware_path = write_scratch("tiny.bin", {0xAA, 0x08, 0, 0});
  expect_open_error(tiny, {"too short (4 bytes)"});

  Rig empty("empty.bin");
  empty.options.firmware_path = write_scratch("empty.bin", {});
  expect_open_error(empty, {"empty.bin", "file is empty"});

  Rig key("key.bin");
  std::vector<std::uint8_t> wrong = key.firmware;
  wrong[0] = 0x10;
  wrong[1] = 0xAA;
  key.options.firmware_path = write_scratch("key.bin", wrong);
  expect_open_error(key, {"byte offset 0 holds 10 AA", "boot key AA 08"});
}

TEST(FalconDeviceTest, MissingFirmwareFile) {
  Rig rig;
  rig.options.firmware_path = fs::path(SHOTPAINT_TEST_TMP) / "falcon" / "no_such_firmware.bin";
  expect_open_error(rig, {"no_such_firmware.bin", "cannot open", "No such file"});
  EXPECT_TRUE(rig.mock->controls().empty());
  EXPECT_EQ(rig.mock->close_count(), 1);

  Rig dir;
  dir.options.firmware_path = fs::path(SHOTPAINT_TEST_TMP) / "falcon";
  expect_open_error(dir, {"is a directory"});

  Rig none;
  none.options.firmware_path.clear();
  expect_open_error(none, {"no firmware file given", "cannot be bundled"});
}

TEST(FalconDeviceTest, RefusedControlRequest) {
  Rig rig;
  rig.mock->fail_control_at(3);
  expect_open_error(rig, {"FTDI request 0x09 (value 0x0010)", "refused"});
}

TEST(FalconDeviceTest, FirmwareThatNeverAnswers) {
  Rig rig;
  rig.emulator.answer_frames = false;
  rig.options.confirm_exchanges = 5;
  expect_open_error(rig, {"sent no valid frame in 5 exchanges", "firmware.bin"});
}

TEST(FalconDeviceTest, NoForceBeforeHoming) {
  Rig rig;
  rig.emulator.frames_before_homed = 6;
  rig.emulator.path = [](int) { return Vec3(0.01, 0.0, 0.005); };
  auto device = rig.open();
  const Vec3 push(0, 0, 5.0);
  int ready_at = -1;
  for (int tick = 0; tick < 10; ++tick) {
    const DeviceState state = device->exchange(push);
    if (state.ready && ready_at < 0) ready_at = tick;
    if (!state.ready) {
      EXPECT_EQ(state.position_m, Vec3::Zero());
      EXPECT_EQ(state.velocity_m_s, Vec3::Zero());
    } else {
      EXPECT_NEAR((state.position_m - Vec3(0.01, 0.0, 0.005)).norm(), 0.0, 1e-4);
    }
  }
  // The open sent frame 0; ticks 0-4 answered frames 1-5 (not homed).
  EXPECT_EQ(ready_at, 5);
  const auto& commands = rig.emulator.commands;
  ASSERT_EQ(commands.size(), 11u);
  for (std::size_t i = 0; i < commands.size(); ++i) {
    EXPECT_TRUE(commands[i].homing_mode) << i;
    const bool zero = commands[i].motor == std::array<std::int16_t, 3>{};
    // Command i+1 goes out on tick i, built from what tick i-1 returned.
    EXPECT_EQ(zero, i <= 6u) << "command " << i;
    EXPECT_EQ(commands[i].leds, i <= 6u ? kFalconLedRed : kFalconLedGreen) << i;
  }
}

TEST(FalconDeviceTest, ForcesAreClampedAndNaNBecomesZero) {
  Rig rig;
  rig.emulator.path = [](int) { return Vec3(-0.005, 0.01, 0.0); };
  auto device = rig.open();
  const DeviceState state = home(*device);
  device->exchange(Vec3(std::nan(""), 1.0, 0.0));
  device->exchange(Vec3(0, 0, 100.0));
  const auto& commands = rig.emulator.commands;
  EXPECT_EQ(commands[commands.size() - 2].motor, (std::array<std::int16_t, 3>{}));
  const auto clamped = falcon_motor_commands(state.position_m, Vec3(0, 0, 8.0));
  EXPECT_EQ(commands.back().motor, clamped);
  EXPECT_NE(clamped, (std::array<std::int16_t, 3>{}));
}

TEST(FalconDeviceTest, VelocityIsTheTickDifference) {
  Rig rig;
  rig.options.tick_period_s = 0.002;
  rig.emulator.path = [](int frame) { return Vec3(0.0002 * frame, -0.0001 * frame, 0.0); };
  auto device = rig.open();
  std::vector<DeviceState> states = {home(*device)};
  EXPECT_EQ(states[0].velocity_m_s, Vec3::Zero());  // no previous position yet
  for (int i = 0; i < 8; ++i) states.push_back(device->exchange(Vec3::Zero()));
  for (std::size_t k = 1; k < states.size(); ++k) {
    const Vec3 difference = (states[k].position_m - states[k - 1].position_m) / 0.002;
    EXPECT_LT((states[k].velocity_m_s - difference).norm(), 1e-9) << k;
  }
  // 0.2 mm and -0.1 mm per 2 ms tick on average, within the encoder's resolution.
  const Vec3 mean = (states.back().position_m - states.front().position_m) / (8 * 0.002);
  EXPECT_NEAR(mean.x(), 0.1, 0.01);
  EXPECT_NEAR(mean.y(), -0.05, 0.01);
  EXPECT_NEAR(mean.z(), 0.0, 0.01);
}

TEST(FalconDeviceTest, UnplugMidSessionThrows) {
  Rig rig;
  auto device = rig.open();
  home(*device);
  rig.mock->unplug_after(3, UnplugMode::kThrow);
  try {
    for (int i = 0; i < 10; ++i) device->exchange(Vec3(0, 0, 1.0));
    ADD_FAILURE() << "no DeviceError after the unplug";
  } catch (const DeviceError& e) {
    EXPECT_NE(std::string(e.what()).find("stopped answering"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("unplugged"), std::string::npos) << e.what();
  }
  device->close();
  device->close();
  EXPECT_EQ(rig.mock->close_count(), 1);
  EXPECT_THROW(device->exchange(Vec3::Zero()), DeviceError);
}

TEST(FalconDeviceTest, SilentDeviceThrowsAfterTheLimit) {
  Rig rig;
  rig.options.max_silent_exchanges = 5;
  rig.emulator.path = [](int) { return Vec3(0.0, 0.01, 0.0); };
  auto device = rig.open();
  const DeviceState homed = home(*device);
  rig.mock->unplug_after(0, UnplugMode::kSilent);
  for (int i = 0; i < 4; ++i) {
    const DeviceState state = device->exchange(Vec3::Zero());
    EXPECT_TRUE(state.ready);
    EXPECT_EQ(state.position_m, homed.position_m);  // held
    EXPECT_EQ(state.velocity_m_s, Vec3::Zero());
  }
  try {
    device->exchange(Vec3::Zero());
    ADD_FAILURE() << "no DeviceError";
  } catch (const DeviceError& e) {
    EXPECT_NE(std::string(e.what()).find("stopped answering: no reply frame in 5 consecutive"),
              std::string::npos)
        << e.what();
  }
}

TEST(FalconDeviceTest, CloseSendsZeroForceThenReleases) {
  Rig rig;
  auto device = rig.open();
  home(*device);
  device->exchange(Vec3(0, 3.0, 0));
  device->close();
  EXPECT_EQ(rig.mock->close_count(), 1);
  const FalconCommand last = decoded(rig.mock->writes().back());
  EXPECT_EQ(last.motor, (std::array<std::int16_t, 3>{}));
  device.reset();  // the destructor does not close twice
  EXPECT_EQ(rig.mock->close_count(), 1);
}

// Replies recorded after the firmware was loaded: two frames while homing,
// then four positions; a status-only packet, a reply split over two reads,
// and garbage before a frame. Encoder counts were made from the positions
// (10, -5, 20), (10.2, -4.9, 20.3), (-20, 15, -10) and (0, 0, 0) mm; the
// expected positions are the forward kinematics of those counts, computed
// independently.
constexpr const char* kSessionTrace = R"(
# homing: no axis, then two axes
in 31 60 3c 46 47 41 41 47 44 50 50 50 43 42 41 41 41 3e
in 31 60 3c 45 43 4b 50 41 4c 45 41 4f 42 41 41 71 41 3e
# homed
in 31 60 3c 49 50 50 50 46 4e 4f 50 49 4d 50 50 b1 41 3e
in 31 60
in 31 60 3c 4f 50 50 50 4a 4e
in 31 60 4f 50 43 4e 50 50 b1 41 3e
in 31 60 00 ff 3e 3c 43 4b 4c 50 4f 41 50 50 4f 4f 4d 50 b2 41 3e
in 31 60 3c 50 4d 4e 50 50 4d 4e 50 50 4d 4e 50 b9 41 3e
)";

TEST(FalconDeviceTest, ReplayedTraceGivesTheRecordedPositions) {
  Rig rig;
  auto device = rig.open();
  rig.mock->on_write(nullptr);
  rig.mock->replay(test::parse_trace(kSessionTrace));
  ASSERT_EQ(rig.mock->pending_in(), 8u);
  const std::size_t writes_before = rig.mock->writes().size();

  const Vec3 expected[] = {
      {0.009984794761, -0.005012187363, 0.019995073595},
      {0.010204113460, -0.004927963451, 0.020294199975},
      {-0.019980609943, 0.015000610848, -0.009990356900},
      {0.000000000000, 0.000000000000, -0.000007966288},
  };
  const std::uint32_t buttons[] = {0, 0, 1, 8};
  EXPECT_FALSE(device->exchange(Vec3::Zero()).ready);
  EXPECT_FALSE(device->exchange(Vec3::Zero()).ready);
  const Vec3 force(0.0, 0.0, 2.0);
  for (int k = 0; k < 4; ++k) {
    const DeviceState state = device->exchange(force);
    ASSERT_TRUE(state.ready) << k;
    EXPECT_LT((state.position_m - expected[k]).norm(), 1e-9)
        << k << ": " << state.position_m.transpose();
    EXPECT_EQ(state.buttons, buttons[k]) << k;
    if (k == 1) {
      EXPECT_LT((state.velocity_m_s - (expected[1] - expected[0]) / 0.001).norm(), 1e-6);
    }
  }
  EXPECT_EQ(rig.mock->pending_in(), 0u);
  EXPECT_EQ(device->reader().rejected(), 0u);
  EXPECT_GT(device->reader().skipped_bytes(), 0u);  // the garbage

  // One command per exchange; force only once the first position was known.
  const auto& writes = rig.mock->writes();
  ASSERT_EQ(writes.size() - writes_before, 6u);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(decoded(writes[writes_before + k]).motor, (std::array<std::int16_t, 3>{})) << k;
  }
  for (std::size_t k = 3; k < 6; ++k) {
    EXPECT_EQ(decoded(writes[writes_before + k]).motor,
              falcon_motor_commands(expected[k - 3], force))
        << k;
  }
}

TEST(MockTransportTest, TraceTextRoundTripAndErrors) {
  const test::PacketTrace trace = test::parse_trace("in 31 60 3c # comment\n\nout 41\n");
  ASSERT_EQ(trace.size(), 2u);
  EXPECT_TRUE(trace[0].in);
  EXPECT_EQ(trace[0].bytes, (std::vector<std::uint8_t>{0x31, 0x60, 0x3C}));
  EXPECT_FALSE(trace[1].in);
  EXPECT_EQ(test::format_trace(trace), "in 31 60 3c\nout 41\n");
  EXPECT_THROW(test::parse_trace("in 3g\n"), std::invalid_argument);
  EXPECT_THROW(test::parse_trace("sideways 00\n"), std::invalid_argument);
  const std::vector<std::uint8_t> payload(130, 0x41);
  EXPECT_EQ(test::ftdi_wrap(payload).size(), 130u + 3 * 2u);
}

}  // namespace
}  // namespace shotpaint::haptics
