#include "shotpaint/geometry/preprocess.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "shotpaint/geometry/errors.h"

namespace shotpaint {
namespace {

constexpr double kPi = 3.14159265358979323846;

double min_angle_deg(const TriangleMesh& mesh) {
  double best = 180.0;
  for (const Tri& t : mesh.triangles) {
    for (int i = 0; i < 3; ++i) {
      const Vec3 e1 = mesh.positions[t[(i + 1) % 3]] - mesh.positions[t[i]];
      const Vec3 e2 = mesh.positions[t[(i + 2) % 3]] - mesh.positions[t[i]];
      best = std::min(best, std::acos(std::clamp(e1.normalized().dot(e2.normalized()), -1.0, 1.0)) *
                                180.0 / kPi);
    }
  }
  return best;
}

Vec3 corner(const TriangleMesh& m, const Tri& t, int i) { return m.positions[t[i]]; }

double total_area(const TriangleMesh& m) {
  double area = 0.0;
  for (const Tri& t : m.triangles)
    area +=
        0.5 * (corner(m, t, 1) - corner(m, t, 0)).cross(corner(m, t, 2) - corner(m, t, 0)).norm();
  return area;
}

double signed_volume(const TriangleMesh& m) {
  double volume = 0.0;
  for (const Tri& t : m.triangles)
    volume += corner(m, t, 0).dot(corner(m, t, 1).cross(corner(m, t, 2))) / 6.0;
  return volume;
}

// Closed, manifold and consistently oriented: every directed edge once, and its reverse once.
bool is_closed_and_oriented(const TriangleMesh& m) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  for (const Tri& t : m.triangles)
    for (int i = 0; i < 3; ++i) ++directed[{t[i], t[(i + 1) % 3]}];
  for (const auto& [edge, count] : directed) {
    if (count != 1) return false;
    auto reverse = directed.find({edge.second, edge.first});
    if (reverse == directed.end() || reverse->second != 1) return false;
  }
  return !m.triangles.empty();
}

double diagonal(const TriangleMesh& m) { return bounding_box(m).diagonal(); }

// Written independently of the kernel's closest-point code: inside test by
// barycentric coordinates of the plane projection, otherwise nearest edge.
double distance_to_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  auto segment = [&](const Vec3& s, const Vec3& e) {
    const double t =
        std::clamp((p - s).dot(e - s) / std::max((e - s).squaredNorm(), 1e-300), 0.0, 1.0);
    return (p - (s + t * (e - s))).norm();
  };
  const Vec3 n = (b - a).cross(c - a);
  if (n.squaredNorm() > 0.0) {
    const Vec3 q = p - n.dot(p - a) / n.squaredNorm() * n;
    const double wa = (b - q).cross(c - q).dot(n), wb = (c - q).cross(a - q).dot(n),
                 wc = (a - q).cross(b - q).dot(n);
    if (wa >= 0 && wb >= 0 && wc >= 0) return (p - q).norm();
  }
  return std::min({segment(a, b), segment(b, c), segment(c, a)});
}

double distance_to_mesh(const Vec3& p, const TriangleMesh& m) {
  double best = std::numeric_limits<double>::infinity();
  for (const Tri& t : m.triangles)
    best =
        std::min(best, distance_to_triangle(p, corner(m, t, 0), corner(m, t, 1), corner(m, t, 2)));
  return best;
}

// Largest distance from vertices and centroids of every `step`-th triangle of `from` to `to`.
double brute_force_deviation(const TriangleMesh& from, const TriangleMesh& to,
                             std::size_t step = 1) {
  double worst = 0.0;
  for (std::size_t i = 0; i < from.triangles.size(); i += step) {
    const Tri& t = from.triangles[i];
    const Vec3 a = corner(from, t, 0), b = corner(from, t, 1), c = corner(from, t, 2);
    const Vec3 samples[] = {a, (a + b + c) / 3.0, 0.5 * (a + b)};
    for (const Vec3& s : samples) worst = std::max(worst, distance_to_mesh(s, to));
  }
  return worst;
}

// Parallelogram lattice spanned by u and w, each cell cut along its long
// diagonal (0 -> u + w), so every triangle is long and thin.
TriangleMesh sheared_grid(int nx, int ny, const Vec3& origin, const Vec3& u, const Vec3& w) {
  TriangleMesh m;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) m.positions.push_back(origin + i * u + j * w);
  auto id = [&](int i, int j) { return static_cast<std::uint32_t>(j * (nx + 1) + i); };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}

