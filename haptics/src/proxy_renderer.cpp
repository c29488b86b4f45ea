#include "shotpaint/haptics/proxy_renderer.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/primitive_distance.h"

namespace shotpaint::haptics {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// The skin is far above rounding (1e-16 of the coordinates) and far below
// anything a hand can feel, so it changes forces by about 1e-9 relative.
constexpr double kSkinOfScale = 1e-9;
// A goal whose surface faces more than 60 degrees away from the proxy's in one
// tick is not reached by sliding: the device went through a thin wall or past
// the middle of the part.
constexpr double kMaxTurnCos = 0.5;
// Pushing a point out of the surface converges in one pass on smooth parts
// and in two or three in concave corners; acute corners may need more, and
// then the proxy keeps its last admissible place.
constexpr int kSettlePasses = 6;
// Conservative advancement reaches a surface approached head-on in one or two
// steps; only grazing motions use many, and those are judged by their end.
constexpr int kSweepSteps = 32;

void fail(const std::string& what) { throw InvalidInputError("proxy options: " + what); }

void require(bool ok, const char* field, const char* rule, double value) {
  if (!ok) fail(std::string(field) + " must be " + rule + " (got " + std::to_string(value) + ")");
}

bool valid(VertexNormalWeighting w) {
  return w == VertexNormalWeighting::kAngle || w == VertexNormalWeighting::kArea;
}
bool valid(SphereNormalWeighting w) {
  return w == SphereNormalWeighting::kUniform || w == SphereNormalWeighting::kSmooth;
}

SurfaceHit hit_on(const TriangleMesh& mesh, std::uint32_t t, const Vec3& p) {
  const Tri& tri = mesh.triangles[t];
  const TrianglePoint q = closest_point_on_triangle(p, mesh.positions[tri[0]],
                                                    mesh.positions[tri[1]], mesh.positions[tri[2]]);
  SurfaceHit hit;
  hit.triangle = t;
  hit.point = q.point;
  hit.barycentric = q.barycentric;
  hit.distance = std::sqrt(q.distance_squared);
  return hit;
}

}  // namespace

void validate(const ProxyOptions& o) {
  require(std::isfinite(o.tool_radius) && o.tool_radius >= 0.0, "tool_radius", "finite and >= 0",
          o.tool_radius);
  require(std::isfinite(o.stiffness) && o.stiffness > 0.0, "stiffness", "finite and > 0",
          o.stiffness);
  require(std::isfinite(o.static_friction_n) && o.static_friction_n >= 0.0, "static_friction_n",
          "finite and >= 0", o.static_friction_n);
  require(std::isfinite(o.kinetic_friction) && o.kinetic_friction >= 0.0, "kinetic_friction",
          "finite and >= 0", o.kinetic_friction);
  require(std::isfinite(o.damping) && o.damping >= 0.0, "damping", "finite and >= 0", o.damping);
  require(o.shading_options.crease_angle_deg >= 0.0 && o.shading_options.crease_angle_deg <= 180.0,
          "shading_options.crease_angle_deg", "in [0, 180]", o.shading_options.crease_angle_deg);
  if (!valid(o.shading_options.vertex_weighting)) fail("unknown vertex normal weighting");
  if (!valid(o.shading_options.sphere_weighting)) fail("unknown sphere normal weighting");
}

const TriangleMesh& ProxyRenderer::checked(const TriangleMesh& mesh, const TriangleBvh* surface,
                                           const ProxyOptions& options) {
  validate(options);
  if (mesh.triangles.empty()) throw InvalidInputError("proxy renderer: the mesh has no triangles");
  if (surface && &surface->mesh() != &mesh) {
    throw InvalidInputError("proxy renderer: the BVH was built over another mesh");
  }
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    if (!mesh.positions[v].allFinite()) {
      throw InvalidInputError("proxy renderer: vertex " + std::to_string(v) +
                              " has a non-finite coordinate");
    }
  }
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (std::uint32_t v : mesh.triangles[t]) {
      if (v >= mesh.positions.size()) {
        throw InvalidInputError("proxy renderer: triangle " + std::to_string(t) + " uses vertex " +
                                std::to_string(v) + " but the mesh has " +
                                std::to_string(mesh.positions.size()) + " vertices");
      }
    }
  }
  return mesh;
}

