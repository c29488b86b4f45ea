#include "shotpaint/geometry/boundary/painting_boundaries.h"

#include <gtest/gtest.h>

#include <memory>
#include <random>
#include <string>
#include <vector>

#include "geometry/paint_test_meshes.h"
#include "shotpaint/geometry/errors.h"

namespace shotpaint {
namespace {

// Strokes in three materials on a flat grid, then (as one more step) random
// leaves recoloured, so that specks, tips and notches for the corner filter
// appear along every boundary. The same every time.
std::unique_ptr<PaintedMesh> noisy_painting() {
  auto mesh = std::make_unique<PaintedMesh>(test::flat_grid(6, 6.0));
  mesh->paint_stroke(Stroke{
      0, {test::sample_at(Vec3(2, 2, 0), 0.9, 1), test::sample_at(Vec3(3, 2.5, 0), 0.9, 1)}});
  mesh->paint_stroke(Stroke{1, {test::sample_at(Vec3(4, 4, 0), 0.7, 2)}});
  mesh->paint_stroke(Stroke{2, {test::sample_at(Vec3(1.5, 4.5, 0), 0.5, 3)}});
  std::mt19937 rng(7);
  mesh->edit_as_step([&](SubdivisionForest& f) {
    for (NodeId id = 0; id < f.node_capacity(); ++id) {
      if (f.node(id).alive && f.node(id).is_leaf() && rng() % 25 == 0) {
        f.set_material(id, static_cast<Material>(rng() % 4));
      }
    }
  });
  return mesh;
}

void expect_same_leaves(const LeafMesh& a, const LeafMesh& b) {
  EXPECT_EQ(a.mesh.positions, b.mesh.positions);
  EXPECT_EQ(a.mesh.triangles, b.mesh.triangles);
  EXPECT_EQ(a.materials, b.materials);
  EXPECT_EQ(a.base_of, b.base_of);
}

void expect_same_curves(const std::vector<SmoothBoundary>& a,
                        const std::vector<SmoothBoundary>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].points, b[i].points) << "curve " << i;
    EXPECT_EQ(a[i].traced.left, b[i].traced.left);
    EXPECT_EQ(a[i].traced.right, b[i].traced.right);
    EXPECT_EQ(a[i].traced.closed, b[i].traced.closed);
  }
}

TEST(PaintingBoundaries, SameAsFilteringTheCornersAsAStepOfThePainting) {
  // What the command line did before there was one pipeline: the filter as an
  // undo step of the painting, then the leaves, then the curves.
  const std::unique_ptr<PaintedMesh> stepped = noisy_painting();
  CornerFilterResult by_step;
  stepped->edit_as_step([&](SubdivisionForest& f) { by_step = filter_sharp_corners(f); });
  const LeafMesh leaves = extract_leaf_mesh(stepped->forest());
  const std::vector<SmoothBoundary> curves = smooth_boundaries(leaves, stepped->surface());

  const std::unique_ptr<PaintedMesh> painting = noisy_painting();
  PaintingBoundaryOptions options;
  options.keep_filtered = true;
  const PaintingBoundaries got = smooth_painting_boundaries(*painting, options);
  ASSERT_TRUE(got.corners.has_value());
  EXPECT_GT(got.corners->reverted + got.corners->filled, 10u);  // the filter had work to do
  EXPECT_EQ(got.corners->reverted, by_step.reverted);
  EXPECT_EQ(got.corners->filled, by_step.filled);
  EXPECT_GT(curves.size(), 2u);
  expect_same_leaves(got.leaves, leaves);
  expect_same_curves(got.curves, curves);
  // The forest kept is the one the step left, family for family.
  ASSERT_TRUE(got.filtered.has_value());
  expect_same_leaves(extract_leaf_mesh(*got.filtered), leaves);
  EXPECT_EQ(got.filtered->leaf_count(), stepped->forest().leaf_count());
}

TEST(PaintingBoundaries, LeavesThePaintingAndItsHistoryAsTheyWere) {
  const std::unique_ptr<PaintedMesh> painting = noisy_painting();
  const SubdivisionForest before = painting->forest();
  const std::size_t steps = painting->history().undo_count();
  const std::size_t committed = painting->history().committed_count();
  const PaintingBoundaries got = smooth_painting_boundaries(*painting);
  ASSERT_TRUE(got.corners.has_value());
  EXPECT_GT(got.corners->reverted + got.corners->filled, 0u);
  EXPECT_TRUE(painting->forest() == before);
  EXPECT_EQ(painting->history().undo_count(), steps);
  EXPECT_EQ(painting->history().committed_count(), committed);
  EXPECT_EQ(painting->history().redo_count(), 0u);
  // Undo still takes back the last step the user made (the recolouring).
  ASSERT_TRUE(painting->undo());
  EXPECT_FALSE(painting->forest() == before);
}

