#include "shotpaint/haptics/falcon_protocol.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

namespace shotpaint::haptics {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

std::vector<std::uint8_t> bytes_of(const FalconFrame& f) { return {f.begin(), f.end()}; }

// Central differences of the forward kinematics, column k = dp/dtheta_k.
Eigen::Matrix3d finite_difference_jacobian(const Vec3& position) {
  FalconAngles angles;
  EXPECT_TRUE(falcon_inverse_kinematics(position, angles));
  Eigen::Matrix3d j;
  const double h = 1e-6;
  for (int k = 0; k < 3; ++k) {
    FalconAngles plus = angles, minus = angles;
    plus[k] += h;
    minus[k] -= h;
    Vec3 p_plus, p_minus;
    EXPECT_TRUE(falcon_forward_kinematics(plus, position, p_plus));
    EXPECT_TRUE(falcon_forward_kinematics(minus, position, p_minus));
    j.col(k) = (p_plus - p_minus) / (2.0 * h);
  }
  return j;
}

std::vector<Vec3> workspace_grid(double step) {
  std::vector<Vec3> points;
  const int n = static_cast<int>(std::floor(0.04 / step + 1e-9));
  for (int i = -n; i <= n; ++i) {
    for (int j = -n; j <= n; ++j) {
      for (int k = -n; k <= n; ++k) {
        const Vec3 p(i * step, j * step, k * step);
        if (p.norm() <= 0.04 + 1e-12) points.push_back(p);
      }
    }
  }
  return points;
}

// ---- frames ---------------------------------------------------------------

TEST(FalconFrameTest, IdleCommandIsPrintable) {
  FalconCommand idle;
  idle.homing_mode = true;
  // '<', twelve 'A' nibbles, homing bit 'B', 'A', '>'.
  const std::vector<std::uint8_t> expected = {0x3C, 0x41, 0x41, 0x41, 0x41, 0x41, 0x41, 0x41,
                                              0x41, 0x41, 0x41, 0x41, 0x41, 0x42, 0x41, 0x3E};
  EXPECT_EQ(bytes_of(encode_command(idle)), expected);
  idle.homing_mode = false;
  EXPECT_EQ(encode_command(idle)[13], 0x41);
}

TEST(FalconFrameTest, MotorValuesGoOutLeastSignificantNibbleFirst) {
  FalconCommand command;
  command.motor = {0x1234, -1447, -1};
  command.homing_mode = true;
  command.leds = kFalconLedRed | kFalconLedGreen;
  const FalconFrame f = encode_command(command);
  // 0x1234 -> nibbles 4 3 2 1.
  EXPECT_EQ(f[1], 0x45);
  EXPECT_EQ(f[2], 0x44);
  EXPECT_EQ(f[3], 0x43);
  EXPECT_EQ(f[4], 0x42);
  // The firmware notes' example: -1447 = 0xFA59 travels as 4A 46 4B 50.
  EXPECT_EQ(f[5], 0x4A);
  EXPECT_EQ(f[6], 0x46);
  EXPECT_EQ(f[7], 0x4B);
  EXPECT_EQ(f[8], 0x50);
  for (int i = 9; i <= 12; ++i) EXPECT_EQ(f[i], 0x50) << i;  // -1 = FFFF
  EXPECT_EQ(f[13], 0x41 + (0x08 | 0x02 | 0x01));
  EXPECT_EQ(f[14], 0x41);
}

TEST(FalconFrameTest, CommandRoundTrip) {
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> value(-32768, 32767), leds(0, 7);
  for (int trial = 0; trial < 500; ++trial) {
    FalconCommand in;
    in.motor = {static_cast<std::int16_t>(value(rng)), static_cast<std::int16_t>(value(rng)),
                static_cast<std::int16_t>(value(rng))};
    if (trial == 0) in.motor = {-32768, 32767, 0};
    in.homing_mode = trial % 2 == 0;
    in.leds = static_cast<std::uint8_t>(leds(rng) << 1);
    const FalconFrame f = encode_command(in);
    for (std::size_t i = 1; i < 15; ++i) {
      ASSERT_GE(f[i], 0x41);
      ASSERT_LE(f[i], 0x50);
    }
    FalconCommand out;
    ASSERT_TRUE(decode_command(f, out).ok());
    EXPECT_EQ(out.motor, in.motor);
    EXPECT_EQ(out.homing_mode, in.homing_mode);
    EXPECT_EQ(out.leds, in.leds);
  }
}

TEST(FalconFrameTest, ReplyRoundTripAndStatusByte) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> value(-32768, 32767);
  for (int homed = 0; homed < 8; ++homed) {
    for (int buttons = 0; buttons < 16; ++buttons) {
      FalconReply in;
      in.encoder = {static_cast<std::int16_t>(value(rng)), static_cast<std::int16_t>(value(rng)),
                    static_cast<std::int16_t>(value(rng))};
      in.homed = static_cast<std::uint8_t>(homed);
      in.buttons = static_cast<std::uint8_t>(buttons);
      const FalconFrame f = encode_reply(in);
      EXPECT_EQ(f[13], 0x41 + (homed << 4 | buttons));
      FalconReply out;
      ASSERT_TRUE(decode_reply(f, out).ok());
      EXPECT_EQ(out.encoder, in.encoder);
      EXPECT_EQ(out.homed, homed);
      EXPECT_EQ(out.buttons, buttons);
      EXPECT_EQ(out.all_homed(), homed == 7);
    }
  }
  // All homed, no button: 0x41 + 0x70.
  FalconReply homed;
  homed.homed = 7;
  EXPECT_EQ(encode_reply(homed)[13], 0xB1);
}

