#include "shotpaint/samples/handle_part.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/io/stroke_file.h"

namespace shotpaint {
namespace {

Vec3 corner(const TriangleMesh& mesh, std::size_t t, int j) {
  return mesh.positions[mesh.triangles[t][j]];
}

double signed_volume(const TriangleMesh& mesh) {
  double volume = 0.0;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    volume += corner(mesh, t, 0).dot(corner(mesh, t, 1).cross(corner(mesh, t, 2))) / 6.0;
  }
  return volume;
}

// Closed and consistently oriented: each directed edge once, and its reverse once.
void expect_closed_and_oriented(const TriangleMesh& mesh) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  for (const Tri& tri : mesh.triangles) {
    for (int j = 0; j < 3; ++j) ++directed[{tri[j], tri[(j + 1) % 3]}];
  }
  for (const auto& [edge, count] : directed) {
    EXPECT_EQ(count, 1) << "edge " << edge.first << "-" << edge.second
                        << " used twice in one direction";
    const auto reverse = directed.find({edge.second, edge.first});
    EXPECT_TRUE(reverse != directed.end())
        << "edge " << edge.first << "-" << edge.second << " is a border";
  }
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Vec3 n =
        (corner(mesh, t, 1) - corner(mesh, t, 0)).cross(corner(mesh, t, 2) - corner(mesh, t, 0));
    EXPECT_GT(n.norm(), 1e-6) << "degenerate triangle " << t;
  }
}

// Closest distance from p to triangle abc, by projecting onto the plane when
// the projection is inside and otherwise taking the nearest edge segment.
double point_triangle_distance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 n = (b - a).cross(c - a).normalized();
  const Vec3 q = p - (p - a).dot(n) * n;
  const bool inside = (b - a).cross(q - a).dot(n) >= 0.0 && (c - b).cross(q - b).dot(n) >= 0.0 &&
                      (a - c).cross(q - c).dot(n) >= 0.0;
  if (inside) return std::abs((p - a).dot(n));
  const auto segment = [&p](const Vec3& u, const Vec3& v) {
    const double s = std::clamp((p - u).dot(v - u) / (v - u).squaredNorm(), 0.0, 1.0);
    return (p - (u + s * (v - u))).norm();
  };
  return std::min({segment(a, b), segment(b, c), segment(c, a)});
}

double distance_to_mesh(const TriangleMesh& mesh, const Vec3& p) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    best = std::min(best, point_triangle_distance(p, corner(mesh, t, 0), corner(mesh, t, 1),
                                                  corner(mesh, t, 2)));
  }
  return best;
}

// Barycentric coordinates of p's projection onto the plane of triangle t.
Vec3 barycentric(const TriangleMesh& mesh, std::size_t t, const Vec3& p) {
  const Vec3 a = corner(mesh, t, 0);
  const Vec3 e1 = corner(mesh, t, 1) - a;
  const Vec3 e2 = corner(mesh, t, 2) - a;
  const Vec3 d = p - a;
  const double d11 = e1.dot(e1), d12 = e1.dot(e2), d22 = e2.dot(e2);
  const double det = d11 * d22 - d12 * d12;
  const double v = (d22 * d.dot(e1) - d12 * d.dot(e2)) / det;
  const double w = (d11 * d.dot(e2) - d12 * d.dot(e1)) / det;
  return Vec3(1.0 - v - w, v, w);
}

std::vector<const Stroke*> strokes_of(const std::vector<Stroke>& strokes, Material material) {
  std::vector<const Stroke*> found;
  for (const Stroke& stroke : strokes) {
    if (!stroke.samples.empty() && stroke.samples.front().material == material)
      found.push_back(&stroke);
  }
  return found;
}

void expect_dense(const Stroke& stroke) {
  for (std::size_t i = 1; i < stroke.samples.size(); ++i) {
    const StrokeSample& a = stroke.samples[i - 1];
    const StrokeSample& b = stroke.samples[i];
    EXPECT_LE((b.position - a.position).norm(), a.radius / 2.0 + 1e-12)
        << "stroke " << stroke.id << " sample " << i;
    EXPECT_GE(b.t, a.t);
    EXPECT_EQ(b.material, a.material);
  }
}