// Unit-square grid in z = 0 with every cell cut along the same diagonal.
TriangleMesh square_grid(int n) {
  return sheared_grid(n, n, Vec3::Zero(), Vec3::UnitX(), Vec3::UnitY());
}

// Closed cylinder with stacked rings whose side rows connect vertex i below to
// vertex i + twist above: skewed quads cut along their long diagonals; fan caps.
TriangleMesh twisted_cylinder(int segments, int rows, int twist, double radius, double height) {
  TriangleMesh m;
  for (int j = 0; j <= rows; ++j)
    for (int i = 0; i < segments; ++i) {
      const double angle = 2.0 * kPi * i / segments;
      m.positions.push_back(
          {radius * std::cos(angle), radius * std::sin(angle), height * j / rows});
    }
  auto id = [&](int i, int j) {
    return static_cast<std::uint32_t>(j * segments + ((i % segments) + segments) % segments);
  };
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < segments; ++i) {
      m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1 + twist, j + 1)});
      m.triangles.push_back({id(i, j), id(i + 1 + twist, j + 1), id(i + twist, j + 1)});
    }
  const auto bottom = static_cast<std::uint32_t>(m.positions.size());
  m.positions.push_back({0, 0, 0});
  m.positions.push_back({0, 0, height});
  for (int i = 0; i < segments; ++i) {
    m.triangles.push_back({bottom, id(i + 1, 0), id(i, 0)});
    m.triangles.push_back({bottom + 1, id(i, rows), id(i + 1, rows)});
  }
  return m;
}

// Cube [0,2]^3 with each face a k x k grid (k even) triangulated in 1 x 2
// dominoes along their long diagonals; outward orientation.
TriangleMesh domino_cube(int k) {
  TriangleMesh m;
  std::map<std::array<int, 3>, std::uint32_t> ids;
  auto vertex = [&](const std::array<int, 3>& p) {
    auto [it, inserted] = ids.emplace(p, static_cast<std::uint32_t>(m.positions.size()));
    if (inserted) m.positions.push_back(Vec3(p[0], p[1], p[2]) * (2.0 / k));
    return it->second;
  };
  struct Face {
    std::array<int, 3> origin, u, v;  // u x v points outward
  };
  const Face faces[6] = {{{0, 0, 0}, {0, 0, 1}, {0, 1, 0}}, {{k, 0, 0}, {0, 1, 0}, {0, 0, 1}},
                         {{0, 0, 0}, {1, 0, 0}, {0, 0, 1}}, {{0, k, 0}, {0, 0, 1}, {1, 0, 0}},
                         {{0, 0, 0}, {0, 1, 0}, {1, 0, 0}}, {{0, 0, k}, {1, 0, 0}, {0, 1, 0}}};
  for (const Face& f : faces) {
    auto at = [&](int p, int q) {
      std::array<int, 3> x{};
      for (int a = 0; a < 3; ++a) x[a] = f.origin[a] + p * f.u[a] + q * f.v[a];
      return vertex(x);
    };
    for (int p = 0; p < k; ++p)
      for (int q = 0; q < k; q += 2) {
        const auto bl = at(p, q), br = at(p + 1, q), ml = at(p, q + 1), mr = at(p + 1, q + 1);
        const auto tl = at(p, q + 2), tr = at(p + 1, q + 2);
        m.triangles.push_back({bl, br, mr});
        m.triangles.push_back({bl, mr, tr});
        m.triangles.push_back({bl, tr, ml});
        m.triangles.push_back({ml, tr, tl});
      }
  }
  return m;
}

// Two triangles a-b-c, b-a-d over a long thin rhombus; d is lifted so the
// dihedral angle across the (long) diagonal a-b is `bend_deg`.
TriangleMesh bent_rhombus(double bend_deg) {
  const double bend = bend_deg * kPi / 180.0;
  TriangleMesh m;
  m.positions = {
      {-1, 0, 0}, {1, 0, 0}, {0, 0.2, 0}, {0, -0.2 * std::cos(bend), 0.2 * std::sin(bend)}};
  m.triangles = {{0, 1, 2}, {1, 0, 3}};
  return m;
}

