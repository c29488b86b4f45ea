#include "shotpaint/haptics/simulated_device.h"

#include <gtest/gtest.h>

#include <cmath>

namespace shotpaint::haptics {
namespace {

DeviceState run(SimulatedDevice& d, int ticks, const Vec3& force = Vec3::Zero()) {
  DeviceState s;
  for (int k = 0; k < ticks; ++k) s = d.exchange(force);
  return s;
}

TEST(SimulatedDevice, TheHandSettlesOnItsTarget) {
  SimulatedDevice d({{0.0, Vec3::Zero(), 0}, {0.1, Vec3(0.01, 0.0, 0.0), 1}});
  const DeviceState s = run(d, 3000);  // 3 s: far past the move
  EXPECT_NEAR((s.position_m - Vec3(0.01, 0.0, 0.0)).norm(), 0.0, 1e-7);
  EXPECT_LT(s.velocity_m_s.norm(), 1e-5);
  EXPECT_EQ(s.buttons, 1u);
  EXPECT_TRUE(d.path_done());
  EXPECT_NEAR(d.time_s(), 3.0, 1e-9);
}

TEST(SimulatedDevice, APushBackBalancesTheHandsPull) {
  // A constant 0.5 N against a 200 N/m hand holds it 2.5 mm short.
  SimulatedDevice d({{0.0, Vec3::Zero(), 0}});
  const DeviceState s = run(d, 4000, Vec3(0.0, 0.0, 0.5));
  EXPECT_NEAR(s.position_m.z(), 0.5 / 200.0, 1e-8);
}

TEST(SimulatedDevice, AStiffWallIsStableAtOneKilohertz) {
  // The hand aims 10 mm into a 3000 N/m wall at z = 0: it must come to
  // rest at the balance 200 * (0.01 - d) = 3000 * d, not oscillate.
  SimulatedDevice d({{0.0, Vec3(0.0, 0.0, 0.005), 0}, {0.05, Vec3(0.0, 0.0, -0.01), 1}});
  DeviceState s;
  double worst = 0.0;
  for (int k = 0; k < 3000; ++k) {
    const double depth = std::max(0.0, -s.position_m.z());
    s = d.exchange(Vec3(0.0, 0.0, 3000.0 * depth));
    if (k > 2000) worst = std::max(worst, std::abs(s.position_m.z() + 0.01 * 200.0 / 3200.0));
  }
  EXPECT_LT(worst, 1e-7);
}

TEST(SimulatedDevice, TheSamePathGivesTheSameMotion) {
  const std::vector<Waypoint> path = {
      {0.0, Vec3::Zero(), 0}, {0.2, Vec3(0.0, 0.02, 0.0), 1}, {0.4, Vec3(0.01, 0.02, -0.01), 0}};
  SimulatedDevice a(path), b(path);
  for (int k = 0; k < 500; ++k) {
    const Vec3 f(0.0, 0.0, 0.1 * std::sin(0.01 * k));
    const DeviceState sa = a.exchange(f), sb = b.exchange(f);
    ASSERT_EQ(sa.position_m, sb.position_m) << k;
    ASSERT_EQ(sa.buttons, sb.buttons) << k;
  }
}

TEST(SimulatedDevice, TheMouseTakesOverThePath) {
  SimulatedDevice d({{0.0, Vec3::Zero(), 0}});
  run(d, 10);
  d.set_target(Vec3(-0.02, 0.0, 0.0), 3);
  const DeviceState s = run(d, 3000);
  EXPECT_NEAR(s.position_m.x(), -0.02, 1e-7);
  EXPECT_EQ(s.buttons, 3u);
}

TEST(SimulatedDevice, BadPathsAndOptionsAreRefused) {
  EXPECT_THROW(SimulatedDevice({}), InvalidInputError);
  EXPECT_THROW(SimulatedDevice({{1.0, Vec3::Zero(), 0}, {0.5, Vec3::Zero(), 0}}),
               InvalidInputError);
  EXPECT_THROW(SimulatedDevice({{0.0, Vec3(std::nan(""), 0, 0), 0}}), InvalidInputError);
  SimulatedOptions o;
  o.hand.mass_kg = 0.0;
  EXPECT_THROW(SimulatedDevice({{0.0, Vec3::Zero(), 0}}, o), InvalidInputError);
  SimulatedDevice d({{0.0, Vec3::Zero(), 0}});
  d.close();
  EXPECT_THROW(d.exchange(Vec3::Zero()), DeviceError);
}

}  // namespace
}  // namespace shotpaint::haptics
