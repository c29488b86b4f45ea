// The Novint Falcon's wire format and mechanics as pure functions (no I/O):
// the 16-byte frames that the Novint firmware exchanges with the host, the
// FTDI chip's modem-status bytes, and the delta-robot kinematics that turn
// encoder counts into a position and a Cartesian force into motor commands.
// Everything here is tick-safe: no allocation, no locks, no I/O (describe()
// alone builds a string, for error messages).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "shotpaint/geometry/triangle_mesh.h"

namespace shotpaint::haptics {

// ---------------------------------------------------------------------------
// Frames. Both directions are 16 printable bytes: '<', 14 payload bytes, '>'.
// Bytes 1-12 carry three int16 values, four nibbles each, least significant
// nibble first, every nibble sent as nibble + 0x41 ('A'..'P'). Host to
// device, byte 13 is (LED bits | homing bit) + 0x41 and byte 14 is 'A'.
// Device to host, byte 13 is (homed bits << 4 | buttons) + 0x41 (so it may
// exceed 'P'), byte 14 is not documented and is not checked.
// Source: libnifalcon's Novint-SDK firmware notes and its working codec.
// ---------------------------------------------------------------------------

inline constexpr std::size_t kFalconFrameBytes = 16;
inline constexpr std::uint8_t kFalconFrameStart = 0x3C;  // '<'
inline constexpr std::uint8_t kFalconFrameEnd = 0x3E;    // '>'
inline constexpr std::uint8_t kFalconDigitBase = 0x41;   // 'A' stands for nibble 0

// Command byte 13 bits (before + 0x41). The homing bit asks the firmware to
// report which axes have passed their index marks.
inline constexpr std::uint8_t kFalconHomingBit = 0x01;
inline constexpr std::uint8_t kFalconLedGreen = 0x02;
inline constexpr std::uint8_t kFalconLedBlue = 0x04;
inline constexpr std::uint8_t kFalconLedRed = 0x08;

using FalconFrame = std::array<std::uint8_t, kFalconFrameBytes>;

// What the host sends each tick.
struct FalconCommand {
  std::array<std::int16_t, 3> motor{};  // motor commands, legs 0..2
  bool homing_mode = true;
  std::uint8_t leds = 0;  // kFalconLed* bits
};

// What the device answers.
struct FalconReply {
  std::array<std::int16_t, 3> encoder{};  // encoder counts, legs 0..2
  std::uint8_t homed = 0;                 // bit k: axis k homed (bits 0-2)
  std::uint8_t buttons = 0;               // grip buttons, bits 0-3
  bool all_homed() const { return (homed & 0x7) == 0x7; }
};

// Why a 16-byte frame was rejected, and where.
enum class FrameError {
  kNone,
  kBadStart,   // byte 0 is not '<'
  kBadEnd,     // byte 15 is not '>'
  kBadDigit,   // a nibble byte is outside 'A'..'P'
  kBadStatus,  // the status byte 13 is out of its range
};

struct FrameCheck {
  FrameError error = FrameError::kNone;
  std::size_t byte = 0;    // offset inside the frame of the offending byte
  std::uint8_t value = 0;  // that byte
  bool ok() const { return error == FrameError::kNone; }
};

// One line saying what is wrong with a frame ("byte 5 is 0x30, not a nibble
// digit 0x41..0x50"); "frame is valid" for an ok check. Allocates.
std::string describe(const FrameCheck& check);

// The frame for a command. Precondition: leds uses only the LED bits (other
// bits are dropped).
FalconFrame encode_command(const FalconCommand& command);
// The frame a device would send for `reply` (simulators, traces, tests).
// Bits of homed above 2 and of buttons above 3 are dropped.
FalconFrame encode_reply(const FalconReply& reply);

// Decodes a device frame; `reply` is written only when the result is ok.
FrameCheck decode_reply(std::span<const std::uint8_t, kFalconFrameBytes> frame, FalconReply& reply);
// Decodes a host frame (what a device or a trace checker sees).
FrameCheck decode_command(std::span<const std::uint8_t, kFalconFrameBytes> frame,
                          FalconCommand& command);

// Finds device frames in a byte stream that may start mid-frame, hold
// garbage or split frames across reads. A candidate starts at '<'; after 16
// bytes it is decoded, and a rejected candidate is searched again from its
// next '<', so a stray '<' never swallows a real frame. Fixed storage.
class FalconFrameReader {
 public:
  // Consumes payload bytes (FTDI status bytes already stripped); returns how
  // many valid frames completed. The newest one is latest().
  std::size_t feed(std::span<const std::uint8_t> bytes);
  const FalconReply& latest() const { return latest_; }
  std::uint64_t frames() const { return frames_; }          // valid frames so far
  std::uint64_t rejected() const { return rejected_; }      // malformed candidates
  std::uint64_t skipped_bytes() const { return skipped_; }  // bytes outside any candidate
  const FrameCheck& last_rejection() const { return last_rejection_; }
  // Forgets a partial frame and the counters.
  void clear();

 private:
  void push(std::uint8_t byte, std::size_t& completed);

