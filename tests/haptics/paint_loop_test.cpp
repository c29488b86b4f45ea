#include "shotpaint/haptics/paint_loop.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "geometry/paint_test_meshes.h"
#include "shotpaint/geometry/io/stroke_file.h"
#include "shotpaint/geometry/paint/leaf_mesh.h"
#include "shotpaint/haptics/session_file.h"

namespace shotpaint::haptics {
namespace {

// Ticks of a stylus sliding along x on the plane z = 0 of a 4 x 4 grid, the
// paint button held for the first and third quarters of the way, lifted
// (out of contact) in between.
std::vector<ContactEvent> two_strokes() {
  std::vector<ContactEvent> out;
  for (int k = 0; k < 400; ++k) {
    ContactEvent e;
    e.tick = std::uint64_t(k);
    e.t_s = 1e-3 * k;
    e.tool = Vec3(0.5 + 3.0 * k / 400.0, 2.0, 0.0);
    e.force_n = Vec3(0.0, 0.0, 1.0);
    const int quarter = k / 100;
    e.contact = quarter != 1;
    e.buttons = quarter == 3 ? 0u : 1u;  // the last quarter touches without painting
    out.push_back(e);
  }
  return out;
}

TEST(PaintLoop, PaintsWhileTouchingWithTheButtonHeld) {
  PaintedMesh mesh(test::flat_grid(40, 4.0));
  PaintLoopOptions o;
  o.radius = 0.2;
  PaintLoop loop(mesh, o);
  std::size_t painted = 0;
  for (const ContactEvent& e : two_strokes()) painted += loop.apply(e) ? 1 : 0;
  loop.finish();
  EXPECT_EQ(loop.strokes(), 2u);
  EXPECT_EQ(painted, loop.painted().size());
  // One sample per spacing (0.25 R = 0.05) along each 0.75-long stretch;
  // the ticks are 0.0075 apart.
  EXPECT_GE(painted, 2u * 14u);
  EXPECT_LE(painted, 2u * 17u);
  for (std::size_t k = 1; k < loop.painted().size(); ++k) {
    const PaintedSample& a = loop.painted()[k - 1];
    const PaintedSample& b = loop.painted()[k];
    if (a.stroke == b.stroke) {
      EXPECT_GE((b.sample.position - a.sample.position).norm(), 0.05 - 1e-12);
    }
  }
  // Painted: two capsules about 0.75 + 0.4 long and 0.4 wide; nothing in the
  // lifted and unpressed quarters.
  const std::array<double, kMaterialCount> areas = mesh.material_areas();
  EXPECT_GT(areas[1], 2 * 0.7 * 0.36);
  EXPECT_LT(areas[1], 2 * (0.75 * 0.4 + 3.14159265358979 * 0.04));
  EXPECT_EQ(mesh.history().undo_count(), 2u);  // a stroke is one undo step
}

TEST(PaintLoop, AnUndoInTheMiddleOfAStrokeStartsANewOne) {
  PaintedMesh mesh(test::flat_grid(40, 4.0));
  PaintLoopOptions o;
  o.radius = 0.2;
  PaintLoop loop(mesh, o);
  const std::vector<ContactEvent> ticks = two_strokes();
  for (int k = 0; k < 50; ++k) loop.apply(ticks[k]);
  ASSERT_TRUE(mesh.stroke_open());
  ASSERT_TRUE(mesh.undo());  // as FreeCAD's Edit > Undo does, from the same thread
  EXPECT_FALSE(mesh.stroke_open());
  std::size_t painted = 0;
  for (int k = 50; k < 100; ++k) painted += loop.apply(ticks[k]) ? 1 : 0;
  loop.finish();
  EXPECT_GT(painted, 5u);
  EXPECT_EQ(loop.strokes(), 2u);
  EXPECT_EQ(mesh.history().undo_count(), 1u);  // the first half went with the undo
  // What is painted is the second half only (the tool went from x = 0.875 to
  // 1.24): nothing is left where the first half began, about x = 0.5.
  const SubdivisionForest& forest = mesh.forest();
  double first_half = 0.0, second_half = 0.0;
  for (NodeId root = 0; root < forest.base_triangle_count(); ++root) {
    forest.for_each_leaf(root, [&](NodeId id) {
      if (forest.node(id).material != 1) return;
      const auto c = forest.corners(id);
      ((c[0] + c[1] + c[2]).x() / 3.0 < 0.65 ? first_half : second_half) += forest.area(id);
    });
  }
  EXPECT_EQ(first_half, 0.0);
  EXPECT_GT(second_half, 0.3 * 0.36);
}

TEST(PaintLoop, AReplayedSessionPaintsExactlyWhatTheLiveLoopPainted) {
  PaintedMesh live(test::flat_grid(40, 4.0));
  PaintLoopOptions o;
  o.radius = 0.2;
  o.material = 3;
  PaintLoop loop(live, o);
  for (const ContactEvent& e : two_strokes()) loop.apply(e);
  loop.finish();
  const std::filesystem::path session = std::filesystem::path(SHOTPAINT_TEST_TMP) / "session.jsonl";
  write_session_jsonl(session, loop.painted());

  PaintedMesh offline(test::flat_grid(40, 4.0));
  const std::vector<Stroke> strokes = read_strokes_jsonl(session);
  ASSERT_EQ(strokes.size(), 2u);
  for (const Stroke& s : strokes) offline.paint_stroke(s);
  const LeafMesh a = extract_leaf_mesh(live.forest());
  const LeafMesh b = extract_leaf_mesh(offline.forest());
  ASSERT_EQ(a.mesh.triangles.size(), b.mesh.triangles.size());
  EXPECT_EQ(a.materials, b.materials);
  EXPECT_EQ(a.mesh.positions, b.mesh.positions);
  EXPECT_EQ(a.mesh.triangles, b.mesh.triangles);
}

TEST(PaintLoop, DrainsTheQueueAndTimesEachSample) {
  PaintedMesh mesh(test::flat_grid(20, 4.0));
  PaintLoopOptions o;
  o.radius = 0.3;
  o.paint_buttons = 0;  // paint whenever in contact
  PaintLoop loop(mesh, o);
  SpscRing<ContactEvent, HapticLoop::kContactCapacity> ring;
  for (ContactEvent e : two_strokes()) {
    e.clock_ns = monotonic_ns();
    ring.try_push(e);
  }
  const std::size_t painted = loop.step(ring);
  loop.finish();
  EXPECT_GT(painted, 0u);
  ContactEvent left;
  EXPECT_FALSE(ring.try_pop(left));
  EXPECT_EQ(loop.strokes(), 2u);  // the lifted quarter splits it; the unpressed one paints
  const Percentiles latency = loop.latency_us();
  EXPECT_GT(latency.p50, 0.0);
  EXPECT_GE(latency.max, latency.p50);
}

TEST(PaintLoop, BadOptionsAreRefused) {
  PaintedMesh mesh(test::flat_grid(4, 1.0));
  for (double bad : {0.0, -1.0, std::nan("")}) {
    PaintLoopOptions radius;
    radius.radius = bad;
    EXPECT_THROW(PaintLoop(mesh, radius), InvalidInputError);
    PaintLoopOptions spacing;
    spacing.spacing_fraction = bad;
    EXPECT_THROW(PaintLoop(mesh, spacing), InvalidInputError);
  }
  PaintLoopOptions base;
  base.material = 0;
  EXPECT_THROW(PaintLoop(mesh, base), InvalidInputError);
  PaintLoopOptions beyond;
  beyond.material = kMaterialCount;
  EXPECT_THROW(PaintLoop(mesh, beyond), InvalidInputError);
}

}  // namespace
}  // namespace shotpaint::haptics
