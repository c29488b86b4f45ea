#include "shotpaint/geometry/boundary/trim_resolution.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "geometry/paint_test_meshes.h"
#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/paint/painted_mesh.h"

namespace shotpaint {
namespace {

std::string message_of(const SubdivisionForest& forest, Material region,
                       const std::string& name = "") {
  try {
    trim_edge_length(forest, region, name);
  } catch (const InvalidInputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(TrimResolution, WholeBaseTrianglesGiveTheirLongestEdge) {
  const TriangleMesh mesh = test::flat_grid(20, 1.0);
  SubdivisionForest forest(mesh);
  for (NodeId root = 0; root < forest.base_triangle_count(); ++root) {
    const auto c = forest.corners(root);
    if ((c[0] + c[1] + c[2]).x() / 3.0 < 0.5) forest.set_material(root, 2);
  }
  EXPECT_NEAR(trim_edge_length(forest, 2), 0.05 * std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(trim_edge_length(forest, 0), 0.05 * std::sqrt(2.0), 1e-12);
}

TEST(TrimResolution, ABrushStrokeGivesItsOwnResolution) {
  PaintedMesh painting(test::flat_grid(10, 1.0));
  const double radius = 0.12;  // d' = 0.012, well under the grid's 0.1 cells
  painting.begin_stroke();
  for (int i = 0; i <= 10; ++i) {
    painting.add_sample(test::sample_at(Vec3(0.3 + 0.04 * i, 0.5, 0.0), radius, 1));
  }
  painting.end_stroke();
  painting.settle();
  const double d = 0.1 * radius;
  const double found = trim_edge_length(painting.forest(), 1);
  EXPECT_GE(found, d / std::sqrt(2.0) - 1e-12);
  EXPECT_LE(found, d + 1e-12);
}

TEST(TrimResolution, NoBoundaryIsRefusedWithTheReason) {
  const TriangleMesh mesh = test::flat_grid(4, 1.0);
  SubdivisionForest forest(mesh);
  EXPECT_EQ(message_of(forest, 1), "nothing is painted: no boundary to trim");
  forest.set_material(0, 3);
  EXPECT_EQ(message_of(forest, 1),
            "material 1 is nowhere on the part (it has materials 0, 3): no boundary to trim");
  EXPECT_EQ(message_of(forest, 1, "region 1 (--region)"),
            "region 1 (--region) is nowhere on the part (it has materials 0, 3): no boundary to "
            "trim");
  for (NodeId root = 0; root < forest.base_triangle_count(); ++root) forest.set_material(root, 3);
  EXPECT_EQ(message_of(forest, 3), "material 3 meets no other material: no boundary to trim");
  EXPECT_EQ(message_of(forest, 16), "material 16 is outside 0..15");
}

}  // namespace
}  // namespace shotpaint