TEST(FalconFrameTest, MalformedFramesSayWhy) {
  FalconReply reply;
  reply.encoder = {1, 2, 3};
  const FalconFrame good = encode_reply(reply);

  FalconFrame f = good;
  f[0] = 0x00;
  FalconReply out;
  FrameCheck check = decode_reply(f, out);
  EXPECT_EQ(check.error, FrameError::kBadStart);
  EXPECT_NE(describe(check).find("byte 0"), std::string::npos) << describe(check);

  f = good;
  f[15] = 0x41;
  check = decode_reply(f, out);
  EXPECT_EQ(check.error, FrameError::kBadEnd);
  EXPECT_EQ(check.byte, 15u);

  f = good;
  f[5] = 0x30;
  out.encoder = {9, 9, 9};
  check = decode_reply(f, out);
  EXPECT_EQ(check.error, FrameError::kBadDigit);
  EXPECT_EQ(check.byte, 5u);
  EXPECT_EQ(describe(check), "byte 5 is 0x30, not a nibble digit 0x41..0x50");
  EXPECT_EQ(out.encoder[0], 9) << "a rejected frame must not overwrite the reply";

  for (std::uint8_t status : {std::uint8_t{0x40}, std::uint8_t{0xC1}}) {
    f = good;
    f[13] = status;
    check = decode_reply(f, out);
    EXPECT_EQ(check.error, FrameError::kBadStatus);
    EXPECT_EQ(check.byte, 13u);
  }
  // A host frame carries a nibble in byte 13 as well.
  FalconCommand command;
  f = encode_command(command);
  f[13] = 0x51;
  EXPECT_EQ(decode_command(f, command).error, FrameError::kBadStatus);
  EXPECT_EQ(describe(FrameCheck{}), "frame is valid");
}

