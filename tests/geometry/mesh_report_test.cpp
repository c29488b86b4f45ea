#include "shotpaint/geometry/mesh_report.h"

#include <gtest/gtest.h>

#include <cmath>

#include "geometry/test_meshes.h"
#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/io/mesh_io.h"

namespace shotpaint {
namespace {

TEST(MeshReport, CubeIsClosedAndClean) {
  const MeshReport report = analyze_mesh(test::make_cube(Vec3(1, 2, 3), 2.0));
  EXPECT_EQ(report.triangles, 12u);
  EXPECT_EQ(report.vertices, 8u);
  EXPECT_EQ(report.components, 1u);
  EXPECT_EQ(report.boundary_edges, 0u);
  EXPECT_EQ(report.non_manifold_edges, 0u);
  EXPECT_EQ(report.degenerate_faces, 0u);
  EXPECT_EQ(report.t_junctions, 0u);
  EXPECT_TRUE(report.closed);
  EXPECT_DOUBLE_EQ(report.area, 24.0);
  EXPECT_EQ(report.bounds.min, Vec3(1, 2, 3));
  EXPECT_EQ(report.bounds.max, Vec3(3, 4, 5));
}

TEST(MeshReport, CountsComponentsAndOnlyUsedVertices) {
  TriangleMesh two = test::concatenate(test::make_cube(), test::make_cube(Vec3(5, 0, 0)));
  two.positions.push_back(Vec3(100, 100, 100));  // used by no triangle
  const MeshReport report = analyze_mesh(two);
  EXPECT_EQ(report.components, 2u);
  EXPECT_EQ(report.vertices, 16u);
  EXPECT_TRUE(report.closed);
  EXPECT_EQ(report.bounds.max, Vec3(6, 1, 1));
}

TEST(MeshReport, RemovedTriangleOpensTheCube) {
  TriangleMesh cube = test::make_cube();
  cube.triangles.pop_back();
  const MeshReport report = analyze_mesh(cube);
  EXPECT_EQ(report.boundary_edges, 3u);
  EXPECT_EQ(report.t_junctions, 0u);
  EXPECT_FALSE(report.closed);
}

TEST(MeshReport, ThreeTrianglesOnOneEdgeAreNonManifold) {
  TriangleMesh fan;
  fan.positions = {Vec3(0, 0, 0), Vec3(0, 0, 1), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(-1, -1, 0)};
  fan.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  const MeshReport report = analyze_mesh(fan);
  EXPECT_EQ(report.non_manifold_edges, 1u);
  EXPECT_EQ(report.boundary_edges, 6u);
  EXPECT_EQ(report.components, 1u);
  EXPECT_FALSE(report.closed);

  // A closed cube with a fin glued to one of its edges: no boundary is
  // open on the cube, yet it is not closed.
  TriangleMesh finned = test::make_cube();
  finned.positions.push_back(Vec3(-1, -1, 0.5));
  finned.triangles.push_back({0, 4, 8});
  const MeshReport finned_report = analyze_mesh(finned);
  EXPECT_EQ(finned_report.non_manifold_edges, 1u);
  EXPECT_EQ(finned_report.boundary_edges, 2u);
  EXPECT_FALSE(finned_report.closed);
}

TEST(MeshReport, DegenerateFacesAreCountedNotDropped) {
  TriangleMesh mesh = test::make_cube();
  mesh.positions.push_back(Vec3(0.5, 0, 0));  // on the cube's edge 0-1
  mesh.triangles.push_back({0, 0, 1});        // repeated corner
  mesh.triangles.push_back({0, 8, 1});        // three collinear corners
  const MeshReport report = analyze_mesh(mesh);
  EXPECT_EQ(report.triangles, 14u);
  EXPECT_EQ(report.degenerate_faces, 2u);
  EXPECT_DOUBLE_EQ(report.area, 6.0);
}

// A large triangle over two small ones whose shared corner sits on its base:
// the classic crack left by refining one side of an edge only.
TriangleMesh t_junction_strip(double offset_of_middle) {
  TriangleMesh mesh;
  mesh.positions = {Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(1, 1, 0), Vec3(1, offset_of_middle, 0),
                    Vec3(1, -1, 0)};
  mesh.triangles = {{0, 1, 2}, {0, 4, 3}, {3, 4, 1}};
  return mesh;
}

TEST(MeshReport, FindsTJunctionOnlyWhenTheVertexIsOnTheEdge) {
  const MeshReport report = analyze_mesh(t_junction_strip(0.0));
  EXPECT_EQ(report.t_junctions, 1u);
  EXPECT_EQ(report.boundary_edges, 7u);
  EXPECT_EQ(report.components, 2u);  // the crack separates the two sides

  EXPECT_EQ(analyze_mesh(t_junction_strip(1e-6)).t_junctions, 0u);
  EXPECT_EQ(analyze_mesh(t_junction_strip(-1e-6)).t_junctions, 0u);
  // Within 1e-9 of the edge length (2) still counts.
  EXPECT_EQ(analyze_mesh(t_junction_strip(1e-9)).t_junctions, 1u);
}

TEST(MeshReport, FindsEveryTJunctionAlongALongEdge) {
  // One triangle with a base of length 10 above ten unit triangles: the nine
  // inner base vertices lie on the long edge, which spans many grid cells.
  const int pieces = 10;
  TriangleMesh mesh;
  for (int k = 0; k <= pieces; ++k) mesh.positions.push_back(Vec3(k, 0, 0));
  const auto apex = static_cast<std::uint32_t>(mesh.positions.size());
  mesh.positions.push_back(Vec3(5, 5, 0));
  mesh.triangles.push_back({0, static_cast<std::uint32_t>(pieces), apex});
  for (int k = 0; k < pieces; ++k) {
    mesh.positions.push_back(Vec3(k + 0.5, -1, 0));
    const auto below = static_cast<std::uint32_t>(mesh.positions.size() - 1);
    mesh.triangles.push_back(
        {static_cast<std::uint32_t>(k), below, static_cast<std::uint32_t>(k + 1)});
  }
  const MeshReport report = analyze_mesh(mesh);
  EXPECT_EQ(report.t_junctions, 9u);
  EXPECT_EQ(report.components, 11u);
}

TEST(MeshReport, RejectsBadIndicesAndPositions) {
  TriangleMesh mesh = test::make_cube();
  mesh.triangles.push_back({0, 1, 8});
  EXPECT_THROW(analyze_mesh(mesh), InvalidInputError);
  mesh.positions.push_back(Vec3(0, std::nan(""), 0));
  EXPECT_THROW(analyze_mesh(mesh), InvalidInputError);
  mesh.positions.back().y() = 0.0;
  EXPECT_EQ(analyze_mesh(mesh).triangles, 13u);
}

// SOURCES.md lists 35,947 vertices: that is how many the file stores. 1,113 of
// them belong to no triangle, and the report counts used vertices only.
TEST(MeshReport, StanfordBunnyMatchesItsPublishedCounts) {
  const TriangleMesh bunny = read_mesh(SHOTPAINT_MESH_DIR "/stanford-bunny.obj");
  ASSERT_EQ(bunny.positions.size(), 35947u);
  const MeshReport report = analyze_mesh(bunny);
  EXPECT_EQ(report.triangles, 69451u);
  EXPECT_EQ(report.vertices, 34834u);
  EXPECT_EQ(report.boundary_edges, 223u);
  EXPECT_FALSE(report.closed);
}

TEST(MeshReport, FandiskIsClosed) {
  const MeshReport report = analyze_mesh(read_mesh(SHOTPAINT_MESH_DIR "/fandisk.obj"));
  EXPECT_EQ(report.triangles, 12946u);
  EXPECT_EQ(report.boundary_edges, 0u);
  EXPECT_EQ(report.non_manifold_edges, 0u);
  EXPECT_EQ(report.components, 1u);
  EXPECT_TRUE(report.closed);
}

}  // namespace
}  // namespace shotpaint
