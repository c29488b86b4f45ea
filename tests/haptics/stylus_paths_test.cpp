#include "shotpaint/haptics/stylus_paths.h"

#include <gtest/gtest.h>

#include "geometry/paint_test_meshes.h"

namespace shotpaint::haptics {
namespace {

bool sorted(const std::vector<Waypoint>& path) {
  for (std::size_t k = 1; k < path.size(); ++k) {
    if (path[k].t_s < path[k - 1].t_s) return false;
  }
  return true;
}

TEST(StylusPaths, AStrokeAcrossTheTopPressesIntoItAndLifts) {
  const TriangleMesh box = test::box(Vec3(0, 0, 0), Vec3(40, 20, 10));
  const TriangleBvh bvh(box);
  const WorkspaceMapping mapping = fit_workspace(bounding_box(box), 0.04);
  StylusPathOptions o;
  o.press_depth = 0.5;
  o.lift_height = 3.0;
  const std::vector<Waypoint> path = stroke_across_top(bvh, mapping, 2.0, o);
  ASSERT_TRUE(sorted(path));
  EXPECT_EQ(path.front().buttons, 0u);
  EXPECT_NEAR(mapping.to_model(path.front().position_m).z(), 13.0, 1e-9);  // above the start
  EXPECT_EQ(path.back().buttons, 0u);
  EXPECT_NEAR(path.back().t_s, 0.3 + 2.0 + 0.15 + 0.3, 1e-6);
  std::size_t pressed = 0;
  for (const Waypoint& w : path) {
    if (w.buttons == 0) continue;
    ++pressed;
    const Vec3 p = mapping.to_model(w.position_m);
    EXPECT_NEAR(p.z(), 9.5, 1e-9);
    EXPECT_NEAR(p.y(), 10.0, 1e-9);
    EXPECT_GE(p.x(), 4.0 - 1e-9);
    EXPECT_LE(p.x(), 36.0 + 1e-9);
  }
  EXPECT_EQ(pressed, 52u);  // 51 along the stroke (one 2 s pass), and the dwell at its end
  EXPECT_THROW(stroke_across_top(bvh, mapping, 0.0, o), InvalidInputError);
  // Longer strokes go back and forth, a pass every 2 s.
  const std::vector<Waypoint> three = stroke_across_top(bvh, mapping, 6.0, o);
  ASSERT_TRUE(sorted(three));
  std::vector<double> turns;  // x where the pressed path turns round
  for (std::size_t k = 2; k < three.size(); ++k) {
    if (three[k].buttons == 0 || three[k - 1].buttons == 0 || three[k - 2].buttons == 0) continue;
    const double a = mapping.to_model(three[k - 2].position_m).x();
    const double b = mapping.to_model(three[k - 1].position_m).x();
    const double c = mapping.to_model(three[k].position_m).x();
    if ((b - a) * (c - b) < 0.0) turns.push_back(b);
  }
  ASSERT_EQ(turns.size(), 2u);
  EXPECT_NEAR(turns[0], 36.0, 1e-9);
  EXPECT_NEAR(turns[1], 4.0, 1e-9);
  EXPECT_NEAR(mapping.to_model(three[three.size() - 3].position_m).x(), 36.0, 1e-9);
}

TEST(StylusPaths, AReplayFollowsTheSamplesAndLiftsBetweenStrokes) {
  const TriangleMesh box = test::box(Vec3(0, 0, 0), Vec3(40, 20, 10));
  const TriangleBvh bvh(box);
  const WorkspaceMapping mapping = fit_workspace(bounding_box(box), 0.04);
  auto sample = [](double t, double x) {
    StrokeSample s;
    s.t = t;
    s.position = Vec3(x, 10.0, 10.0);
    s.radius = 1.0;
    s.material = 1;
    return s;
  };
  const std::vector<Stroke> strokes = {{0, {sample(5.0, 5.0), sample(5.1, 6.0), sample(5.2, 7.0)}},
                                       {1, {sample(5.25, 20.0), sample(5.3, 21.0)}}};
  const std::vector<Waypoint> path = replay_path(strokes, bvh, mapping);
  ASSERT_TRUE(sorted(path));
  std::vector<double> pressed_x;
  for (const Waypoint& w : path) {
    if (w.buttons != 0) pressed_x.push_back(mapping.to_model(w.position_m).x());
  }
  const std::vector<double> expected = {5.0, 6.0, 7.0, 7.0, 20.0, 21.0, 21.0};  // each end dwells
  ASSERT_EQ(pressed_x.size(), expected.size());
  for (std::size_t k = 0; k < expected.size(); ++k) EXPECT_NEAR(pressed_x[k], expected[k], 1e-9);
  // Between the strokes the hand lifts: a waypoint without buttons above the surface.
  bool lifted_between = false;
  for (const Waypoint& w : path) {
    const Vec3 p = mapping.to_model(w.position_m);
    if (w.buttons == 0 && p.z() > 10.0 && p.x() > 10.0) lifted_between = true;
  }
  EXPECT_TRUE(lifted_between);
  EXPECT_NEAR(path[1].t_s, 0.3, 1e-9);  // the first sample after one approach
  EXPECT_THROW(replay_path({}, bvh, mapping), InvalidInputError);
}

}  // namespace
}  // namespace shotpaint::haptics
