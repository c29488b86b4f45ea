#include "shotpaint/export/mesh_split/split_painted_mesh.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <string>
#include <vector>

#include "geometry/paint_test_meshes.h"
#include "shotpaint/geometry/boundary/curve_repaint.h"
#include "shotpaint/geometry/errors.h"

namespace shotpaint {
namespace {

// A closed sphere of radius 5 with a cap painted by three overlapping dabs.
std::unique_ptr<PaintedMesh> painted_sphere() {
  TriangleMesh mesh = test::sphere(3);
  for (Vec3& p : mesh.positions) p *= 5.0;
  auto painting = std::make_unique<PaintedMesh>(std::move(mesh));
  long id = 0;
  for (const Vec3& towards : {Vec3(0, 0, 1), Vec3(0.3, 0, 1), Vec3(0, 0.3, 1)}) {
    StrokeSample s;
    s.position = painting->surface().closest_point(5.0 * towards.normalized() * 1.01).point;
    s.radius = 2.0;
    s.material = 1;
    painting->paint_stroke({id++, {s}});
  }
  return painting;
}

std::vector<std::array<double, 3>> sorted(const std::vector<Vec3>& points) {
  std::vector<std::array<double, 3>> out;
  for (const Vec3& p : points) out.push_back({p.x(), p.y(), p.z()});
  std::sort(out.begin(), out.end());
  return out;
}

TEST(SplitPaintedMesh, SameBodiesAsItsStepsTakenOneByOne) {
  SplitOptions options;
  options.thickness = 0.3;
  const std::unique_ptr<PaintedMesh> by_hand = painted_sphere();
  const PaintingBoundaries traced = smooth_painting_boundaries(*by_hand);
  const LeafMesh repainted = repaint_to_curves(traced.leaves, traced.curves).mesh;
  const MeshSplitResult expected = split_mesh(repainted, traced.curves, MaterialTable{}, options);

  const std::unique_ptr<PaintedMesh> painting = painted_sphere();
  const SubdivisionForest before = painting->forest();
  std::vector<std::string> steps;
  options.on_step = [&](const std::string& s) { steps.push_back(s); };
  const PaintedMeshSplit got = split_painted_mesh(*painting, MaterialTable{}, options);
  EXPECT_TRUE(painting->forest() == before);  // the painting is left as it was
  EXPECT_EQ(steps, (std::vector<std::string>{"filtering sharp corners",
                                             "tracing and smoothing the boundaries",
                                             "repainting to the curves", "splitting with CGAL"}));
  ASSERT_EQ(got.split.bodies.size(), 2u);
  ASSERT_EQ(expected.bodies.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(got.split.bodies[i].name, expected.bodies[i].name);
    // CGAL numbers the vertices of its results in an order of its own that
    // changes from run to run; the bodies are the same point for point.
    EXPECT_EQ(sorted(got.split.bodies[i].mesh.positions),
              sorted(expected.bodies[i].mesh.positions));
    EXPECT_EQ(got.split.bodies[i].mesh.triangles.size(), expected.bodies[i].mesh.triangles.size());
    EXPECT_NEAR(got.split.report.bodies[i].volume, expected.report.bodies[i].volume,
                1e-12 * expected.report.bodies[i].volume);
    EXPECT_TRUE(got.split.report.bodies[i].valid);
    EXPECT_TRUE(got.split.report.bodies[i].closed);
  }
  EXPECT_EQ(got.split.bodies[1].name, "Paint 1 skin");
  EXPECT_EQ(got.repainted.materials, repainted.materials);
  EXPECT_LT(got.split.report.volume_sum_error, 1e-6);
}

TEST(SplitPaintedMesh, BadOptionsAreRefusedBeforeTheBooleans) {
  const std::unique_ptr<PaintedMesh> painting = painted_sphere();
  SplitOptions too_thick;
  too_thick.thickness = 11.0;  // the sphere is 10 across
  try {
    split_painted_mesh(*painting, MaterialTable{}, too_thick);
    ADD_FAILURE() << "split";
  } catch (const InvalidInputError& e) {
    EXPECT_NE(std::string(e.what()).find("does not fit"), std::string::npos) << e.what();
  }
  PaintedMesh unpainted(test::sphere(2));
  EXPECT_THROW(split_painted_mesh(unpainted, MaterialTable{}, SplitOptions{}), InvalidInputError);
}

}  // namespace
}  // namespace shotpaint