TEST(DefaultPartMesh, ClosedOutwardAndCoarse) {
  const HandlePartOptions options;
  const TriangleMesh part = make_handle_part(options);
  expect_closed_and_oriented(part);
  EXPECT_LT(part.triangles.size(), 500u);
  EXPECT_GE(part.triangles.size(), 20u);

  const Box3 box = bounding_box(part);
  EXPECT_NEAR(box.max.x() - box.min.x(), options.length_mm, 1e-9);
  EXPECT_NEAR(box.max.y() - box.min.y(), options.width_mm, 0.1 * options.width_mm);
  EXPECT_NEAR(box.max.z() - box.min.z(), options.height_mm, 0.1 * options.height_mm);
  EXPECT_NEAR((box.max + box.min).norm(), 0.0, 1e-9);  // centred on the origin

  const double box_volume = (box.max - box.min).prod();
  const double volume = signed_volume(part);
  EXPECT_GT(volume, 0.4 * box_volume);  // positive: triangles face outward
  EXPECT_LT(volume, box_volume);
}

TEST(DefaultPartMesh, TopFaceHasALargeUpwardTriangle) {
  const TriangleMesh part = make_handle_part();
  int large_upward = 0;
  for (std::size_t t = 0; t < part.triangles.size(); ++t) {
    const Vec3 n =
        (corner(part, t, 1) - corner(part, t, 0)).cross(corner(part, t, 2) - corner(part, t, 0));
    double shortest = 1e9;
    for (int j = 0; j < 3; ++j)
      shortest = std::min(shortest, (corner(part, t, (j + 1) % 3) - corner(part, t, j)).norm());
    if (n.normalized().z() > 0.95 && shortest >= 15.0) ++large_upward;
  }
  EXPECT_GE(large_upward, 1);
}

TEST(DefaultPartMesh, OtherResolutionsStayClosed) {
  for (const auto& [along, around] : {std::pair{1, 4}, {3, 6}, {10, 12}, {6, 7}}) {
    HandlePartOptions options;
    options.segments_along = along;
    options.segments_around = around;
    const TriangleMesh part = make_handle_part(options);
    SCOPED_TRACE(std::to_string(along) + " x " + std::to_string(around));
    expect_closed_and_oriented(part);
    EXPECT_EQ(part.triangles.size(), static_cast<std::size_t>(2 * along * around + 2 * around));
    EXPECT_GT(signed_volume(part), 0.0);
  }
}

TEST(DefaultPartMesh, RejectsBadOptions) {
  HandlePartOptions options;
  options.segments_around = 3;
  EXPECT_THROW(make_handle_part(options), InvalidInputError);
  options = {};
  options.segments_along = 0;
  EXPECT_THROW(make_handle_part(options), InvalidInputError);
  options = {};
  options.width_mm = -1.0;
  EXPECT_THROW(make_handle_part(options), InvalidInputError);
  options = {};
  options.length_mm = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(make_handle_part(options), InvalidInputError);
}

TEST(DefaultStrokes, LetterSLiesInsideOneTriangleAwayFromItsEdges) {
  const TriangleMesh part = make_handle_part();
  const std::vector<Stroke> strokes = make_default_strokes(part);
  const std::vector<const Stroke*> letter = strokes_of(strokes, 1);
  ASSERT_FALSE(letter.empty());

  std::vector<StrokeSample> samples;
  for (const Stroke* stroke : letter) {
    expect_dense(*stroke);
    samples.insert(samples.end(), stroke->samples.begin(), stroke->samples.end());
  }
  ASSERT_GE(samples.size(), 20u);

  // The one triangle whose interior holds the first sample.
  std::size_t host = part.triangles.size();
  for (std::size_t t = 0; t < part.triangles.size(); ++t) {
    const Vec3 n = (corner(part, t, 1) - corner(part, t, 0))
                       .cross(corner(part, t, 2) - corner(part, t, 0))
                       .normalized();
    const Vec3 b = barycentric(part, t, samples.front().position);
    if (std::abs((samples.front().position - corner(part, t, 0)).dot(n)) < 1e-9 &&
        b.minCoeff() > 0.0)
      host = t;
  }
  ASSERT_LT(host, part.triangles.size()) << "first S sample is not inside any triangle";
  const Vec3 a = corner(part, host, 0), b = corner(part, host, 1), c = corner(part, host, 2);
  const Vec3 normal = (b - a).cross(c - a).normalized();
  EXPECT_GT(normal.z(), 0.9);

  Box3 extent;
  for (const StrokeSample& sample : samples) {
    const Vec3& p = sample.position;
    EXPECT_GE(sample.radius, 0.3);
    EXPECT_LE(sample.radius, 0.4);
    EXPECT_FALSE(sample.force_direction.has_value());
    EXPECT_LT(std::abs((p - a).dot(normal)), 1e-9) << "off the triangle's plane";
    EXPECT_GT(barycentric(part, host, p).minCoeff(), 0.0) << "outside the host triangle";
    double to_edge = 1e9;
    for (const auto& [u, v] : {std::pair{a, b}, {b, c}, {c, a}}) {
      to_edge = std::min(to_edge, (p - u).cross(v - u).norm() / (v - u).norm());
    }
    EXPECT_GE(to_edge, 1.5 * sample.radius);
    extent.extend(p);
  }
  // Tall along +y (the letter's up direction when seen from above), narrower along x.
  const Vec3 size = extent.max - extent.min;
  EXPECT_GE(size.y(), 8.0);
  EXPECT_LE(size.y(), 10.0);
  EXPECT_GT(size.x(), 2.0);
  EXPECT_LT(size.x(), size.y());
}