TEST(FalconFrameReaderTest, ResynchronisesOnGarbageAndStrayStarts) {
  FalconReply a, b, c, d;
  a.encoder = {11, 12, 13};
  b.encoder = {-100, 200, -300};
  b.homed = 7;
  c.encoder = {5, 5, 5};
  d.encoder = {32767, -32768, 0};
  d.homed = 5;
  d.buttons = 9;
  const FalconFrame fa = encode_reply(a), fb = encode_reply(b), fd = encode_reply(d);
  FalconFrame fc = encode_reply(c);
  fc[6] = 0x20;  // corrupted digit

  std::vector<std::uint8_t> stream(fa.begin() + 7, fa.end());  // starts mid-frame
  stream.insert(stream.end(), {0x00, 0xFF, 0x3E});             // garbage, a stray '>'
  stream.push_back(0x3C);                                      // a stray '<'
  stream.insert(stream.end(), fb.begin(), fb.end());
  stream.insert(stream.end(), fc.begin(), fc.end());
  stream.insert(stream.end(), fd.begin(), fd.end());

  for (bool byte_by_byte : {false, true}) {
    FalconFrameReader reader;
    std::size_t completed = 0;
    std::vector<FalconReply> seen;
    if (byte_by_byte) {
      for (std::uint8_t byte : stream) {
        if (reader.feed(std::span<const std::uint8_t>(&byte, 1))) seen.push_back(reader.latest());
      }
      completed = seen.size();
    } else {
      completed = reader.feed(stream);
    }
    EXPECT_EQ(completed, 2u);
    EXPECT_EQ(reader.frames(), 2u);
    EXPECT_EQ(reader.rejected(), 2u);  // the stray '<' candidate and the corrupted frame
    EXPECT_EQ(reader.last_rejection().error, FrameError::kBadDigit);
    EXPECT_EQ(reader.last_rejection().byte, 6u);
    EXPECT_EQ(reader.latest().encoder, d.encoder);
    EXPECT_EQ(reader.latest().homed, 5);
    EXPECT_EQ(reader.latest().buttons, 9);
    if (byte_by_byte) {
      ASSERT_EQ(seen.size(), 2u);
      EXPECT_EQ(seen[0].encoder, b.encoder);
    }
  }
}

TEST(FalconFrameReaderTest, FrameSplitAcrossFeeds) {
  FalconReply r;
  r.encoder = {-8, -299, -56};
  r.homed = 7;
  const FalconFrame f = encode_reply(r);
  FalconFrameReader reader;
  EXPECT_EQ(reader.feed(std::span<const std::uint8_t>(f.data(), 7)), 0u);
  EXPECT_EQ(reader.feed(std::span<const std::uint8_t>(f.data() + 7, 9)), 1u);
  EXPECT_EQ(reader.latest().encoder, r.encoder);
  reader.clear();
  EXPECT_EQ(reader.frames(), 0u);
  EXPECT_EQ(reader.feed(std::span<const std::uint8_t>(f.data() + 3, 13)), 0u);
  EXPECT_EQ(reader.skipped_bytes(), 13u);
}

TEST(FtdiStatusTest, StripsTwoBytesPerPacket) {
  std::vector<std::uint8_t> payload(129);
  for (std::size_t i = 0; i < payload.size(); ++i) payload[i] = static_cast<std::uint8_t>(i);
  std::vector<std::uint8_t> raw;
  std::size_t next = 0;
  for (std::size_t piece : {62u, 62u, 5u}) {
    raw.push_back(0x31);
    raw.push_back(0x60);
    for (std::size_t k = 0; k < piece; ++k) raw.push_back(payload[next++]);
  }
  ASSERT_EQ(raw.size(), 64u + 64u + 7u);
  std::vector<std::uint8_t> out(raw.size());
  const std::size_t n = strip_ftdi_status(raw, out);
  out.resize(n);
  EXPECT_EQ(out, payload);
  const std::uint8_t status_only[] = {0x31, 0x60};
  EXPECT_EQ(strip_ftdi_status(status_only, out), 0u);
}

// ---- kinematics -------------------------------------------------------------

TEST(FalconKinematicsTest, EncoderScale) {
  EXPECT_DOUBLE_EQ(falcon_angle_from_count(0), 35.0 * kDeg);
  // One arm turn is 1280 counts per motor turn times the drum ratio 110 / 14.25.
  const double counts_per_arm_turn = 1280.0 * 0.110 / 0.01425;
  EXPECT_NEAR(falcon_count_from_angle(35.0 * kDeg + 2.0 * std::numbers::pi), counts_per_arm_turn,
              1e-9);
  EXPECT_NEAR(falcon_angle_from_count(1000) - falcon_angle_from_count(0),
              1000.0 * 2.0 * std::numbers::pi / counts_per_arm_turn, 1e-15);
  const FalconAngles angles = falcon_angles_from_encoders({-561, 0, 561});
  EXPECT_NEAR(angles[0] + angles[2], 70.0 * kDeg, 1e-15);
}