ProxyRenderer::ProxyRenderer(const TriangleMesh& mesh, const TriangleBvh& surface,
                             const ProxyOptions& options)
    : mesh_(checked(mesh, &surface, options)),
      surface_(&surface),
      options_(options),
      shading_(mesh, options.shading_options) {
  prepare();
}

ProxyRenderer::ProxyRenderer(const TriangleMesh& mesh, const ProxyOptions& options)
    : mesh_(checked(mesh, nullptr, options)),
      owned_surface_(std::make_unique<TriangleBvh>(mesh, BvhOptions{true})),
      surface_(owned_surface_.get()),
      options_(options),
      shading_(mesh, options.shading_options) {
  prepare();
}

ProxyRenderer::~ProxyRenderer() = default;

void ProxyRenderer::prepare() {
  const std::size_t n = mesh_.triangles.size();
  face_normals_.resize(n);
  for (std::size_t t = 0; t < n; ++t) {
    const Tri& tri = mesh_.triangles[t];
    const Vec3 cross = (mesh_.positions[tri[1]] - mesh_.positions[tri[0]])
                           .cross(mesh_.positions[tri[2]] - mesh_.positions[tri[0]]);
    const double length = cross.norm();
    face_normals_[t] = length > 0.0 ? Vec3(cross / length) : Vec3::Zero();
  }
  // Angle weights make the vertex pseudo-normal decide inside/outside exactly
  // (Baerentzen and Aanaes); the shading may use other weights.
  vertex_pseudo_normals_ = vertex_normals(mesh_, VertexNormalWeighting::kAngle);

  neighbours_ = triangle_neighbours(mesh_);

  const Box3 box = bounding_box(mesh_);
  const double scale =
      box.diagonal() + std::max(box.min.cwiseAbs().maxCoeff(), box.max.cwiseAbs().maxCoeff());
  skin_ = kSkinOfScale * (scale > 0.0 ? scale : 1.0);
}

void ProxyRenderer::set_options(const ProxyOptions& options) {
  validate(options);
  if (options.shading_options.vertex_weighting != options_.shading_options.vertex_weighting ||
      options.shading_options.sphere_weighting != options_.shading_options.sphere_weighting ||
      options.shading_options.crease_angle_deg != options_.shading_options.crease_angle_deg) {
    fail("the shading options are fixed when the renderer is built");
  }
  options_ = options;
}

void ProxyRenderer::reset() {
  started_ = false;
  contact_ = false;
  sliding_ = false;
  proxy_ = Vec3::Zero();
  proxy_normal_ = Vec3::Zero();
  proxy_hit_ = SurfaceHit{};
  contact_time_s_ = 0.0;
}

SurfaceHit ProxyRenderer::closest_within(const Vec3& p, double reach) const {
  // The last contact triangle and its neighbours bound the answer, so the BVH
  // only opens nodes nearer than that bound: a few near the contact.
  SurfaceHit best;
  if (proxy_hit_.found()) {
    const std::uint32_t last = proxy_hit_.triangle;
    best = hit_on(mesh_, last, p);
    for (std::uint32_t other : neighbours_[last]) {
      if (other == kNoTriangle) continue;
      const SurfaceHit h = hit_on(mesh_, other, p);
      if (h.distance < best.distance) best = h;
    }
    if (!(best.distance < reach)) best = SurfaceHit{};
  }
  const SurfaceHit found = surface_->closest_point(p, best.found() ? best.distance : reach);
  return found.found() ? found : best;
}

Vec3 ProxyRenderer::pseudo_normal(const SurfaceHit& hit) const {
  const Tri& tri = mesh_.triangles[hit.triangle];
  const Vec3& b = hit.barycentric;
  const int zeros = int(b[0] == 0.0) + int(b[1] == 0.0) + int(b[2] == 0.0);
  if (zeros >= 2) {
    const int k = b[0] != 0.0 ? 0 : (b[1] != 0.0 ? 1 : 2);
    return vertex_pseudo_normals_[tri[k]];
  }
  Vec3 n = face_normals_[hit.triangle];
  if (zeros == 1) {
    const int k = b[0] == 0.0 ? 0 : (b[1] == 0.0 ? 1 : 2);
    const std::uint32_t other = neighbours_[hit.triangle][(k + 1) % 3];  // the edge opposite k
    if (other != kNoTriangle) n += face_normals_[other];
  }
  return n;
}

double ProxyRenderer::signed_distance(const Vec3& p, const SurfaceHit& hit) const {
  return (p - hit.point).dot(pseudo_normal(hit)) >= 0.0 ? hit.distance : -hit.distance;
}