  FalconFrame pending_{};
  std::size_t pending_size_ = 0;
  FalconReply latest_;
  std::uint64_t frames_ = 0;
  std::uint64_t rejected_ = 0;
  std::uint64_t skipped_ = 0;
  FrameCheck last_rejection_;
};

// An FTDI chip starts every IN packet (up to 64 bytes) with 2 modem-status
// bytes. Copies the payload of `raw` (one read starting on a packet
// boundary) into `payload`; returns the payload size. Precondition:
// payload.size() >= raw.size() (the payload is never longer than raw).
inline constexpr std::size_t kFtdiPacketBytes = 64;
inline constexpr std::size_t kFtdiStatusBytes = 2;
std::size_t strip_ftdi_status(std::span<const std::uint8_t> raw, std::span<std::uint8_t> payload);

// ---------------------------------------------------------------------------
// Kinematics. The Falcon is a translational delta robot analysed by Stamper
// ("A three degree of freedom parallel manipulator with only translational
// degrees of freedom", PhD thesis, Univ. of Maryland, 1997). Each leg i lives
// in a frame (u, v, w) turned by kFalconLegAngle_rad[i] about the device z
// axis: an upper arm of length a turns by theta_i in the u-w plane; a
// parallelogram of length b joins it to the end effector through joints of
// offsets d and e; (r, s) place the leg's base and (c, f) the effector's
// joint. The lengths below are libnifalcon's measurements of the Falcon.
// Positions and forces here are in the device frame (metres, newtons): the
// Stamper frame shifted so that the workspace centre is the origin. Angles
// are theta_i of legs 0..2 in radians.
// ---------------------------------------------------------------------------

using FalconAngles = Eigen::Vector3d;

inline constexpr double kFalconUpperArm_m = 0.060;         // a: leg base to knee
inline constexpr double kFalconParallelogram_m = 0.1025;   // b: shin parallelogram side
inline constexpr double kFalconEffectorU_m = 0.014;        // c: shin joint to effector centre, u
inline constexpr double kFalconShinJoint_m = 0.01125;      // d: shin to effector joint
inline constexpr double kFalconKneeJoint_m = 0.01125;      // e: knee to shin joint
inline constexpr double kFalconEffectorV_m = -0.025;       // f: shin joint to effector centre, v
inline constexpr double kFalconLegBaseU_m = 0.037233758;   // r: frame origin to leg base, u
inline constexpr double kFalconLegBaseV_m = -0.027330909;  // s: frame origin to leg base, v
// Legs at 90, -30 and -150 degrees, each turned 15 degrees off the desk plane.
inline constexpr std::array<double, 3> kFalconLegAngle_rad = {
    1.8325957145940461,    // 105 degrees
    -0.26179938779914941,  // -15 degrees
    -2.3561944901923448,   // -135 degrees
};
// Encoder: 320 slots read in quadrature (1280 counts per motor turn), the
// 14.25 mm motor shaft drives a 110 mm arm drum; a count of 0 is about 35
// degrees (all from libnifalcon).
inline constexpr double kFalconRadiansPerCount =
    2.0 * 3.14159265358979323846 * 0.01425 / (4.0 * 320.0 * 0.110);
inline constexpr double kFalconAngleAtZeroCount_rad = 35.0 * 3.14159265358979323846 / 180.0;
// Workspace centre in Stamper coordinates: the reach runs from z ~ 0.075 m to
// ~ 0.175 m ("all the way out"), libnifalcon's own demos centre on 0.11 m.
inline constexpr double kFalconCentreZ_m = 0.11;
// Motor command per newton-metre of joint torque, and its sign: the firmware
// takes -10000 * torque (libnifalcon's empirical scale).
inline constexpr double kFalconCommandPerNewtonMetre = -10000.0;

// theta of a leg for an encoder count, and the (unrounded) count for theta.
double falcon_angle_from_count(std::int16_t count);
double falcon_count_from_angle(double theta_rad);
FalconAngles falcon_angles_from_encoders(const std::array<std::int16_t, 3>& encoder);

// Inverse kinematics: the leg angles that put the end effector at
// `position_m` (libnifalcon's branch: elbows out). Returns false and leaves
// `angles` unspecified when a leg cannot reach it.
bool falcon_inverse_kinematics(const Vec3& position_m, FalconAngles& angles);

// Forward kinematics by Newton's method on the three leg constraints,
// starting from `guess_m` (the previous position; the centre if unknown).
// Returns false when it does not converge to 1e-12 m within 40 steps;
// `position_m` is then unspecified.
bool falcon_forward_kinematics(const FalconAngles& angles, const Vec3& guess_m, Vec3& position_m);

// The velocity Jacobian d(position)/d(theta) at `position_m` (m/rad).
// Returns false when the position is unreachable or singular.
bool falcon_jacobian(const Vec3& position_m, Eigen::Matrix3d& dp_dtheta);

// Joint torques (N m) that render `force_n` at `position_m` by virtual work:
// tau = J^T F. Returns false (and zero torques) where falcon_jacobian fails.
bool falcon_joint_torques(const Vec3& position_m, const Vec3& force_n, Vec3& torque_nm);

// The motor commands for `force_n` at `position_m`: the torques times
// kFalconCommandPerNewtonMetre, rounded, and scaled down together (keeping
// the force direction) when one would leave the int16 range. Zero commands
// where the Jacobian fails or the force is not finite.
std::array<std::int16_t, 3> falcon_motor_commands(const Vec3& position_m, const Vec3& force_n);

}  // namespace shotpaint::haptics
