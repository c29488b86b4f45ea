#include "shotpaint/haptics/workspace_mapping.h"

#include <gtest/gtest.h>

#include <cmath>

namespace shotpaint::haptics {
namespace {

TEST(WorkspaceMapping, FitsTheModelIntoTheWorkspace) {
  Box3 box;
  box.extend(Vec3(10.0, -20.0, 0.0));
  box.extend(Vec3(50.0, 10.0, 30.0));  // diagonal 2 * 29.155
  const WorkspaceMapping m = fit_workspace(box, 0.04);
  EXPECT_EQ(m.centre, Vec3(30.0, -5.0, 15.0));
  // The box's corners land on the workspace sphere, its centre at the origin.
  EXPECT_NEAR(m.to_device(box.max).norm(), 0.04, 1e-12);
  EXPECT_NEAR(m.to_device(box.min).norm(), 0.04, 1e-12);
  EXPECT_NEAR(m.to_device(m.centre).norm(), 0.0, 1e-15);
  const Vec3 p(12.0, 3.0, -4.0);
  EXPECT_NEAR((m.to_model(m.to_device(p)) - p).norm(), 0.0, 1e-12);
}

TEST(WorkspaceMapping, ZoomScalesMotionDownAndStiffnessUp) {
  WorkspaceMapping m;
  m.units_per_metre = 1000.0;  // millimetres
  const Vec3 hand(0.01, 0.0, 0.0);
  EXPECT_NEAR(m.to_model(hand).x(), 10.0, 1e-12);
  EXPECT_NEAR(m.stiffness_per_unit(2000.0), 2.0, 1e-12);  // 2000 N/m = 2 N/mm
  m.zoom = 4.0;
  EXPECT_NEAR(m.to_model(hand).x(), 2.5, 1e-12);  // the same hand motion covers a quarter
  // The same model penetration now takes four times the hand motion: the
  // wall feels four times as stiff per model unit.
  EXPECT_NEAR(m.stiffness_per_unit(2000.0), 8.0, 1e-12);
  EXPECT_NEAR(m.velocity_to_model(Vec3(0.1, 0.0, 0.0)).x(), 25.0, 1e-12);
  EXPECT_NO_THROW(m.validate());
  for (double bad : {0.0, -1.0, std::nan("")}) {
    WorkspaceMapping z = m;
    z.zoom = bad;
    EXPECT_THROW(z.validate(), InvalidInputError);
    WorkspaceMapping s = m;
    s.units_per_metre = bad;
    EXPECT_THROW(s.validate(), InvalidInputError);
  }
}

}  // namespace
}  // namespace shotpaint::haptics