// Minimal OBJ reader (v and f records only) so this test does not depend on mesh_io.
TriangleMesh load_obj(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw IoError("cannot open " + path);
  TriangleMesh m;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ss(line);
    std::string tag;
    ss >> tag;
    if (tag == "v") {
      Vec3 p;
      ss >> p.x() >> p.y() >> p.z();
      m.positions.push_back(p);
    } else if (tag == "f") {
      std::vector<std::uint32_t> poly;
      std::string item;
      while (ss >> item) {
        const long index = std::stol(item.substr(0, item.find('/')));
        poly.push_back(static_cast<std::uint32_t>(
            index > 0 ? index - 1 : static_cast<long>(m.positions.size()) + index));
      }
      for (std::size_t i = 2; i < poly.size(); ++i)
        m.triangles.push_back({poly[0], poly[i - 1], poly[i]});
    }
  }
  return m;
}

TEST(PreprocessTest, FlipsThinTrianglesOnTiltedPlane) {
  const Vec3 e1 = Vec3(1.0, 0.2, 0.1).normalized();
  const Vec3 seed(-0.3, 1.0, 0.4);
  const Vec3 e2 = (seed - seed.dot(e1) * e1).normalized();
  const Vec3 normal = e1.cross(e2).normalized();
  TriangleMesh mesh = sheared_grid(10, 8, Vec3(0.3, -0.2, 0.5), e1, 0.9 * e1 + 0.3 * e2);
  const TriangleMesh before = mesh;
  const double thin_angle = min_angle_deg(before);
  ASSERT_LT(thin_angle, 10.0);

  const PreprocessReport report = preprocess_mesh(mesh);

  EXPECT_GT(report.edges_flipped, 0u);
  EXPECT_EQ(report.edges_collapsed, 0u);
  EXPECT_EQ(report.triangles_before, before.triangles.size());
  EXPECT_EQ(report.triangles_after, mesh.triangles.size());
  EXPECT_EQ(mesh.triangles.size(), before.triangles.size());
  EXPECT_NEAR(report.min_angle_before_deg, thin_angle, 1e-9);
  EXPECT_NEAR(report.min_angle_after_deg, min_angle_deg(mesh), 1e-9);
  // Cutting every cell along its short diagonal gives atan(0.3 / 0.9); flips never lower the
  // minimum.
  EXPECT_GE(report.min_angle_after_deg, std::atan2(0.3, 0.9) * 180.0 / kPi - 1e-9);
  EXPECT_NEAR(total_area(mesh), total_area(before), 1e-12 * total_area(before));
  for (const Vec3& p : mesh.positions)
    EXPECT_NEAR((p - before.positions[0]).dot(normal), 0.0, 1e-12);
  for (const Tri& t : mesh.triangles) {
    const Vec3 n =
        (corner(mesh, t, 1) - corner(mesh, t, 0)).cross(corner(mesh, t, 2) - corner(mesh, t, 0));
    EXPECT_GT(n.normalized().dot(normal), 1.0 - 1e-9);  // no folded triangle
  }
  EXPECT_LE(report.max_surface_deviation, 1e-9 * diagonal(before));
}

TEST(PreprocessTest, SquareGridIsLeftAlone) {
  TriangleMesh mesh = square_grid(5);
  const TriangleMesh before = mesh;
  const PreprocessReport report = preprocess_mesh(mesh);
  EXPECT_EQ(report.edges_flipped, 0u);
  EXPECT_EQ(report.edges_collapsed, 0u);
  EXPECT_EQ(mesh.triangles, before.triangles);
  EXPECT_NEAR(report.min_angle_after_deg, 45.0, 1e-9);
}

TEST(PreprocessTest, FeatureEdgeIsNeverFlipped) {
  PreprocessOptions loose;
  loose.surface_tolerance = 1.0;  // deviation allows anything; only the feature rule can refuse
  TriangleMesh gentle = bent_rhombus(20.0);
  EXPECT_EQ(preprocess_mesh(gentle, loose).edges_flipped, 1u);
  TriangleMesh sharp = bent_rhombus(40.0);
  EXPECT_EQ(preprocess_mesh(sharp, loose).edges_flipped, 0u);
  EXPECT_EQ(sharp.triangles, bent_rhombus(40.0).triangles);
}

TEST(PreprocessTest, FlipRefusedWhenSurfaceWouldMoveTooFar) {
  TriangleMesh mesh = bent_rhombus(20.0);
  PreprocessOptions tight;
  tight.surface_tolerance = 1e-3;  // the diagonals of this rhombus are ~0.03 apart
  const PreprocessReport report = preprocess_mesh(mesh, tight);
  EXPECT_EQ(report.edges_flipped, 0u);
  EXPECT_EQ(mesh.triangles, bent_rhombus(20.0).triangles);
}

