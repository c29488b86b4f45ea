#include "shotpaint/geometry/paint/painted_mesh.h"

#include <gtest/gtest.h>

#include <random>

#include "geometry/paint_test_meshes.h"
#include "shotpaint/geometry/boundary/corner_filter.h"
#include "shotpaint/geometry/errors.h"

namespace shotpaint {
namespace {

using test::sample_at;

void expect_closed_and_conforming(const PaintedMesh& mesh, const std::string& when) {
  const LeafMesh leaves = extract_leaf_mesh(mesh.forest());
  const auto c = test::census(leaves.mesh);
  EXPECT_EQ(c.boundary, 0u) << when;
  EXPECT_EQ(c.non_manifold, 0u) << when;
  EXPECT_EQ(c.misoriented, 0u) << when;
}

// Property test: a closed mesh stays closed and conforming through 10,000
// random strokes, undos and redos (fixed seed, so a failure reproduces).
TEST(PaintedMesh, TenThousandRandomStrokesKeepAClosedMeshClosed) {
  const TriangleMesh base = test::sphere(1);  // 32 triangles
  // Coarser subdivision than the defaults keeps 10,000 strokes fast; the
  // topology rules do not depend on these factors.
  BrushOptions options;
  options.influence_factor = 1.5;
  options.edge_factor = 0.3;
  PaintedMesh mesh(base, options);
  const TriangleBvh surface(base);
  std::mt19937 rng(2026);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> radius(0.02, 0.4);
  std::size_t undos = 0, redos = 0, peak_leaves = 0;
  for (int i = 0; i < 10000; ++i) {
    const int action = static_cast<int>(rng() % 20);
    if (action == 0) {
      undos += mesh.undo();
    } else if (action == 1) {
      redos += mesh.redo();
    } else {
      Stroke s{i, {}};
      Vec3 p = Vec3(n(rng), n(rng), n(rng)).normalized();
      const double r = radius(rng);
      const Material m = static_cast<Material>(rng() % 4);
      for (int k = 0, count = 1 + static_cast<int>(rng() % 3); k < count; ++k) {
        s.samples.push_back(sample_at(surface.closest_point(p).point, r, m));
        p = (p + r * Vec3(n(rng), n(rng), n(rng))).normalized();
      }
      if (rng() % 2) {
        mesh.paint_stroke(s);
      } else {
        // Sample by sample, leaving the stroke's merges to later samples.
        mesh.begin_stroke();
        for (const StrokeSample& sample : s.samples) mesh.add_sample(sample);
        mesh.end_stroke();
      }
    }
    peak_leaves = std::max(peak_leaves, mesh.forest().leaf_count());
    if (i % 1000 == 999) {
      expect_closed_and_conforming(mesh, "after step " + std::to_string(i));
      test::expect_neighbor_links(mesh.forest());
    }
  }
  EXPECT_GT(undos, 100u);
  EXPECT_GT(redos, 10u);
  EXPECT_GT(peak_leaves, 1000u);
}

TEST(PaintedMesh, RejectsBadSamplesWithoutChangingAnything) {
  PaintedMesh mesh(test::flat_grid(4, 4.0));
  const SubdivisionForest before = mesh.forest();
  const Vec3 p(2, 2, 0);
  for (double r : {0.0, -1.0, std::nan(""), std::numeric_limits<double>::infinity(), 1e6, 1e-9}) {
    EXPECT_THROW(mesh.paint_stroke(Stroke{0, {sample_at(p, r, 1)}}), InvalidInputError) << r;
  }
  EXPECT_THROW(mesh.paint_stroke(Stroke{0, {sample_at(p, 1.0, 16)}}), InvalidInputError);
  EXPECT_THROW(mesh.paint_stroke(Stroke{0, {sample_at(Vec3(2, std::nan(""), 0), 1.0, 1)}}),
               InvalidInputError);
  // A bad sample in the middle of a stroke takes back the samples before it.
  EXPECT_THROW(mesh.paint_stroke(Stroke{0, {sample_at(p, 0.5, 1), sample_at(p, -0.5, 1)}}),
               InvalidInputError);
  EXPECT_TRUE(mesh.forest() == before);
  EXPECT_EQ(mesh.history().undo_count(), 0u);
  EXPECT_EQ(mesh.history().redo_count(), 0u);  // nor can a failed stroke be redone
}

TEST(PaintedMesh, RejectsBadOptions) {
  BrushOptions o;
  o.edge_factor = 1.5;
  EXPECT_THROW(PaintedMesh(test::flat_grid(1, 1.0), o), InvalidInputError);
  o = BrushOptions{};
  o.influence_factor = 0.5;
  EXPECT_THROW(PaintedMesh(test::flat_grid(1, 1.0), o), InvalidInputError);
}

TEST(PaintedMesh, MemoryFollowsDetailNotHistory) {
  // Painting the same spot over and over must not grow the mesh.
  PaintedMesh mesh(test::flat_grid(8, 8.0));
  mesh.paint_stroke(Stroke{0, {sample_at(Vec3(4.1, 3.9, 0), 0.8, 1)}});
  const std::size_t after_first = mesh.forest().leaf_count();
  for (int i = 1; i < 50; ++i)
    mesh.paint_stroke(Stroke{i, {sample_at(Vec3(4.1, 3.9, 0), 0.8, 1 + i % 2)}});
  mesh.paint_stroke(Stroke{99, {sample_at(Vec3(4.1, 3.9, 0), 0.8, 1)}});
  EXPECT_EQ(mesh.forest().leaf_count(), after_first);
}

// A stroke of `count` samples along +x from `from`, painted sample by sample.
void paint_line(PaintedMesh& mesh, const Vec3& from, int count, double radius, Material m) {
  mesh.begin_stroke();
  for (int i = 0; i < count; ++i) {
    mesh.add_sample(sample_at(from + Vec3(0.5 * radius * i, 0, 0), radius, m));
  }
  mesh.end_stroke();
}

TEST(PaintedMesh, LiftingTheBrushLeavesMergesThatSettleFinishesInTheSameStep) {
  PaintedMesh mesh(test::flat_grid(8, 8.0));
  const SubdivisionForest before = mesh.forest();
  paint_line(mesh, Vec3(2.1, 3.9, 0), 6, 0.6, 1);
  EXPECT_FALSE(mesh.settled());
  const std::size_t unsettled = mesh.forest().leaf_count();
  const std::size_t merges = mesh.settle();
  EXPECT_GT(merges, 0u);
  EXPECT_TRUE(mesh.settled());
  EXPECT_LT(mesh.forest().leaf_count(), unsettled);
  const SubdivisionForest settled = mesh.forest();
  EXPECT_EQ(mesh.history().undo_count(), 1u);  // the merges joined the stroke's step
  ASSERT_TRUE(mesh.undo());
  EXPECT_TRUE(mesh.forest() == before);
  ASSERT_TRUE(mesh.redo());
  EXPECT_TRUE(mesh.forest() == settled);
}

TEST(PaintedMesh, UndoSettlesFirstSoItTakesBackTheWholeStroke) {
  PaintedMesh mesh(test::flat_grid(8, 8.0));
  paint_line(mesh, Vec3(2.1, 2.1, 0), 4, 0.6, 2);
  mesh.settle();
  const SubdivisionForest after_first = mesh.forest();
  paint_line(mesh, Vec3(2.1, 5.9, 0), 4, 0.6, 1);
  ASSERT_FALSE(mesh.settled());
  ASSERT_TRUE(mesh.undo());
  EXPECT_TRUE(mesh.forest() == after_first);
}

TEST(PaintedMesh, LaterSamplesFinishAFinishedStrokesMergesAFewAtATime) {
  BrushOptions options;
  options.settle_visits_per_sample = 40;
  PaintedMesh spread(test::flat_grid(8, 8.0), options);
  PaintedMesh reference(test::flat_grid(8, 8.0));
  paint_line(spread, Vec3(1.1, 1.9, 0), 6, 0.5, 1);
  paint_line(reference, Vec3(1.1, 1.9, 0), 6, 0.5, 1);
  reference.settle();
  ASSERT_FALSE(spread.settled());
  // A second stroke far away: each of its samples takes a share of the backlog.
  int samples = 0;
  spread.begin_stroke();
  reference.begin_stroke();
  for (; samples < 400 && !(spread.settled() && samples > 0); ++samples) {
    const StrokeSample s = sample_at(Vec3(6.5, 6.5, 0), 0.5, 2);
    spread.add_sample(s);
    reference.add_sample(s);
  }
  spread.end_stroke();
  reference.end_stroke();
  EXPECT_GT(samples, 3);  // spread over several samples, not done in one
  spread.settle();
  reference.settle();
  EXPECT_EQ(spread.forest().leaf_count(), reference.forest().leaf_count());
  EXPECT_EQ(spread.material_areas(), reference.material_areas());
}

TEST(PaintedMesh, AnEditRunAsAStepIsUndoneAsOne) {
  // The corner filter through edit_as_step: one undo step, exactly undone.
  PaintedMesh mesh(test::flat_grid(8, 8.0));
  mesh.paint_stroke(Stroke{0, {sample_at(Vec3(4.1, 3.9, 0), 0.8, 1)}});
  const SubdivisionForest painted = mesh.forest();
  CornerFilterResult r;
  const bool changed =
      mesh.edit_as_step([&](SubdivisionForest& f) { r = filter_sharp_corners(f); });
  ASSERT_TRUE(changed);
  ASSERT_GT(r.reverted + r.filled, 0u);
  EXPECT_EQ(mesh.history().undo_count(), 2u);
  const SubdivisionForest filtered = mesh.forest();
  ASSERT_TRUE(mesh.undo());
  EXPECT_TRUE(mesh.forest() == painted);
  ASSERT_TRUE(mesh.redo());
  EXPECT_TRUE(mesh.forest() == filtered);
  // An edit that throws leaves nothing behind.
  EXPECT_THROW(mesh.edit_as_step([](SubdivisionForest& f) {
    f.set_material(0, 3);
    throw InvalidInputError("stop");
  }),
               InvalidInputError);
  EXPECT_TRUE(mesh.forest() == filtered);
  EXPECT_EQ(mesh.history().undo_count(), 2u);
  EXPECT_FALSE(mesh.redo());  // the failed edit does not come back
  EXPECT_TRUE(mesh.forest() == filtered);
}

TEST(PaintedMesh, AnEditTakenBackShowsItsResultAndLeavesNothingBehind) {
  PaintedMesh mesh(test::flat_grid(8, 8.0));
  mesh.paint_stroke(Stroke{0, {sample_at(Vec3(4.1, 3.9, 0), 0.8, 1)}});
  const SubdivisionForest painted = mesh.forest();
  const std::size_t steps = mesh.history().undo_count();

  // What the same edit leaves when it is made as a step.
  PaintedMesh stepped(test::flat_grid(8, 8.0));
  stepped.paint_stroke(Stroke{0, {sample_at(Vec3(4.1, 3.9, 0), 0.8, 1)}});
  stepped.edit_as_step([](SubdivisionForest& f) { filter_sharp_corners(f); });

  mesh.track_changes(true);
  std::size_t seen_leaves = 0;
  CornerFilterResult r;
  mesh.edit_then_take_back([&](SubdivisionForest& f) { r = filter_sharp_corners(f); },
                           [&](const SubdivisionForest& f) {
                             seen_leaves = f.leaf_count();
                             EXPECT_TRUE(extract_leaf_mesh(f).materials ==
                                         extract_leaf_mesh(stepped.forest()).materials);
                           });
  ASSERT_GT(r.reverted + r.filled, 0u);
  // The look saw the filtered painting with its uniform families merged back...
  EXPECT_EQ(seen_leaves, stepped.forest().leaf_count());
  EXPECT_LT(seen_leaves, painted.leaf_count());
  // ...and the painting, its history and its redo side are as they were.
  EXPECT_TRUE(mesh.forest() == painted);
  EXPECT_EQ(mesh.history().undo_count(), steps);
  EXPECT_EQ(mesh.history().redo_count(), 0u);
  ASSERT_TRUE(mesh.undo());
  EXPECT_EQ(mesh.material_areas()[1], 0.0);  // undo took back the stroke, not a filter

  // A throw from either half takes the edit back too.
  ASSERT_TRUE(mesh.redo());
  const SubdivisionForest redone = mesh.forest();
  EXPECT_THROW(mesh.edit_then_take_back([](SubdivisionForest& f) { filter_sharp_corners(f); },
                                        [](const SubdivisionForest&) { throw TopologyError("x"); }),
               TopologyError);
  EXPECT_TRUE(mesh.forest() == redone);
  EXPECT_THROW(mesh.edit_then_take_back(
                   [](SubdivisionForest& f) {
                     f.set_material(0, 3);
                     throw InvalidInputError("stop");
                   },
                   [](const SubdivisionForest&) {}),
               InvalidInputError);
  EXPECT_TRUE(mesh.forest() == redone);

  // Not in the middle of a stroke.
  mesh.begin_stroke();
  EXPECT_THROW(mesh.edit_then_take_back([](SubdivisionForest&) {}, [](const SubdivisionForest&) {}),
               InvalidInputError);
  mesh.end_stroke();
}

}  // namespace
}  // namespace shotpaint
