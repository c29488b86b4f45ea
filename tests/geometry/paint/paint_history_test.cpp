#include "shotpaint/geometry/paint/paint_history.h"

#include <gtest/gtest.h>

#include <random>

#include "geometry/paint_test_meshes.h"
#include "shotpaint/geometry/paint/painted_mesh.h"

namespace shotpaint {
namespace {

// Samples lie on the mesh, so every stroke touches it.
Stroke random_stroke(const TriangleMesh& mesh, std::mt19937& rng, long id) {
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> radius(0.03, 0.3);
  Stroke s{id, {}};
  Vec3 p = Vec3(n(rng), n(rng), n(rng)).normalized();
  const double r = radius(rng);
  const Material m = static_cast<Material>(rng() % 5);
  const int samples = 1 + static_cast<int>(rng() % 6);
  for (int i = 0; i < samples; ++i) {
    StrokeSample x;
    x.position = test::on_surface(mesh, p);
    x.radius = r;
    x.material = m;
    s.samples.push_back(x);
    p = (p + 0.4 * r * Vec3(n(rng), n(rng), n(rng))).normalized();
  }
  return s;
}

TEST(PaintHistory, UndoAndRedoRestoreTheForestBitForBit) {
  const TriangleMesh base = test::sphere(2);
  PaintedMesh mesh(base);
  std::mt19937 rng(21);
  std::vector<SubdivisionForest> states{mesh.forest()};
  for (int i = 0; i < 30; ++i) {
    mesh.paint_stroke(random_stroke(base, rng, i));
    if (!(mesh.forest() == states.back())) states.push_back(mesh.forest());
  }
  ASSERT_GT(states.size(), 20u);
  ASSERT_EQ(mesh.history().undo_count(), states.size() - 1);
  for (std::size_t k = states.size() - 1; k > 0; --k) {
    ASSERT_TRUE(mesh.undo());
    ASSERT_TRUE(mesh.forest() == states[k - 1]) << "after undoing step " << k;
  }
  EXPECT_FALSE(mesh.undo());
  for (std::size_t k = 1; k < states.size(); ++k) {
    ASSERT_TRUE(mesh.redo());
    ASSERT_TRUE(mesh.forest() == states[k]) << "after redoing step " << k;
  }
  EXPECT_FALSE(mesh.redo());
}

TEST(PaintHistory, NewStrokeAfterUndoDropsTheRedoSide) {
  const TriangleMesh base = test::sphere(1);
  PaintedMesh mesh(base);
  std::mt19937 rng(4);
  Stroke a = random_stroke(base, rng, 0), b = random_stroke(base, rng, 1);
  for (auto& s : a.samples) s.material = 2;
  for (auto& s : b.samples) s.material = 3;
  mesh.paint_stroke(a);
  mesh.paint_stroke(b);
  ASSERT_EQ(mesh.history().undo_count(), 2u);
  ASSERT_TRUE(mesh.undo());
  EXPECT_EQ(mesh.history().redo_count(), 1u);
  mesh.paint_stroke(random_stroke(base, rng, 2));
  EXPECT_EQ(mesh.history().redo_count(), 0u);
}

TEST(PaintHistory, CommittedStepsAreCountedPastTheLimit) {
  const TriangleMesh base = test::sphere(1);
  BrushOptions options;
  options.undo_steps = 3;
  PaintedMesh mesh(base, options);
  std::mt19937 rng(5);
  for (long k = 0; k < 5; ++k) {
    Stroke s = random_stroke(base, rng, k);
    for (auto& x : s.samples) x.material = static_cast<Material>(1 + k % 4);
    mesh.paint_stroke(s);
  }
  EXPECT_EQ(mesh.history().undo_count(), 3u);
  EXPECT_EQ(mesh.history().committed_count(), 5u);
  ASSERT_TRUE(mesh.undo());
  EXPECT_EQ(mesh.history().committed_count(), 5u);  // undo takes nothing from the count
  mesh.begin_stroke();
  EXPECT_FALSE(mesh.end_stroke());  // a stroke that changed nothing is no step
  EXPECT_EQ(mesh.history().committed_count(), 5u);
}

// A step stores the edits of one stroke, not a copy of the mesh.
TEST(PaintHistory, StepsAreDeltasNotCopies) {
  PaintedMesh mesh(test::flat_grid(200, 200.0));  // 80,000 triangles
  const std::size_t forest_bytes = mesh.forest().memory_bytes();
  StrokeSample s;
  s.position = Vec3(100.2, 100.7, 0);
  s.radius = 0.4;
  s.material = 1;
  mesh.paint_stroke(Stroke{0, {s}});
  EXPECT_GT(mesh.history().memory_bytes(), 0u);
  EXPECT_LT(mesh.history().memory_bytes(), forest_bytes / 10);
}

}  // namespace
}  // namespace shotpaint
