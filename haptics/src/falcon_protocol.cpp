#include "shotpaint/haptics/falcon_protocol.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace shotpaint::haptics {
namespace {

constexpr std::uint8_t kLedBits = kFalconLedGreen | kFalconLedBlue | kFalconLedRed;
// The device's status byte holds 7 bits (3 homed, 4 buttons) above 'A'.
constexpr std::uint8_t kStatusMax = kFalconDigitBase + 0x7F;

bool is_digit(std::uint8_t b) { return b >= kFalconDigitBase && b <= kFalconDigitBase + 0xF; }

void put_int16(std::int16_t value, std::uint8_t* out) {
  const auto bits = static_cast<std::uint16_t>(value);
  for (int k = 0; k < 4; ++k) {
    out[k] = static_cast<std::uint8_t>(kFalconDigitBase + ((bits >> (4 * k)) & 0xF));
  }
}

std::int16_t get_int16(const std::uint8_t* in) {
  std::uint16_t bits = 0;
  for (int k = 0; k < 4; ++k) {
    bits = static_cast<std::uint16_t>(bits | ((in[k] - kFalconDigitBase) & 0xF) << (4 * k));
  }
  return static_cast<std::int16_t>(bits);
}

// Start, end and the twelve nibble bytes are common to both directions.
FrameCheck check_common(std::span<const std::uint8_t, kFalconFrameBytes> f) {
  if (f[0] != kFalconFrameStart) return {FrameError::kBadStart, 0, f[0]};
  if (f[15] != kFalconFrameEnd) return {FrameError::kBadEnd, 15, f[15]};
  for (std::size_t i = 1; i <= 12; ++i) {
    if (!is_digit(f[i])) return {FrameError::kBadDigit, i, f[i]};
  }
  return {};
}

// ---- kinematics ----------------------------------------------------------

constexpr double kA = kFalconUpperArm_m;
constexpr double kB = kFalconParallelogram_m;
constexpr double kC = kFalconEffectorU_m;
constexpr double kDE = kFalconShinJoint_m + kFalconKneeJoint_m;
constexpr double kF = kFalconEffectorV_m;

Vec3 to_stamper(const Vec3& device) { return device + Vec3(0.0, 0.0, kFalconCentreZ_m); }

// One leg's closure condition: the shin parallelogram (whose width L depends
// on the v coordinate through theta3) must span knee to effector joint,
//   h = (u + c - a cos th)^2 + (w - a sin th)^2 - L(v)^2 = 0.
// Its gradients give both forward kinematics (Newton in p) and the Jacobian
// (implicit differentiation), so both stay consistent with the inverse.
struct LegClosure {
  double h = 0.0;
  Vec3 dh_dp = Vec3::Zero();  // gradient in device/Stamper coordinates
  double dh_dtheta = 0.0;
  bool valid = false;  // the parallelogram can reach this v at all
};

struct LegPoint {
  double u, v, w;
};

LegPoint leg_point(const Vec3& stamper, int leg) {
  const double cp = std::cos(kFalconLegAngle_rad[leg]), sp = std::sin(kFalconLegAngle_rad[leg]);
  return {cp * stamper.x() + sp * stamper.y() - kFalconLegBaseU_m,
          -sp * stamper.x() + cp * stamper.y() - kFalconLegBaseV_m, stamper.z()};
}

LegClosure leg_closure(const Vec3& stamper, int leg, double theta) {
  LegClosure out;
  const LegPoint p = leg_point(stamper, leg);
  const double vf = p.v + kF;
  const double root2 = kB * kB - vf * vf;
  if (!(root2 > 0.0)) return out;
  const double root = std::sqrt(root2);  // b sin(theta3)
  const double width = kDE + root;
  const double ct = std::cos(theta), st = std::sin(theta);
  const double du = p.u + kC - kA * ct, dw = p.w - kA * st;
  out.h = du * du + dw * dw - width * width;
  const double dh_du = 2.0 * du, dh_dw = 2.0 * dw;
  const double dh_dv = 2.0 * width * vf / root;
  const double cp = std::cos(kFalconLegAngle_rad[leg]), sp = std::sin(kFalconLegAngle_rad[leg]);
  out.dh_dp = Vec3(cp * dh_du - sp * dh_dv, sp * dh_du + cp * dh_dv, dh_dw);
  out.dh_dtheta = 2.0 * kA * ((p.u + kC) * st - p.w * ct);
  out.valid = true;
  return out;
}

bool leg_angle(const Vec3& stamper, int leg, double& theta) {
  const LegPoint p = leg_point(stamper, leg);
  const double vf = p.v + kF;
  const double root2 = kB * kB - vf * vf;
  if (!(root2 >= 0.0)) return false;
  const double width = kDE + std::sqrt(root2);
  const double x = p.u + kC, w = p.w;
  const double rho = std::hypot(x, w);
  if (!(rho > 0.0)) return false;
  // x cos th + w sin th = k  <=>  cos(th - psi) = k / rho.
  const double k = (x * x + w * w + kA * kA - width * width) / (2.0 * kA);
  const double ratio = k / rho;
  if (!(std::abs(ratio) <= 1.0)) return false;
  theta = std::atan2(w, x) - std::acos(ratio);
  return std::isfinite(theta);
}

}  // namespace