TEST(PaintingBoundaries, WithoutTheFilterTracesThePaintingAsItIs) {
  const std::unique_ptr<PaintedMesh> painting = noisy_painting();
  PaintingBoundaryOptions options;
  options.filter_corners = false;
  options.keep_filtered = true;  // nothing to keep without the filter
  const PaintingBoundaries got = smooth_painting_boundaries(*painting, options);
  EXPECT_FALSE(got.corners.has_value());
  EXPECT_FALSE(got.filtered.has_value());
  const LeafMesh leaves = extract_leaf_mesh(painting->forest());
  expect_same_leaves(got.leaves, leaves);
  expect_same_curves(got.curves, smooth_boundaries(leaves, painting->surface()));
  // The filter would have changed them.
  const PaintingBoundaries filtered = smooth_painting_boundaries(*painting);
  EXPECT_NE(filtered.leaves.materials, got.leaves.materials);
}

TEST(PaintingBoundaries, PassesItsOptionsOn) {
  const std::unique_ptr<PaintedMesh> painting = noisy_painting();
  PaintingBoundaryOptions lenient;
  lenient.corners.threshold_degrees = 30.0;  // only the sharpest corners
  const PaintingBoundaries few = smooth_painting_boundaries(*painting, lenient);
  const PaintingBoundaries many = smooth_painting_boundaries(*painting);
  EXPECT_LT(few.corners->reverted + few.corners->filled,
            many.corners->reverted + many.corners->filled);
  PaintingBoundaryOptions on_staircase;
  on_staircase.curves.painted_side = PaintedSide::kUnknown;
  const PaintingBoundaries stair = smooth_painting_boundaries(*painting, on_staircase);
  ASSERT_EQ(stair.curves.size(), many.curves.size());
  EXPECT_NE(stair.curves[0].points, many.curves[0].points);
}

TEST(PaintingBoundaries, NamesItsStepsAsTheyStart) {
  const std::unique_ptr<PaintedMesh> painting = noisy_painting();
  std::vector<std::string> steps;
  smooth_painting_boundaries(*painting, {}, [&](const std::string& s) { steps.push_back(s); });
  EXPECT_EQ(steps, (std::vector<std::string>{"filtering sharp corners",
                                             "tracing and smoothing the boundaries"}));
  steps.clear();
  PaintingBoundaryOptions off;
  off.filter_corners = false;
  smooth_painting_boundaries(*painting, off, [&](const std::string& s) { steps.push_back(s); });
  EXPECT_EQ(steps, std::vector<std::string>{"tracing and smoothing the boundaries"});
}

TEST(PaintingBoundaries, SettlesAStrokeLeftPending) {
  PaintedMesh painting(test::flat_grid(6, 6.0));
  painting.begin_stroke();
  for (double x = 1.0; x <= 5.0; x += 0.25) painting.add_sample(test::sample_at({x, 3, 0}, 0.8, 1));
  painting.end_stroke();
  ASSERT_FALSE(painting.settled());
  const PaintingBoundaries got = smooth_painting_boundaries(painting);
  EXPECT_TRUE(painting.settled());
  ASSERT_EQ(got.curves.size(), 1u);
  EXPECT_TRUE(got.curves[0].traced.closed);
  // The filter straightened the stroke's staircase, and what it left
  // uniform merged back: fewer leaves than the painting has.
  EXPECT_GT(got.corners->reverted + got.corners->filled, 0u);
  EXPECT_LT(got.leaves.mesh.triangles.size(), painting.forest().leaf_count());
  PaintingBoundaryOptions as_it_is;
  as_it_is.filter_corners = false;
  EXPECT_EQ(smooth_painting_boundaries(painting, as_it_is).leaves.mesh.triangles.size(),
            painting.forest().leaf_count());
}

TEST(PaintingBoundaries, NothingPaintedGivesNoCurves) {
  PaintedMesh painting(test::flat_grid(4, 4.0));
  const PaintingBoundaries got = smooth_painting_boundaries(painting);
  EXPECT_TRUE(got.curves.empty());
  EXPECT_EQ(got.corners->reverted + got.corners->filled, 0u);
  EXPECT_EQ(got.leaves.mesh.triangles.size(), 32u);
}

TEST(PaintingBoundaries, BadOptionsThrowAndChangeNothing) {
  const std::unique_ptr<PaintedMesh> painting = noisy_painting();
  const SubdivisionForest before = painting->forest();
  PaintingBoundaryOptions bad_angle;
  bad_angle.corners.threshold_degrees = 0.0;
  EXPECT_THROW(smooth_painting_boundaries(*painting, bad_angle), InvalidInputError);
  PaintingBoundaryOptions bad_spacing;
  bad_spacing.curves.spacing = -1.0;
  EXPECT_THROW(smooth_painting_boundaries(*painting, bad_spacing), InvalidInputError);
  EXPECT_TRUE(painting->forest() == before);
}

}  // namespace
}  // namespace shotpaint