TEST(DefaultStrokes, GripBandGoesAroundTheMiddleOnTheSurface) {
  const HandlePartOptions options;
  const TriangleMesh part = make_handle_part(options);
  const std::vector<Stroke> strokes = make_default_strokes(part);
  const std::vector<const Stroke*> grip = strokes_of(strokes, 2);
  ASSERT_GE(grip.size(), 3u);
  for (const Stroke* stroke : grip) {
    SCOPED_TRACE("stroke " + std::to_string(stroke->id));
    expect_dense(*stroke);
    ASSERT_GE(stroke->samples.size(), 30u);
    Box3 extent;
    for (const StrokeSample& sample : stroke->samples) {
      EXPECT_GE(sample.radius, 2.5);
      EXPECT_LE(sample.radius, 3.5);
      EXPECT_LT(distance_to_mesh(part, sample.position), 1e-9);
      EXPECT_LT(std::abs(sample.position.x()), options.length_mm / 4.0);
      extent.extend(sample.position);
    }
    // All the way around: reaches both sides and both faces of the bar.
    EXPECT_GT(extent.max.y() - extent.min.y(), 0.8 * options.width_mm);
    EXPECT_GT(extent.max.z() - extent.min.z(), 0.8 * options.height_mm);
    // Closed loop: ends where it started.
    EXPECT_LT((stroke->samples.front().position - stroke->samples.back().position).norm(), 1e-9);
  }
}

TEST(DefaultStrokes, LetterAndGripDoNotOverlapAndIdsAreUnique) {
  const TriangleMesh part = make_handle_part();
  const std::vector<Stroke> strokes = make_default_strokes(part);
  std::set<long> ids;
  for (const Stroke& stroke : strokes) EXPECT_TRUE(ids.insert(stroke.id).second);
  for (const Stroke* letter : strokes_of(strokes, 1)) {
    for (const Stroke* grip : strokes_of(strokes, 2)) {
      for (const StrokeSample& s : letter->samples) {
        for (const StrokeSample& g : grip->samples) {
          ASSERT_GT((s.position - g.position).norm(), s.radius + g.radius);
        }
      }
    }
  }
}

TEST(DefaultStrokes, SessionSurvivesAStrokeFileRoundTrip) {
  const std::vector<Stroke> strokes = make_default_strokes(make_handle_part());
  const auto path = std::filesystem::path(SHOTPAINT_TEST_TMP) / "default_session.jsonl";
  write_strokes_jsonl(path, strokes);
  const std::vector<Stroke> back = read_strokes_jsonl(path);
  ASSERT_EQ(back.size(), strokes.size());
  for (std::size_t s = 0; s < strokes.size(); ++s) {
    ASSERT_EQ(back[s].samples.size(), strokes[s].samples.size());
    EXPECT_EQ(back[s].samples.back().position, strokes[s].samples.back().position);
  }
}

}  // namespace
}  // namespace shotpaint