TEST(PreprocessTest, ClosedCylinderStaysClosedWithinTolerance) {
  for (double tolerance : {1e-4, 5e-3}) {
    SCOPED_TRACE(tolerance);
    TriangleMesh mesh = twisted_cylinder(48, 6, 1, 1.0, 1.5);
    const TriangleMesh before = mesh;
    ASSERT_TRUE(is_closed_and_oriented(before));
    PreprocessOptions options;
    options.surface_tolerance = tolerance;
    const PreprocessReport report = preprocess_mesh(mesh, options);

    const double limit = tolerance * diagonal(before);
    EXPECT_TRUE(is_closed_and_oriented(mesh));
    EXPECT_EQ(mesh.positions.size() + mesh.triangles.size() - 3 * mesh.triangles.size() / 2,
              2u);  // Euler: sphere
    EXPECT_LE(report.max_surface_deviation, limit);
    EXPECT_LE(brute_force_deviation(mesh, before), limit * (1 + 1e-9));
    EXPECT_LE(brute_force_deviation(before, mesh), limit * (1 + 1e-9));
    EXPECT_GE(report.min_angle_after_deg, report.min_angle_before_deg);
    EXPECT_GT(signed_volume(mesh), 0.0);
    if (tolerance > 1e-3) {
      // Quads across the twist bend by a few degrees: flips happen and move the surface measurably.
      EXPECT_GT(report.edges_flipped, 0u);
      EXPECT_GT(report.max_surface_deviation, 0.0);
    }
  }
}

TEST(PreprocessTest, CubeKeepsSharpEdgesAndVolume) {
  TriangleMesh mesh = domino_cube(4);
  const TriangleMesh before = mesh;
  ASSERT_TRUE(is_closed_and_oriented(before));
  PreprocessOptions loose;
  loose.surface_tolerance = 0.5;  // only the feature rule keeps flips off the cube's edges
  const PreprocessReport report = preprocess_mesh(mesh, loose);

  EXPECT_EQ(report.edges_flipped, 6u * 4u * 2u);  // one per domino
  EXPECT_TRUE(is_closed_and_oriented(mesh));
  EXPECT_NEAR(signed_volume(mesh), 8.0, 8.0 * 1e-12);
  EXPECT_NEAR(total_area(mesh), 24.0, 24.0 * 1e-12);
  EXPECT_GT(report.min_angle_after_deg, report.min_angle_before_deg);
  EXPECT_NEAR(report.min_angle_after_deg, 45.0, 1e-9);
  // Every triangle lies in one face of the cube, so no edge cuts across a corner.
  for (const Tri& t : mesh.triangles) {
    bool in_one_face = false;
    for (int axis = 0; axis < 3; ++axis)
      for (double side : {0.0, 2.0}) {
        bool all = true;
        for (int i = 0; i < 3; ++i) all = all && std::abs(corner(mesh, t, i)[axis] - side) < 1e-12;
        in_one_face = in_one_face || all;
      }
    EXPECT_TRUE(in_one_face);
  }
}

TEST(PreprocessTest, TinyInteriorEdgeOnFlatRegionIsCollapsed) {
  TriangleMesh mesh = square_grid(6);
  const std::uint32_t moved = 3 * 7 + 3, neighbor = 3 * 7 + 4;
  mesh.positions[moved] = Vec3(3.98, 3.0, 0.0);
  const TriangleMesh before = mesh;

  const PreprocessReport report = preprocess_mesh(mesh);

  EXPECT_EQ(report.edges_collapsed, 1u);
  EXPECT_EQ(mesh.positions.size(), before.positions.size() - 1);
  EXPECT_EQ(mesh.triangles.size(), before.triangles.size() - 2);
  EXPECT_EQ(report.triangles_after, before.triangles.size() - 2);
  EXPECT_GT(report.min_angle_after_deg, report.min_angle_before_deg + 10.0);
  EXPECT_NEAR(total_area(mesh), total_area(before), 1e-12 * total_area(before));
  const auto present = [&](const Vec3& p) {
    return std::count(mesh.positions.begin(), mesh.positions.end(), p);
  };
  EXPECT_EQ(present(before.positions[moved]) + present(before.positions[neighbor]), 1);
  for (const Vec3& p : mesh.positions) EXPECT_EQ(p.z(), 0.0);
  for (const Tri& t : mesh.triangles)
    EXPECT_GT((corner(mesh, t, 1) - corner(mesh, t, 0))
                  .cross(corner(mesh, t, 2) - corner(mesh, t, 0))
                  .z(),
              0.0);
}