// Reference angles from the tangent-half-angle form of Stamper's inverse
// kinematics (libnifalcon's formulation), evaluated independently.
TEST(FalconKinematicsTest, KnownInversePoints) {
  struct Case {
    Vec3 p;
    std::array<double, 3> deg;
  };
  const Case cases[] = {
      {Vec3(0, 0, 0), {14.566585191241625, 14.566585191241625, 14.566585191241625}},
      {Vec3(0.03, 0, 0), {23.720733732698825, -1.9820056834100908, 33.049674219399336}},
      {Vec3(0, 0.03, -0.02), {-24.525659935837197, 10.124191097879486, 19.061996922634684}},
      {Vec3(0.02, -0.02, 0.03), {53.20719234435011, 26.9420993641947, 42.372811671550984}},
      {Vec3(0, 0, -0.035), {-21.19673399556429, -21.19673399556429, -21.19673399556429}},
      {Vec3(0, 0, 0.065), {72.22533334214314, 72.22533334214314, 72.22533334214314}},
  };
  for (const Case& c : cases) {
    FalconAngles angles;
    ASSERT_TRUE(falcon_inverse_kinematics(c.p, angles)) << c.p.transpose();
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(angles[i] / kDeg, c.deg[i], 1e-9) << c.p.transpose();
  }
  FalconAngles angles;
  EXPECT_FALSE(falcon_inverse_kinematics(Vec3(0, 0, 0.5), angles));
  EXPECT_FALSE(falcon_inverse_kinematics(Vec3(0.3, 0, 0), angles));
  EXPECT_FALSE(falcon_inverse_kinematics(Vec3(std::nan(""), 0, 0), angles));
}

TEST(FalconKinematicsTest, EqualAnglesLieOnTheAxis) {
  // Three legs 120 degrees apart: equal angles put the effector on z.
  for (double deg : {0.0, 14.566585191241625, 35.0, 60.0}) {
    const FalconAngles angles = FalconAngles::Constant(deg * kDeg);
    Vec3 p;
    ASSERT_TRUE(falcon_forward_kinematics(angles, Vec3::Zero(), p)) << deg;
    EXPECT_NEAR(p.x(), 0.0, 1e-12);
    EXPECT_NEAR(p.y(), 0.0, 1e-12);
    if (deg == 14.566585191241625) {
      EXPECT_NEAR(p.z(), 0.0, 1e-12);
    }
  }
  // Raising the arms moves the effector out along +z.
  Vec3 low, high;
  ASSERT_TRUE(falcon_forward_kinematics(FalconAngles::Constant(10 * kDeg), Vec3::Zero(), low));
  ASSERT_TRUE(falcon_forward_kinematics(FalconAngles::Constant(20 * kDeg), Vec3::Zero(), high));
  EXPECT_GT(high.z(), low.z());
}

TEST(FalconKinematicsTest, ForwardInverseRoundTripOverTheWorkspace) {
  const std::vector<Vec3> grid = workspace_grid(0.004);
  ASSERT_GT(grid.size(), 4000u);
  double worst = 0.0;
  for (const Vec3& p : grid) {
    FalconAngles angles;
    ASSERT_TRUE(falcon_inverse_kinematics(p, angles)) << p.transpose();
    Vec3 back;
    // From the centre, as after homing, and from a nearby previous position.
    ASSERT_TRUE(falcon_forward_kinematics(angles, Vec3::Zero(), back)) << p.transpose();
    worst = std::max(worst, (back - p).norm());
    ASSERT_TRUE(falcon_forward_kinematics(angles, p + Vec3(0.002, -0.001, 0.001), back));
    worst = std::max(worst, (back - p).norm());
    FalconAngles again;
    ASSERT_TRUE(falcon_inverse_kinematics(back, again));
    EXPECT_LT((again - angles).norm(), 1e-9);
  }
  EXPECT_LT(worst, 1e-9) << "worst round-trip error " << worst << " m";
}