std::string describe(const FrameCheck& check) {
  char buffer[96];
  switch (check.error) {
    case FrameError::kNone:
      return "frame is valid";
    case FrameError::kBadStart:
      std::snprintf(buffer, sizeof buffer, "byte 0 is 0x%02X, not the frame start '<' (0x3C)",
                    check.value);
      break;
    case FrameError::kBadEnd:
      std::snprintf(buffer, sizeof buffer, "byte 15 is 0x%02X, not the frame end '>' (0x3E)",
                    check.value);
      break;
    case FrameError::kBadDigit:
      std::snprintf(buffer, sizeof buffer, "byte %zu is 0x%02X, not a nibble digit 0x41..0x50",
                    check.byte, check.value);
      break;
    case FrameError::kBadStatus:
      std::snprintf(buffer, sizeof buffer, "status byte %zu is 0x%02X, outside its range",
                    check.byte, check.value);
      break;
  }
  return buffer;
}

FalconFrame encode_command(const FalconCommand& command) {
  FalconFrame f{};
  f[0] = kFalconFrameStart;
  for (int i = 0; i < 3; ++i) put_int16(command.motor[i], &f[1 + 4 * i]);
  const std::uint8_t flags = static_cast<std::uint8_t>(
      (command.leds & kLedBits) | (command.homing_mode ? kFalconHomingBit : 0));
  f[13] = static_cast<std::uint8_t>(kFalconDigitBase + flags);
  f[14] = kFalconDigitBase;
  f[15] = kFalconFrameEnd;
  return f;
}

FalconFrame encode_reply(const FalconReply& reply) {
  FalconFrame f{};
  f[0] = kFalconFrameStart;
  for (int i = 0; i < 3; ++i) put_int16(reply.encoder[i], &f[1 + 4 * i]);
  const int status = ((reply.homed & 0x7) << 4) | (reply.buttons & 0xF);
  f[13] = static_cast<std::uint8_t>(kFalconDigitBase + status);
  f[14] = kFalconDigitBase;
  f[15] = kFalconFrameEnd;
  return f;
}

FrameCheck decode_reply(std::span<const std::uint8_t, kFalconFrameBytes> frame,
                        FalconReply& reply) {
  FrameCheck check = check_common(frame);
  if (!check.ok()) return check;
  if (frame[13] < kFalconDigitBase || frame[13] > kStatusMax) {
    return {FrameError::kBadStatus, 13, frame[13]};
  }
  for (int i = 0; i < 3; ++i) reply.encoder[i] = get_int16(&frame[1 + 4 * i]);
  const int status = frame[13] - kFalconDigitBase;
  reply.homed = static_cast<std::uint8_t>((status >> 4) & 0x7);
  reply.buttons = static_cast<std::uint8_t>(status & 0xF);
  return check;
}

