#include "shotpaint/haptics/force_shading.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <utility>

#include "geometry/paint_test_meshes.h"
#include "geometry/test_meshes.h"
#include "haptics/lcg.h"
#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/paint/triangle_bvh.h"

namespace shotpaint::haptics {
namespace {

double angle_deg(const Vec3& a, const Vec3& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / M_PI;
}

// A hit on triangle t at barycentric weights b (t's own vertex order).
SurfaceHit hit_at(const TriangleMesh& m, std::uint32_t t, const Vec3& b) {
  const Tri& tri = m.triangles[t];
  SurfaceHit h;
  h.triangle = t;
  h.barycentric = b;
  h.point = b[0] * m.positions[tri[0]] + b[1] * m.positions[tri[1]] + b[2] * m.positions[tri[2]];
  h.distance = 0.0;
  return h;
}

TEST(ForceShading, AngleWeightedCubeCornersPointAlongTheDiagonal) {
  const TriangleMesh cube = test::make_cube();
  const std::vector<Vec3> n = vertex_normals(cube, VertexNormalWeighting::kAngle);
  ASSERT_EQ(n.size(), 8u);
  for (int k = 0; k < 8; ++k) {
    const Vec3 expected =
        Vec3((k & 1) ? 1 : -1, (k & 2) ? 1 : -1, (k & 4) ? 1 : -1) / std::sqrt(3.0);
    EXPECT_LT((n[k] - expected).norm(), 1e-12) << "corner " << k;
  }
}

TEST(ForceShading, AreaWeightingCountsTheTrianglesAtACorner) {
  // Corner 1 = (1,0,0) lies in two triangles of the z=0 and y=0 faces and in
  // one of the x=1 face: area weights 1, 1, 0.5 give (0.5,-1,-1)/1.5.
  const TriangleMesh cube = test::make_cube();
  const std::vector<Vec3> area = vertex_normals(cube, VertexNormalWeighting::kArea);
  EXPECT_LT((area[1] - Vec3(1.0, -2.0, -2.0) / 3.0).norm(), 1e-12);
  // Corner 0 is in one triangle of each face: the diagonal again.
  EXPECT_LT((area[0] - Vec3(-1, -1, -1) / std::sqrt(3.0)).norm(), 1e-12);
}

TEST(ForceShading, FlatGridUnusedAndDegenerateVertices) {
  TriangleMesh m = test::flat_grid(3, 1.0);
  for (const Vec3& n : vertex_normals(m)) EXPECT_LT((n - Vec3::UnitZ()).norm(), 1e-12);
  const auto a = static_cast<std::uint32_t>(m.positions.size());
  m.positions.push_back(Vec3(5, 5, 5));  // unused
  m.positions.push_back(Vec3(6, 6, 6));
  m.positions.push_back(Vec3(7, 7, 7));  // a, a+1, a+2 are collinear
  m.triangles.push_back({a, a + 1, a + 2});
  m.positions.push_back(Vec3(9, 9, 9));  // in no triangle
  const std::vector<Vec3> n = vertex_normals(m, VertexNormalWeighting::kArea);
  EXPECT_EQ(n[a], Vec3::Zero());
  EXPECT_EQ(n[a + 2], Vec3::Zero());
  EXPECT_EQ(n.back(), Vec3::Zero());
}

TEST(ForceShading, SphereVertexNormalsAreCloserToRadialThanFaceNormals) {
  const TriangleMesh s = test::sphere(3);
  // How far a face normal is from the true (radial) normal at its corners.
  double face_worst = 0.0;
  for (const Tri& t : s.triangles) {
    const Vec3 face =
        (s.positions[t[1]] - s.positions[t[0]]).cross(s.positions[t[2]] - s.positions[t[0]]);
    for (std::uint32_t v : t) face_worst = std::max(face_worst, angle_deg(face, s.positions[v]));
  }
  for (VertexNormalWeighting w : {VertexNormalWeighting::kAngle, VertexNormalWeighting::kArea}) {
    const std::vector<Vec3> n = vertex_normals(s, w);
    double worst = 0.0;
    for (std::size_t v = 0; v < n.size(); ++v) {
      EXPECT_NEAR(n[v].norm(), 1.0, 1e-12);
      worst = std::max(worst, angle_deg(n[v], s.positions[v]));
    }
    std::printf(
        "sphere(3): face normals up to %.2f deg off radial at their corners, %s vertex "
        "normals up to %.2f deg\n",
        face_worst, w == VertexNormalWeighting::kAngle ? "angle-weighted" : "area-weighted", worst);
    EXPECT_LT(worst, 0.5 * face_worst);
  }
}

TEST(ForceShading, BadIndexIsRejected) {
  TriangleMesh m = test::single_triangle(1.0);
  m.triangles.push_back({0, 1, 7});
  try {
    vertex_normals(m);
    FAIL() << "no error";
  } catch (const InvalidInputError& e) {
    EXPECT_NE(std::string(e.what()).find("triangle 1 uses vertex 7"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(ShadedNormals{m}, InvalidInputError);
}

TEST(ForceShading, InterpolatedNormalMatchesVerticesAndIsContinuousAcrossEdges) {
  const TriangleMesh s = test::sphere(2);
  const ShadedNormals shaded(s);
  const std::vector<Vec3>& vn = shaded.vertex_normals();
  // At a corner: the vertex normal, not the face normal.
  const Tri& t0 = s.triangles[0];
  const Vec3 face = (s.positions[t0[1]] - s.positions[t0[0]])
                        .cross(s.positions[t0[2]] - s.positions[t0[0]])
                        .normalized();
  EXPECT_LT((shaded.at(hit_at(s, 0, Vec3(1, 0, 0))) - vn[t0[0]]).norm(), 1e-12);
  EXPECT_GT(angle_deg(vn[t0[0]], face), 1.0);

  // Every interior edge point gives the same normal from both of its triangles.
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::pair<std::uint32_t, int>> first;
  int compared = 0;
  double worst = 0.0;
  for (std::uint32_t t = 0; t < s.triangles.size(); ++t) {
    for (int j = 0; j < 3; ++j) {
      const std::uint32_t a = s.triangles[t][j], b = s.triangles[t][(j + 1) % 3];
      const auto key = std::minmax(a, b);
      auto it = first.find(key);
      if (it == first.end()) {
        first.emplace(key, std::make_pair(t, j));
        continue;
      }
      const auto [u, k] = it->second;
      for (double f : {0.1, 0.5, 0.83}) {
        // Point a + f (b - a): weights on a and b in each triangle's order.
        Vec3 wt = Vec3::Zero(), wu = Vec3::Zero();
        wt[j] = 1 - f;
        wt[(j + 1) % 3] = f;
        const bool same = s.triangles[u][k] == a;
        wu[k] = same ? 1 - f : f;
        wu[(k + 1) % 3] = same ? f : 1 - f;
        const Vec3 nt = shaded.at(hit_at(s, t, wt)), nu = shaded.at(hit_at(s, u, wu));
        worst = std::max(worst, (nt - nu).norm());
        ++compared;
      }
    }
  }
  EXPECT_EQ(compared, 3 * int(s.triangles.size()) / 2 * 3);
  EXPECT_LT(worst, 1e-12);
  // On a plane the blend is the plane's normal everywhere.
  const TriangleMesh grid = test::flat_grid(2, 1.0);
  const ShadedNormals flat(grid);
  EXPECT_LT((flat.at(hit_at(grid, 3, Vec3(0.2, 0.3, 0.5))) - Vec3::UnitZ()).norm(), 1e-12);
}

TEST(ForceShading, SphereAverageOnACubeEdge) {
  const TriangleMesh cube = test::make_cube();
  const TriangleBvh bvh(cube);
  const std::vector<Vec3> vn = vertex_normals(cube);
  // Averaging across every edge, as the paper does (no creases).
  ShadingOptions uniform_options;
  uniform_options.sphere_weighting = SphereNormalWeighting::kUniform;
  uniform_options.crease_angle_deg = 180.0;
  ShadingOptions smooth_options;  // kSmooth is the default
  smooth_options.crease_angle_deg = 180.0;
  const ShadedNormals uniform(cube, uniform_options);
  const ShadedNormals smooth(cube, smooth_options);

  // Contact at the middle of edge 0-1: vertices 0 and 1 are 0.5 away.
  const SurfaceHit mid = bvh.closest_point(Vec3(0.5, -0.1, -0.1));
  ASSERT_LT((mid.point - Vec3(0.5, 0, 0)).norm(), 1e-12);
  const Vec3 edge = Vec3(0, -1, -1) / std::sqrt(2.0);
  EXPECT_LT((uniform.in_sphere(mid, 0.6) - edge).norm(), 1e-12);
  EXPECT_LT((smooth.in_sphere(mid, 0.6) - edge).norm(), 1e-12);

  // Contact a quarter along: only vertex 0 is inside a 0.6 sphere.
  const SurfaceHit quarter = bvh.closest_point(Vec3(0.25, -0.1, -0.1));
  ASSERT_LT((quarter.point - Vec3(0.25, 0, 0)).norm(), 1e-12);
  EXPECT_LT((uniform.in_sphere(quarter, 0.6) - vn[0]).norm(), 1e-12);
  const Vec3 at_contact = (0.75 * vn[0] + 0.25 * vn[1]).normalized();  // eq. 10
  EXPECT_LT((smooth.at(quarter) - at_contact).norm(), 1e-12);
  const double falloff = 1.0 - (0.25 / 0.6) * (0.25 / 0.6);
  const Vec3 expected = (at_contact + falloff * falloff * vn[0]).normalized();
  EXPECT_LT((smooth.in_sphere(quarter, 0.6) - expected).norm(), 1e-12);

  // No vertex inside, or no radius: both give eq. 10 at the contact.
  for (double radius : {0.1, 0.0}) {
    EXPECT_LT((uniform.in_sphere(quarter, radius) - at_contact).norm(), 1e-12);
    EXPECT_LT((smooth.in_sphere(quarter, radius) - at_contact).norm(), 1e-12);
  }
  // Radius 1.2 from corner 0's region takes in 0, 1, 2 and 4 (1 away), not 3, 5, 6, 7.
  const SurfaceHit corner = bvh.closest_point(Vec3(-0.1, -0.1, -0.1));
  ASSERT_LT(corner.point.norm(), 1e-12);
  const Vec3 four = (vn[0] + vn[1] + vn[2] + vn[4]).normalized();
  EXPECT_LT((uniform.in_sphere(corner, 1.2) - four).norm(), 1e-12);
}

TEST(ForceShading, CreasesKeepFlatFacesFlat) {
  const TriangleMesh box = test::box(Vec3(0, 0, 0), Vec3(2, 1, 0.5));
  const TriangleBvh bvh(box);
  const ShadedNormals creased(box);  // 60 degrees: every box edge is a crease
  ShadingOptions paper;
  paper.crease_angle_deg = 180.0;
  const ShadedNormals rounded(box, paper);
  double worst_creased = 0.0, least_rounded = 180.0;
  for (double x : {0.1, 0.7, 1.3, 1.9}) {
    for (double y : {0.1, 0.5, 0.9}) {
      const SurfaceHit top = bvh.closest_point(Vec3(x, y, 0.6));
      worst_creased = std::max(worst_creased, angle_deg(creased.at(top), Vec3::UnitZ()));
      least_rounded = std::min(least_rounded, angle_deg(rounded.at(top), Vec3::UnitZ()));
    }
  }
  EXPECT_LT(worst_creased, 1e-9);
  EXPECT_GT(least_rounded, 5.0);  // the paper's normals turn a box into a dome
  // Without creases the corner normals are the vertex normals.
  const TriangleMesh s = test::sphere(2);
  const ShadedNormals smooth(s, paper);
  for (std::size_t t = 0; t < s.triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_LT(
          (smooth.corner_normals()[3 * t + k] - smooth.vertex_normals()[s.triangles[t][k]]).norm(),
          1e-12);
    }
  }
  for (double bad : {-1.0, 181.0, std::nan("")}) {
    ShadingOptions o;
    o.crease_angle_deg = bad;
    EXPECT_THROW(ShadedNormals(box, o), InvalidInputError) << bad;
  }
}

TEST(ForceShading, SphereAverageMatchesBruteForce) {
  const TriangleMesh s = test::sphere(4);
  const TriangleBvh bvh(s);
  ShadingOptions options;
  options.sphere_weighting = SphereNormalWeighting::kUniform;
  const ShadedNormals uniform(s, options);
  const std::vector<Vec3>& vn = uniform.vertex_normals();
  test::Lcg next{12345};
  int nonempty = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Vec3 dir = Vec3(next() - 0.5, next() - 0.5, next() - 0.5).normalized();
    const double radius = 0.02 + 0.4 * next();
    const SurfaceHit contact = bvh.closest_point(1.3 * dir);
    Vec3 sum = Vec3::Zero();
    int inside = 0;
    for (std::size_t v = 0; v < s.positions.size(); ++v) {
      if ((s.positions[v] - contact.point).squaredNorm() < radius * radius) {
        sum += vn[v];
        ++inside;
      }
    }
    const Vec3 expected = inside > 0 ? Vec3(sum.normalized()) : uniform.at(contact);
    nonempty += inside > 0;
    EXPECT_LT((uniform.in_sphere(contact, radius) - expected).norm(), 1e-12) << trial;
  }
  EXPECT_GT(nonempty, 150);
}

TEST(ForceShading, SmoothSphereAverageMatchesBruteForce) {
  // Large tools take whole subtrees by their moments: the sum must be the
  // one vertex by vertex.
  const TriangleMesh s = test::sphere(5);
  const TriangleBvh bvh(s);
  const ShadedNormals smooth(s);
  const std::vector<Vec3>& vn = smooth.vertex_normals();
  test::Lcg next{777};
  double worst = 0.0;
  for (int trial = 0; trial < 100; ++trial) {
    const Vec3 dir = Vec3(next() - 0.5, next() - 0.5, next() - 0.5).normalized();
    const double radius = 0.02 + 0.9 * next();
    const SurfaceHit contact = bvh.closest_point(1.3 * dir);
    Vec3 sum = smooth.at(contact);
    for (std::size_t v = 0; v < s.positions.size(); ++v) {
      const double d2 = (s.positions[v] - contact.point).squaredNorm();
      if (d2 < radius * radius) sum += std::pow(1.0 - d2 / (radius * radius), 2) * vn[v];
    }
    worst = std::max(worst, (smooth.in_sphere(contact, radius) - sum.normalized()).norm());
  }
  EXPECT_LT(worst, 1e-10);
}

// Largest change of the sphere-tool normal between consecutive contacts
// along a great circle of sphere(3).
double largest_step_deg(const ShadedNormals& shaded, const TriangleBvh& bvh, double radius,
                        int samples) {
  const Vec3 u = Vec3(1.0, 0.3, 0.2).normalized();
  const Vec3 w = u.cross(Vec3(0.1, 0.2, 1.0)).normalized().cross(u).normalized();
  double worst = 0.0;
  Vec3 previous = Vec3::Zero();
  for (int i = 0; i <= samples; ++i) {
    const double a = 2.0 * M_PI * i / samples;
    const SurfaceHit contact = bvh.closest_point(1.2 * (std::cos(a) * u + std::sin(a) * w));
    const Vec3 n = shaded.in_sphere(contact, radius);
    if (i > 0) worst = std::max(worst, angle_deg(previous, n));
    previous = n;
  }
  return worst;
}

TEST(ForceShading, SmoothSphereAverageHasNoJumpsWhereUniformDoes) {
  const TriangleMesh s = test::sphere(3);
  const TriangleBvh bvh(s);
  ShadingOptions options;
  options.sphere_weighting = SphereNormalWeighting::kUniform;
  const ShadedNormals uniform(s, options);
  const ShadedNormals smooth(s);
  const int samples = 4000;
  const double step_deg = 360.0 / samples;
  const double radius = 0.15;  // about one edge of sphere(3)
  const double u = largest_step_deg(uniform, bvh, radius, samples);
  const double m = largest_step_deg(smooth, bvh, radius, samples);
  std::printf(
      "sphere(3), tool radius %.2f, %d steps of %.3f deg: largest normal change "
      "uniform (eq. 11) %.3f deg, smooth %.3f deg\n",
      radius, samples, step_deg, u, m);
  EXPECT_GT(u, 10.0 * step_deg);  // a vertex entering or leaving turns it at once
  EXPECT_LT(m, 4.0 * step_deg);   // no faster than a few times the path's own turn
}

}  // namespace
}  // namespace shotpaint::haptics