TEST(PreprocessTest, TinyBoundaryEdgeIsKept) {
  TriangleMesh mesh = square_grid(6);
  mesh.positions[3] = Vec3(3.98, 0.0, 0.0);  // on the outline, next to vertex 4
  const TriangleMesh before = mesh;
  const PreprocessReport report = preprocess_mesh(mesh);
  EXPECT_EQ(report.edges_collapsed, 0u);
  EXPECT_EQ(mesh.positions.size(), before.positions.size());
  EXPECT_NEAR(total_area(mesh), total_area(before), 1e-12 * total_area(before));
}

TEST(PreprocessTest, InteriorVertexCollapsesOntoBoundaryVertex) {
  TriangleMesh mesh = square_grid(6);
  const std::uint32_t interior = 1 * 7 + 3, outline = 3;
  mesh.positions[interior] = Vec3(3.0, 0.02, 0.0);
  const TriangleMesh before = mesh;
  const PreprocessReport report = preprocess_mesh(mesh);
  EXPECT_EQ(report.edges_collapsed, 1u);
  EXPECT_EQ(mesh.triangles.size(), before.triangles.size() - 2);
  EXPECT_EQ(std::count(mesh.positions.begin(), mesh.positions.end(), before.positions[outline]), 1);
  EXPECT_EQ(std::count(mesh.positions.begin(), mesh.positions.end(), before.positions[interior]),
            0);
  EXPECT_NEAR(total_area(mesh), total_area(before), 1e-12 * total_area(before));
}

TEST(PreprocessTest, NonManifoldInputIsRefused) {
  TriangleMesh fin;
  fin.positions = {{0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}, {0.5, -1, 0}, {0.5, 0, 1}};
  fin.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};  // three triangles on edge 0-1
  try {
    preprocess_mesh(fin);
    FAIL() << "expected TopologyError";
  } catch (const TopologyError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("non-manifold"), std::string::npos) << what;
    EXPECT_NE(what.find("1 of 3"), std::string::npos) << what;
  }
}

TEST(PreprocessTest, BadInputIsRefused) {
  TriangleMesh mesh = square_grid(2);
  mesh.triangles[1][2] = 99;
  EXPECT_THROW(preprocess_mesh(mesh), InvalidInputError);
  TriangleMesh good = square_grid(2);
  PreprocessOptions negative;
  negative.surface_tolerance = -1.0;
  EXPECT_THROW(preprocess_mesh(good, negative), InvalidInputError);
  TriangleMesh empty;
  const PreprocessReport report = preprocess_mesh(empty);
  EXPECT_EQ(report.triangles_after, 0u);
}

TEST(PreprocessTest, FandiskReportIsConsistent) {
  TriangleMesh mesh = load_obj(SHOTPAINT_MESH_DIR "/fandisk.obj");
  ASSERT_EQ(mesh.triangles.size(), 12946u);
  ASSERT_TRUE(is_closed_and_oriented(mesh));
  const TriangleMesh before = mesh;
  const PreprocessOptions options;
  const PreprocessReport report = preprocess_mesh(mesh, options);

  const double limit = options.surface_tolerance * diagonal(before);
  EXPECT_EQ(report.triangles_before, before.triangles.size());
  EXPECT_EQ(report.triangles_after, mesh.triangles.size());
  EXPECT_LE(report.triangles_after, report.triangles_before);
  EXPECT_EQ(report.triangles_before - report.triangles_after, 2 * report.edges_collapsed);
  EXPECT_GT(report.edges_flipped + report.edges_collapsed, 0u);
  EXPECT_LE(report.max_surface_deviation, limit);
  EXPECT_TRUE(is_closed_and_oriented(mesh));
  EXPECT_NEAR(report.min_angle_before_deg, min_angle_deg(before), 1e-9);
  EXPECT_NEAR(report.min_angle_after_deg, min_angle_deg(mesh), 1e-9);
  EXPECT_NEAR(signed_volume(mesh), signed_volume(before), 1e-3 * std::abs(signed_volume(before)));
  // Independent spot check on a subset of the edited mesh.
  EXPECT_LE(brute_force_deviation(mesh, before, 61), limit * (1 + 1e-9));
}

}  // namespace
}  // namespace shotpaint
