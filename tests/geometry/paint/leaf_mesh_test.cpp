#include "shotpaint/geometry/paint/leaf_mesh.h"

#include <gtest/gtest.h>

#include <vector>

#include "geometry/paint_test_meshes.h"
#include "shotpaint/geometry/paint/painted_mesh.h"

namespace shotpaint {
namespace {

TEST(LeafMesh, UnpaintedForestIsItsBaseMesh) {
  const TriangleMesh base = test::flat_grid(3, 3.0);
  const LeafMesh leaves = extract_leaf_mesh(SubdivisionForest(base));
  ASSERT_EQ(leaves.mesh.triangles.size(), base.triangles.size());
  EXPECT_EQ(leaves.mesh.positions.size(), base.positions.size());
  for (std::size_t t = 0; t < base.triangles.size(); ++t) {
    EXPECT_EQ(leaves.base_of[t], t);
    EXPECT_EQ(leaves.materials[t], 0);
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(leaves.mesh.positions[leaves.mesh.triangles[t][k]],
                base.positions[base.triangles[t][k]]);
    }
  }
}

TEST(LeafMesh, AreasPerMaterialSumToThePart) {
  // A 4 x 4 grid of unit cells: two triangles of area 1/2 each per cell.
  LeafMesh leaves = extract_leaf_mesh(SubdivisionForest(test::flat_grid(4, 4.0)));
  leaves.materials[0] = 3;
  leaves.materials[1] = 3;
  leaves.materials[5] = 7;
  leaves.materials[6] = kMaterialCount;  // no material: counted nowhere
  const auto areas = leaf_material_areas(leaves);
  EXPECT_DOUBLE_EQ(areas[3], 1.0);
  EXPECT_DOUBLE_EQ(areas[7], 0.5);
  EXPECT_DOUBLE_EQ(areas[0], 16.0 - 1.0 - 0.5 - 0.5);
  double sum = 0.0;
  for (double a : areas) sum += a;
  EXPECT_DOUBLE_EQ(sum, 15.5);
}

TEST(LeafMesh, PaintedNormalSumIsTwiceTheAreaAlongTheNormal) {
  LeafMesh leaves = extract_leaf_mesh(SubdivisionForest(test::flat_grid(4, 4.0)));
  for (int t = 0; t < 6; ++t) leaves.materials[t] = 2;
  const Vec3 sum = painted_normal_sum(leaves, 2);
  EXPECT_NEAR(sum.z(), 2.0 * 3.0, 1e-12);  // six triangles of area 1/2
  EXPECT_NEAR(sum.x(), 0.0, 1e-12);
  EXPECT_NEAR(sum.y(), 0.0, 1e-12);
  EXPECT_EQ(painted_normal_sum(leaves, 5), Vec3::Zero());

  // A closed box: the normals of all its faces cancel out.
  LeafMesh box = extract_leaf_mesh(SubdivisionForest(test::box(Vec3::Zero(), Vec3(1, 2, 3))));
  for (Material& m : box.materials) m = 1;
  EXPECT_LT(painted_normal_sum(box, 1).norm(), 1e-12);
}

TEST(LeafMesh, LeavesOfAPaintingCoverTheBaseExactly) {
  PaintedMesh painting(test::flat_grid(6, 6.0));
  painting.paint_stroke({0, {test::sample_at({3.0, 3.0, 0.0}, 1.2, 4)}});
  const LeafMesh leaves = extract_leaf_mesh(painting.forest());
  EXPECT_GT(leaves.mesh.triangles.size(), 72u);  // refined near the tool's edge
  const auto areas = leaf_material_areas(leaves);
  EXPECT_NEAR(areas[0] + areas[4], 36.0, 1e-9);
  EXPECT_GT(areas[4], 0.0);
  EXPECT_NEAR(areas[4], painting.material_areas()[4], 1e-9);
}

}  // namespace
}  // namespace shotpaint