Vec3 ProxyRenderer::outward(const Vec3& p, const SurfaceHit& hit) const {
  const Vec3 d = p - hit.point;
  const double length = d.norm();
  const Vec3 pseudo = pseudo_normal(hit);
  if (length > 1e-3 * skin_) return d.dot(pseudo) >= 0.0 ? Vec3(d / length) : Vec3(-d / length);
  const double pseudo_length = pseudo.norm();
  return pseudo_length > 0.0 ? Vec3(pseudo / pseudo_length) : Vec3::UnitZ();
}

bool ProxyRenderer::settle(const Vec3& p, Placement& out) const {
  // Alternating pushes out of each surface the point is too near: exact on
  // one face, projections onto convex sets in a concave corner.
  const double r = options_.tool_radius + skin_;
  out.point = p;
  for (int pass = 0; pass < kSettlePasses; ++pass) {
    out.hit = closest_within(out.point, kInfinity);
    out.normal = outward(out.point, out.hit);
    if (signed_distance(out.point, out.hit) >= r - 0.5 * skin_) return true;
    out.point = out.hit.point + r * out.normal;
  }
  out.hit = closest_within(out.point, kInfinity);
  out.normal = outward(out.point, out.hit);
  return signed_distance(out.point, out.hit) >= r - 0.5 * skin_;
}

bool ProxyRenderer::sweep(const Vec3& from, const Vec3& to, Placement& stop) const {
  // Conservative advancement: the proxy may always move by its clearance, so
  // it can never step through a wall however thin, and queries are bounded by
  // what the rest of the path can reach.
  const double r = options_.tool_radius + skin_;
  const Vec3 path = to - from;
  const double length = path.norm();
  if (!(length > 0.0)) return false;
  const double tolerance = std::max(skin_, 1e-3 * length);
  double t = 0.0;
  Vec3 q = from;
  SurfaceHit hit;
  bool judged_by_end = true;
  for (int k = 0; k < kSweepSteps; ++k) {
    q = from + t * path;
    hit = closest_within(q, r + (1.0 - t) * length + tolerance);
    if (!hit.found()) return false;
    const double gap = hit.distance - r;
    if (gap <= tolerance) {
      const Vec3 n = outward(q, hit);
      if (path.dot(n) < 0.0) {
        stop.point = hit.point + r * n;
        stop.hit = hit;
        stop.normal = n;
        return true;
      }
      break;  // grazing or leaving the surface it touches
    }
    t += gap / length;
    if (t >= 1.0) {
      judged_by_end = false;
      break;
    }
  }
  if (!judged_by_end) return false;
  const SurfaceHit end = closest_within(to, r + tolerance);
  if (!end.found() || signed_distance(to, end) >= r) return false;
  // q is admissible (every step was within its clearance): stop there.
  stop.point = q;
  stop.hit = hit;
  stop.normal = outward(q, hit);
  return true;
}

void ProxyRenderer::place(const Placement& placement) {
  proxy_ = placement.point;
  proxy_hit_ = placement.hit;
  proxy_normal_ = placement.normal;
}

ProxyResult ProxyRenderer::free_result(const Vec3& device_point) {
  contact_ = false;
  sliding_ = false;
  contact_time_s_ = 0.0;
  proxy_ = device_point;
  ProxyResult result;
  result.proxy = device_point;
  return result;
}

ProxyResult ProxyRenderer::step(const Vec3& device_point, const Vec3& device_velocity,
                                double dt_s) {
  if (!device_point.allFinite() || !device_velocity.allFinite() || !std::isfinite(dt_s) ||
      dt_s < 0.0) {
    reset();
    return ProxyResult{};
  }
  const double r = options_.tool_radius + skin_;
  if (!started_) {
    const SurfaceHit hit = surface_->closest_point(device_point);
    const double clearance = signed_distance(device_point, hit);
    if (clearance >= r) {
      started_ = true;
      return free_result(device_point);
    }
    Placement nearest;
    settle(hit.point + r * outward(device_point, hit), nearest);
    if (clearance < 0.0) {
      // Starting inside the part: pushing the hand out at once would jolt it
      // (and behind an open scan "inside" is a whole half-space), so the
      // surface only becomes solid once the device has come out.
      ProxyResult held;
      held.proxy = nearest.point;
      held.surface_point = nearest.hit.point;
      held.held_off = true;
      return held;
    }
    // Outside the part but within the tool's reach: touching from the start.
    started_ = true;
    place(nearest);
    contact_ = true;
    sliding_ = false;
  } else if (!contact_) {
    Placement stop;
    if (!sweep(proxy_, device_point, stop)) return free_result(device_point);
    place(stop);
    contact_ = true;
    sliding_ = false;  // static friction holds a proxy that has just landed
  }
  return contact_result(device_point, device_velocity, dt_s);
}

