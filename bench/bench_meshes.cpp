#include "bench_meshes.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "shotpaint/geometry/io/mesh_io.h"

namespace shotpaint::bench {
namespace {

std::uint64_t edge_key(std::uint32_t a, std::uint32_t b) {
  if (a > b) std::swap(a, b);
  return (std::uint64_t(a) << 32) | b;
}

}  // namespace

const TriangleMesh& bunny() {
  static const TriangleMesh mesh = read_mesh(SHOTPAINT_MESH_DIR "/stanford-bunny.obj");
  return mesh;
}

const TriangleMesh& subdivided_bunny() {
  static const TriangleMesh mesh = subdivide_midpoint(subdivide_midpoint(bunny()));
  return mesh;
}

TriangleMesh subdivide_midpoint(const TriangleMesh& mesh) {
  TriangleMesh out;
  out.positions = mesh.positions;
  out.triangles.reserve(4 * mesh.triangles.size());
  std::unordered_map<std::uint64_t, std::uint32_t> midpoints;
  midpoints.reserve(2 * mesh.triangles.size());
  const auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
    const auto [it, inserted] =
        midpoints.try_emplace(edge_key(a, b), static_cast<std::uint32_t>(out.positions.size()));
    if (inserted) out.positions.push_back(0.5 * (mesh.positions[a] + mesh.positions[b]));
    return it->second;
  };
  for (const Tri& t : mesh.triangles) {
    const std::uint32_t ab = midpoint(t[0], t[1]);
    const std::uint32_t bc = midpoint(t[1], t[2]);
    const std::uint32_t ca = midpoint(t[2], t[0]);
    out.triangles.push_back({t[0], ab, ca});
    out.triangles.push_back({ab, t[1], bc});
    out.triangles.push_back({ca, bc, t[2]});
    out.triangles.push_back({ab, bc, ca});
  }
  return out;
}

SurfaceWalk::SurfaceWalk(const TriangleMesh& mesh, const TriangleBvh& bvh, std::uint32_t seed)
    : mesh_(mesh), bvh_(bvh), random_(seed) {
  restart();
}

Vec3 SurfaceWalk::triangle_normal(std::uint32_t triangle) const {
  const Tri& t = mesh_.triangles[triangle];
  const Vec3 n = (mesh_.positions[t[1]] - mesh_.positions[t[0]])
                     .cross(mesh_.positions[t[2]] - mesh_.positions[t[0]]);
  const double length = n.norm();
  return length > 0.0 ? Vec3(n / length) : Vec3::UnitZ();
}

void SurfaceWalk::set_tangent_direction(const Vec3& normal) {
  Vec3 d = direction_ - normal.dot(direction_) * normal;
  if (d.norm() < 1e-9) {
    // Direction parallel to the normal (a sharp fold): any tangent will do.
    d = normal.unitOrthogonal();
  }
  direction_ = d.normalized();
}

Vec3 SurfaceWalk::restart() {
  std::uniform_int_distribution<std::uint32_t> pick(
      0, static_cast<std::uint32_t>(mesh_.triangles.size() - 1));
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  triangle_ = pick(random_);
  double u = unit(random_);
  double v = unit(random_);
  if (u + v > 1.0) {
    u = 1.0 - u;
    v = 1.0 - v;
  }
  const Tri& t = mesh_.triangles[triangle_];
  position_ =
      (1.0 - u - v) * mesh_.positions[t[0]] + u * mesh_.positions[t[1]] + v * mesh_.positions[t[2]];
  direction_ = Vec3(unit(random_) - 0.5, unit(random_) - 0.5, unit(random_) - 0.5);
  set_tangent_direction(triangle_normal(triangle_));
  return position_;
}

Vec3 SurfaceWalk::step(double length) {
  // About 8 degrees of turn per step: smooth over a stroke, wandering over many.
  std::normal_distribution<double> turn(0.0, 0.14);
  const Vec3 normal = triangle_normal(triangle_);
  direction_ = Eigen::AngleAxisd(turn(random_), normal) * direction_;
  const SurfaceHit hit = bvh_.closest_point(position_ + length * direction_);
  position_ = hit.point;
  triangle_ = hit.triangle;
  set_tangent_direction(triangle_normal(triangle_));
  return position_;
}

LatencySummary summarize_us(std::vector<double> durations_us) {
  LatencySummary s;
  if (durations_us.empty()) return s;
  std::sort(durations_us.begin(), durations_us.end());
  const auto rank = [&](double q) {
    const auto n = durations_us.size();
    const auto index = static_cast<std::size_t>(std::ceil(q * double(n)));
    return durations_us[std::min(n - 1, index == 0 ? 0 : index - 1)];
  };
  s.p50_us = rank(0.50);
  s.p90_us = rank(0.90);
  s.p99_us = rank(0.99);
  s.max_us = durations_us.back();
  return s;
}

}  // namespace shotpaint::bench