FrameCheck decode_command(std::span<const std::uint8_t, kFalconFrameBytes> frame,
                          FalconCommand& command) {
  FrameCheck check = check_common(frame);
  if (!check.ok()) return check;
  if (!is_digit(frame[13])) return {FrameError::kBadStatus, 13, frame[13]};
  if (!is_digit(frame[14])) return {FrameError::kBadDigit, 14, frame[14]};
  for (int i = 0; i < 3; ++i) command.motor[i] = get_int16(&frame[1 + 4 * i]);
  const int flags = frame[13] - kFalconDigitBase;
  command.homing_mode = (flags & kFalconHomingBit) != 0;
  command.leds = static_cast<std::uint8_t>(flags & kLedBits);
  return check;
}

std::size_t FalconFrameReader::feed(std::span<const std::uint8_t> bytes) {
  std::size_t completed = 0;
  for (std::uint8_t b : bytes) push(b, completed);
  return completed;
}

void FalconFrameReader::push(std::uint8_t byte, std::size_t& completed) {
  if (pending_size_ == 0) {
    if (byte == kFalconFrameStart) {
      pending_[pending_size_++] = byte;
    } else {
      ++skipped_;
    }
    return;
  }
  pending_[pending_size_++] = byte;
  if (pending_size_ < kFalconFrameBytes) return;

  FalconReply reply;
  const FrameCheck check =
      decode_reply(std::span<const std::uint8_t, kFalconFrameBytes>(pending_), reply);
  if (check.ok()) {
    latest_ = reply;
    ++frames_;
    ++completed;
    pending_size_ = 0;
    return;
  }
  ++rejected_;
  last_rejection_ = check;
  // Resynchronise on the next '<' inside the rejected candidate; the bytes
  // before it can belong to no frame.
  std::size_t next = 1;
  while (next < kFalconFrameBytes && pending_[next] != kFalconFrameStart) ++next;
  skipped_ += next;
  std::copy(pending_.begin() + static_cast<std::ptrdiff_t>(next), pending_.end(), pending_.begin());
  pending_size_ = kFalconFrameBytes - next;
}

void FalconFrameReader::clear() { *this = FalconFrameReader(); }

std::size_t strip_ftdi_status(std::span<const std::uint8_t> raw, std::span<std::uint8_t> payload) {
  std::size_t out = 0;
  for (std::size_t start = 0; start < raw.size(); start += kFtdiPacketBytes) {
    const std::size_t end = std::min(raw.size(), start + kFtdiPacketBytes);
    for (std::size_t i = start + kFtdiStatusBytes; i < end && out < payload.size(); ++i) {
      payload[out++] = raw[i];
    }
  }
  return out;
}

double falcon_angle_from_count(std::int16_t count) {
  return kFalconAngleAtZeroCount_rad + kFalconRadiansPerCount * count;
}

double falcon_count_from_angle(double theta_rad) {
  return (theta_rad - kFalconAngleAtZeroCount_rad) / kFalconRadiansPerCount;
}

FalconAngles falcon_angles_from_encoders(const std::array<std::int16_t, 3>& encoder) {
  return FalconAngles(falcon_angle_from_count(encoder[0]), falcon_angle_from_count(encoder[1]),
                      falcon_angle_from_count(encoder[2]));
}

bool falcon_inverse_kinematics(const Vec3& position_m, FalconAngles& angles) {
  if (!position_m.allFinite()) return false;
  const Vec3 stamper = to_stamper(position_m);
  for (int leg = 0; leg < 3; ++leg) {
    if (!leg_angle(stamper, leg, angles[leg])) return false;
  }
  return true;
}