TEST(FalconKinematicsTest, JacobianMatchesFiniteDifferences) {
  for (const Vec3& p : {Vec3(0, 0, 0), Vec3(0.03, 0, 0), Vec3(-0.02, 0.025, 0.01),
                        Vec3(0.01, -0.03, -0.02), Vec3(0, 0, 0.035)}) {
    Eigen::Matrix3d analytic;
    ASSERT_TRUE(falcon_jacobian(p, analytic));
    const Eigen::Matrix3d numeric = finite_difference_jacobian(p);
    EXPECT_LT((analytic - numeric).norm(), 1e-6 * numeric.norm()) << "at " << p.transpose() << "\n"
                                                                  << analytic << "\n"
                                                                  << numeric;
    // Metres per radian of the order of the 60 mm arm.
    EXPECT_GT(numeric.norm(), 0.01);
    EXPECT_LT(numeric.norm(), 1.0);
  }
}

TEST(FalconKinematicsTest, TorquesDoTheVirtualWork) {
  // tau . dtheta = F . dp for a small joint motion, with dp from the
  // forward kinematics itself.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int trial = 0; trial < 40; ++trial) {
    const Vec3 p(0.03 * unit(rng), 0.03 * unit(rng), 0.03 * unit(rng));
    const Vec3 force(8 * unit(rng), 8 * unit(rng), 8 * unit(rng));
    Vec3 torque;
    ASSERT_TRUE(falcon_joint_torques(p, force, torque));
    FalconAngles angles;
    ASSERT_TRUE(falcon_inverse_kinematics(p, angles));
    const FalconAngles dtheta(1e-7 * unit(rng), 1e-7 * unit(rng), 1e-7 * unit(rng));
    Vec3 plus, minus;
    ASSERT_TRUE(falcon_forward_kinematics(angles + dtheta, p, plus));
    ASSERT_TRUE(falcon_forward_kinematics(angles - dtheta, p, minus));
    const double work_cartesian = force.dot(plus - minus) / 2.0;
    const double work_joint = torque.dot(dtheta);
    EXPECT_NEAR(work_joint, work_cartesian, 1e-6 * std::abs(work_cartesian) + 1e-15);
  }
}

TEST(FalconKinematicsTest, MotorCommandsScaleSaturateAndRefuse) {
  // At the centre an axial force loads the three legs equally.
  const Vec3 axial(0, 0, 4.0);
  const auto equal = falcon_motor_commands(Vec3::Zero(), axial);
  EXPECT_EQ(equal[0], equal[1]);
  EXPECT_EQ(equal[1], equal[2]);
  EXPECT_NE(equal[0], 0);

  const Vec3 p(0.01, -0.015, 0.02), force(3.0, -5.0, 2.0);
  const Vec3 expected = -10000.0 * finite_difference_jacobian(p).transpose() * force;
  const auto command = falcon_motor_commands(p, force);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(command[i], expected[i], 1.0) << i;

  // A huge force saturates the largest motor and keeps the ratios.
  const auto saturated = falcon_motor_commands(p, force * 1e4);
  int largest = 0;
  for (int i = 1; i < 3; ++i) {
    if (std::abs(expected[i]) > std::abs(expected[largest])) largest = i;
  }
  EXPECT_EQ(std::abs(saturated[largest]), 32767);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(saturated[i] / 32767.0, expected[i] / std::abs(expected[largest]), 1e-4) << i;
  }

  const std::array<std::int16_t, 3> zero{};
  EXPECT_EQ(falcon_motor_commands(Vec3(0, 0, 0.5), force), zero);
  EXPECT_EQ(falcon_motor_commands(p, Vec3(std::nan(""), 0, 0)), zero);
  EXPECT_EQ(falcon_motor_commands(p, Vec3(std::numeric_limits<double>::infinity(), 0, 0)), zero);
  EXPECT_EQ(falcon_motor_commands(p, Vec3::Zero()), zero);
}

}  // namespace
}  // namespace shotpaint::haptics