ProxyResult ProxyRenderer::contact_result(const Vec3& x, const Vec3& v, double dt_s) {
  const ProxyOptions& o = options_;
  const double r = o.tool_radius + skin_;
  const double k = o.stiffness;

  // The frictionless goal: the admissible point nearest the device, taken on
  // the proxy's side of the surface.
  const SurfaceHit device_hit = closest_within(x, kInfinity);
  const Vec3 device_normal = outward(x, device_hit);
  const double device_clearance = signed_distance(x, device_hit);
  Placement goal;
  bool have_goal = false;
  if (device_normal.dot(proxy_normal_) < kMaxTurnCos) {
    if (device_clearance >= r && (x - proxy_).dot(proxy_normal_) >= 0.0) return free_result(x);
    have_goal = settle(x + (proxy_ - x).dot(proxy_normal_) * proxy_normal_, goal);
  } else {
    if (device_clearance >= r) return free_result(x);
    have_goal = settle(device_hit.point + r * device_normal, goal);
  }

  // Static then kinetic friction on the proxy's lag behind the goal.
  bool slid = false;
  if (have_goal) {
    const double goal_depth = std::max(0.0, (goal.point - x).dot(goal.normal));
    const double kinetic_n = o.kinetic_friction * k * goal_depth;
    const Vec3 lag = proxy_ - goal.point;
    const Vec3 lag_t = lag - lag.dot(goal.normal) * goal.normal;
    const double tangential_n = k * lag_t.norm();
    const double breakaway_n = sliding_ ? kinetic_n : std::max(o.static_friction_n, kinetic_n);
    // A margin of rounding size (and of the skin, for frictionless contact)
    // keeps a proxy that sits exactly at the friction limit from creeping.
    if (tangential_n > breakaway_n * (1.0 + 1e-9) + k * skin_) {
      const Vec3 kept = (kinetic_n / tangential_n) * lag_t;  // leaves exactly mu_k F_N
      Placement moved;
      if (settle(goal.point + kept, moved)) {
        place(moved);
        slid = true;
      }
    }
  }
  sliding_ = slid;
  contact_time_s_ += dt_s;

  // Virtual wall on the geometric normal, then shading turns it.
  const Vec3 spring = k * (proxy_ - x);
  const Vec3 n = proxy_normal_;
  const double along = spring.dot(n);
  const double normal_n = std::max(0.0, along);
  const Vec3 tangential = spring - along * n;
  ProxyResult result;
  Vec3 used = n;
  if (o.shading) {
    const Vec3 shaded = o.tool_radius > 0.0 ? shading_.in_sphere(proxy_hit_, o.tool_radius)
                                            : shading_.at(proxy_hit_);
    // A shaded normal facing away from the real one (a fold thinner than the
    // tool) would pull the device in; the real normal is safer there.
    if (shaded.dot(n) > 0.0) used = shaded;
  }
  if (used == n) {
    result.force = normal_n * n + tangential;
  } else {
    const Eigen::Quaterniond turn = Eigen::Quaterniond::FromTwoVectors(n, used);
    result.force = normal_n * used + turn * tangential;
  }
  result.force -= o.damping * (v - v.dot(used) * used);
  result.proxy = proxy_;
  result.surface_point = proxy_hit_.point;
  result.normal = used;
  result.triangle = proxy_hit_.triangle;
  result.depth = normal_n / k;
  result.normal_force = normal_n;
  result.contact = true;
  result.sliding = slid;
  return result;
}

std::size_t ProxyRenderer::memory_bytes() const {
  return (owned_surface_ ? owned_surface_->memory_bytes() : 0) + shading_.memory_bytes() +
         face_normals_.capacity() * sizeof(Vec3) +
         vertex_pseudo_normals_.capacity() * sizeof(Vec3) +
         neighbours_.capacity() * sizeof(neighbours_[0]);
}

}  // namespace shotpaint::haptics