bool falcon_forward_kinematics(const FalconAngles& angles, const Vec3& guess_m, Vec3& position_m) {
  if (!angles.allFinite()) return false;
  Vec3 p = to_stamper(guess_m.allFinite() ? guess_m : Vec3::Zero());
  constexpr int kMaxSteps = 40;
  constexpr double kTolerance_m = 1e-12;
  for (int step = 0; step < kMaxSteps; ++step) {
    Eigen::Matrix3d dh_dp;
    Vec3 h;
    for (int leg = 0; leg < 3; ++leg) {
      const LegClosure closure = leg_closure(p, leg, angles[leg]);
      if (!closure.valid) return false;
      h[leg] = closure.h;
      dh_dp.row(leg) = closure.dh_dp.transpose();
    }
    const Eigen::PartialPivLU<Eigen::Matrix3d> lu(dh_dp);
    if (!(std::abs(lu.determinant()) > 1e-18)) return false;
    Vec3 delta = lu.solve(-h);
    // Halve a step that would leave the legs' reach (far guesses only).
    Vec3 next = p + delta;
    for (int halvings = 0; halvings < 30; ++halvings) {
      bool reachable = true;
      for (int leg = 0; leg < 3 && reachable; ++leg) {
        reachable = leg_closure(next, leg, angles[leg]).valid;
      }
      if (reachable) break;
      delta *= 0.5;
      next = p + delta;
    }
    p = next;
    if (delta.norm() < kTolerance_m) {
      position_m = p - Vec3(0.0, 0.0, kFalconCentreZ_m);
      return position_m.allFinite();
    }
  }
  return false;
}

bool falcon_jacobian(const Vec3& position_m, Eigen::Matrix3d& dp_dtheta) {
  FalconAngles angles;
  if (!falcon_inverse_kinematics(position_m, angles)) return false;
  const Vec3 stamper = to_stamper(position_m);
  // dtheta_i/dp = -(dh_i/dp) / (dh_i/dtheta_i); the Jacobian is its inverse.
  Eigen::Matrix3d dtheta_dp;
  for (int leg = 0; leg < 3; ++leg) {
    const LegClosure closure = leg_closure(stamper, leg, angles[leg]);
    if (!closure.valid || !(std::abs(closure.dh_dtheta) > 1e-15)) return false;
    dtheta_dp.row(leg) = -closure.dh_dp.transpose() / closure.dh_dtheta;
  }
  const Eigen::PartialPivLU<Eigen::Matrix3d> lu(dtheta_dp);
  if (!(std::abs(lu.determinant()) > 1e-9)) return false;
  dp_dtheta = lu.inverse();
  return dp_dtheta.allFinite();
}

bool falcon_joint_torques(const Vec3& position_m, const Vec3& force_n, Vec3& torque_nm) {
  Eigen::Matrix3d jacobian;
  if (!force_n.allFinite() || !falcon_jacobian(position_m, jacobian)) {
    torque_nm.setZero();
    return false;
  }
  torque_nm = jacobian.transpose() * force_n;
  return true;
}

std::array<std::int16_t, 3> falcon_motor_commands(const Vec3& position_m, const Vec3& force_n) {
  std::array<std::int16_t, 3> out{};
  Vec3 torque;
  if (!falcon_joint_torques(position_m, force_n, torque)) return out;
  Vec3 command = torque * kFalconCommandPerNewtonMetre;
  // Scaling all three together keeps the rendered force's direction when a
  // motor saturates; clamping one axis alone would bend it.
  constexpr double kLimit = std::numeric_limits<std::int16_t>::max();
  const double largest = command.cwiseAbs().maxCoeff();
  if (largest > kLimit) command *= kLimit / largest;
  for (int i = 0; i < 3; ++i) {
    out[i] = static_cast<std::int16_t>(std::clamp(std::lround(command[i]), -32767L, 32767L));
  }
  return out;
}

}  // namespace shotpaint::haptics
