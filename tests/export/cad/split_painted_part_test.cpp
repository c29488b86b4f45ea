#include "shotpaint/export/cad/split_painted_part.h"

#include <gtest/gtest.h>

#include <BRepPrimAPI_MakeBox.hxx>
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <string>
#include <vector>

#include "export/export_test_support.h"
#include "occt_part.h"
#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/io/painted_3mf.h"

namespace shotpaint {
namespace {

// A 40 x 20 x 10 box, tessellated, painted with a dab on its top face
// (a few dabs more around it, so the corner filter finds work).
struct PaintedBox {
  BrepPart part = make_part(BRepPrimAPI_MakeBox(40.0, 20.0, 10.0).Shape());
  TessellatedPart mesh = tessellate(part);
  PaintedMesh painting{mesh.mesh};
};

void paint_dabs(PaintedMesh& painting) {
  long id = 0;
  for (const Vec3& at : {Vec3(20, 10, 10), Vec3(24.5, 10, 10), Vec3(20, 13.5, 10)}) {
    StrokeSample s;
    s.position = at;
    s.radius = 3.0;
    s.material = 1;
    painting.paint_stroke({id++, {s}});
  }
}

std::vector<std::string> body_names(const BrepSplitResult& r) {
  std::vector<std::string> out;
  for (const BodyReport& b : r.report.bodies) out.push_back(b.name);
  return out;
}

TEST(PaintingOnPart, TheTessellationItWasMadeOnPasses) {
  PaintedBox b;
  EXPECT_NO_THROW(require_painting_on_part(b.painting, b.mesh, "split", "the box"));
}

TEST(PaintingOnPart, APaintingSavedAndReadBackPasses) {
  PaintedBox b;
  paint_dabs(b.painting);
  const auto file = test::scratch("painting_on_part.3mf");
  write_painted_3mf(file, b.painting.forest(), MaterialTable{});
  Painted3mf read = read_painted_3mf(file);
  const PaintedMesh again(std::move(read.base));
  EXPECT_EQ(again.base().positions, b.mesh.mesh.positions);  // shortest round-trip decimals
  EXPECT_NO_THROW(require_painting_on_part(again, b.mesh, "--paint p.3mf", "box.step"));
}

TEST(PaintingOnPart, AnotherTessellationOfThePartPasses) {
  PaintedBox b;
  TessellationOptions finer;
  finer.linear_deflection = 0.25 * b.mesh.linear_deflection;
  const TessellatedPart other = tessellate(b.part, finer);
  const PaintedMesh painting(other.mesh);
  EXPECT_NO_THROW(require_painting_on_part(painting, b.mesh, "split", "the box"));
}

TEST(PaintingOnPart, APaintingOfAnotherPartIsRefusedByBothNames) {
  PaintedBox b;
  TriangleMesh moved = b.mesh.mesh;
  for (Vec3& p : moved.positions) p.x() += 0.5;  // same size, elsewhere
  const std::string m = test::message_of([&] {
    require_painting_on_part(PaintedMesh(moved), b.mesh, "--paint other.3mf", "box.step");
  });
  EXPECT_EQ(m.rfind("--paint other.3mf: the painting lies elsewhere than box.step", 0), 0u) << m;
  EXPECT_NE(m.find("tessellation"), std::string::npos) << m;
  // A smaller part inside this one: every point of it lies off the box's surface.
  const BrepPart cylinder = make_part(BRepPrimAPI_MakeCylinder(4.0, 8.0).Shape());
  const PaintedMesh inside(tessellate(cylinder).mesh);
  EXPECT_THROW(require_painting_on_part(inside, b.mesh, "split", "the box"), InvalidInputError);
  // Half of the box: its points lie on the box, but not the other way round.
  TriangleMesh half;
  half.positions = b.mesh.mesh.positions;
  for (const Tri& t : b.mesh.mesh.triangles) {
    if (b.mesh.mesh.positions[t[0]].z() > 9.99 && b.mesh.mesh.positions[t[1]].z() > 9.99 &&
        b.mesh.mesh.positions[t[2]].z() > 9.99) {
      half.triangles.push_back(t);
    }
  }
  ASSERT_FALSE(half.triangles.empty());
  const std::string h = test::message_of(
      [&] { require_painting_on_part(PaintedMesh(half), b.mesh, "split", "the box"); });
  EXPECT_NE(h.find("a point of the part is"), std::string::npos) << h;
}

TEST(SplitPaintedPart, SameBodiesAsItsStepsTakenOneByOne) {
  PaintedBox by_hand, pipeline;
  paint_dabs(by_hand.painting);
  paint_dabs(pipeline.painting);
  SplitOptions options;
  options.thickness = 1.0;
  const PaintingBoundaries traced = smooth_painting_boundaries(by_hand.painting);
  ASSERT_GT(traced.corners->reverted + traced.corners->filled, 0u);
  const BrepSplitResult expected = split_part(by_hand.part, by_hand.mesh, traced.leaves,
                                              traced.curves, MaterialTable{}, options);

  std::vector<std::string> steps;
  options.on_step = [&](const std::string& s) { steps.push_back(s); };
  const SubdivisionForest before = pipeline.painting.forest();
  const PaintedPartSplit got =
      split_painted_part(pipeline.part, pipeline.mesh, pipeline.painting, MaterialTable{}, options);
  EXPECT_TRUE(pipeline.painting.forest() == before);  // the painting is left as it was
  ASSERT_EQ(body_names(got.split), (std::vector<std::string>{"substrate", "Paint 1 skin"}));
  EXPECT_EQ(body_names(got.split), body_names(expected));
  for (std::size_t i = 0; i < expected.report.bodies.size(); ++i) {
    EXPECT_EQ(got.split.report.bodies[i].volume, expected.report.bodies[i].volume) << i;
  }
  EXPECT_EQ(got.boundaries.curves.size(), traced.curves.size());
  ASSERT_GE(steps.size(), 4u);
  EXPECT_EQ(steps[0], "filtering sharp corners");
  EXPECT_EQ(steps[1], "tracing and smoothing the boundaries");
  EXPECT_EQ(steps[2], "checking the part and the painting");
  EXPECT_EQ(steps[steps.size() - 2], "checking the bodies");
  EXPECT_EQ(steps.back(), "cutting faces for FreeCAD's volumes");
}

TEST(SplitPaintedPart, RefusesAPaintingOfAnotherPartBeforeAnyWork) {
  PaintedBox b;
  TriangleMesh moved = b.mesh.mesh;
  for (Vec3& p : moved.positions) p.z() += 100.0;
  PaintedMesh elsewhere(moved);
  paint_dabs(elsewhere);  // misses: nothing painted there, and it does not matter
  std::vector<std::string> steps;
  SplitOptions options;
  options.on_step = [&](const std::string& s) { steps.push_back(s); };
  const std::string m = test::message_of(
      [&] { split_painted_part(b.part, b.mesh, elsewhere, MaterialTable{}, options); });
  EXPECT_EQ(m.rfind("split: the painting lies elsewhere than the part", 0), 0u) << m;
  EXPECT_TRUE(steps.empty());
}

TEST(SplitPaintedPart, ACancelFromTheProgressCallbackStopsIt) {
  PaintedBox b;
  paint_dabs(b.painting);
  SplitOptions options;
  options.on_step = [](const std::string& s) {
    if (s == "checking the part and the painting") throw std::runtime_error("cancelled");
  };
  EXPECT_THROW(split_painted_part(b.part, b.mesh, b.painting, MaterialTable{}, options),
               std::runtime_error);
}

}  // namespace
}  // namespace shotpaint
