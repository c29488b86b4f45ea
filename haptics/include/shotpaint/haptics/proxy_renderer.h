// The force a stylus feels on a mesh (mesh-painting paper, sections 3 and 6):
// a god-object proxy sphere that stays outside the surface while the device
// point sinks in, a virtual-wall spring F = K (X_proxy - X_device) between
// them, static and kinetic friction, viscous damping, and force shading.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "shotpaint/geometry/paint/triangle_bvh.h"
#include "shotpaint/geometry/triangle_mesh.h"
#include "shotpaint/haptics/force_shading.h"

namespace shotpaint::haptics {

struct ProxyOptions {
  // Proxy sphere radius, model units; 0 = point tool. The proxy's centre
  // stays this far outside the surface, so a sphere tool feels the surface
  // offset outward by its radius.
  double tool_radius = 0.0;
  double stiffness = 0.4;  // K, N per model unit (0.4 N/mm = 400 N/m, a Touch's limit)
  // Friction as in the paper (section 6): the proxy sticks while the
  // tangential force is at most static_friction_n (the paper's F_s, a fixed
  // threshold, not mu_s F_N) and then slides with kinetic friction
  // kinetic_friction * F_N. Break-away needs max(F_s, mu_k F_N): kinetic
  // friction never exceeds the force that set the proxy moving.
  double static_friction_n = 0.3;  // F_s, newtons
  double kinetic_friction = 0.2;   // mu_k, dimensionless
  // c, N s per model unit: -c v_t opposes the device velocity along the
  // surface while in contact (the paper's eq. 8 damps the sliding motion;
  // the normal part is left undamped so the wall does not feel sticky when
  // the stylus lifts off).
  double damping = 0.001;
  bool shading = true;  // force direction from vertex normals (eq. 10, 11)
  ShadingOptions shading_options;
};

// Throws InvalidInputError naming the first field that is out of range: radius,
// friction and damping must be finite and >= 0, stiffness finite and > 0, the
// crease angle in [0, 180], the weightings known enumerators.
void validate(const ProxyOptions& options);

inline constexpr std::uint32_t kNoTriangle = 0xFFFFFFFFu;

// One step's outcome (model frame).
struct ProxyResult {
  Vec3 force = Vec3::Zero();             // newtons, on the device
  Vec3 proxy = Vec3::Zero();             // the proxy's centre (the device point out of contact)
  Vec3 surface_point = Vec3::Zero();     // where the proxy touches the surface (in contact)
  Vec3 normal = Vec3::Zero();            // unit normal the force was built on; zero out of contact
  std::uint32_t triangle = kNoTriangle;  // the proxy's contact triangle
  double depth = 0.0;         // how far the device is behind the proxy along the geometric normal
  double normal_force = 0.0;  // F_N = K depth, newtons
  bool contact = false;
  bool sliding = false;  // the proxy moved under kinetic friction this step
  // Started or reset with the device inside the part: no force until it
  // comes out; `proxy` is then the nearest admissible point.
  bool held_off = false;
};

// Renders one tool on one mesh, one step per haptic tick.
//
// Inside and outside: a point is inside when it lies behind the surface at
// its closest point, judged by the angle-weighted pseudo-normal of the
// closest feature (face, edge or vertex), which is exact for a closed,
// consistently oriented mesh; on an open mesh the front is the side the
// triangles face. The proxy never crosses the surface: in free space it
// follows the device by conservative advancement (steps no longer than the
// clearance to the surface; a path that only grazes the surface is judged by
// its end point), in contact it goes to the admissible point nearest the
// device (distance tool_radius, pushed out of each surface in turn in
// concave corners), less the friction lag. A goal whose closest surface faces
// more than 60 degrees away from the proxy's is judged to be through a thin
// wall or past the middle of the part, and is replaced by the device point
// projected on the proxy's tangent plane. Contact ends when the device is
// outside the tool's reach on the proxy's side. A skin of 1e-9 of the
// model's size keeps a point proxy off the surface so its side is never in
// doubt.
//
// Temporal coherence: every closest-point query near the proxy first
// measures the last contact triangle and its three edge neighbours, then asks
// the BVH only for something strictly closer than that, so the traversal
// visits a few nodes near the contact whatever the triangle count.
//
// Force: with shading off, F = K (X_proxy - X_device) - c v_t. With shading
// on, the spring's normal part K depth points along the shaded normal (eq. 10
// at the contact for a point tool, eq. 11 over the tool sphere centred at the
// contact for a sphere tool; see ShadedNormals, creases stay sharp) and its
// tangential (friction) part is turned with it, so the direction has no
// jumps across smooth edges while the magnitude follows the real geometry. The proxy itself always
// moves on the real geometry (queries go to the original mesh, which subdivision never moves).
class ProxyRenderer {
 public:
  // Borrows `mesh` and `surface` (a TriangleBvh built over that mesh); both
  // must outlive the renderer. Give `surface` oriented bounds (BvhOptions)
  // for a sphere tool on a fine mesh: its queries come from a tool radius
  // off the surface, where axis-aligned boxes alone open a number of nodes
  // that grows with the triangle density. Throws InvalidInputError for bad options, an
  // empty mesh, bad indices, or a BVH built over another mesh.
  ProxyRenderer(const TriangleMesh& mesh, const TriangleBvh& surface,
                const ProxyOptions& options = {});
  // Builds and owns a BVH with oriented bounds over `mesh`, which must
  // outlive the renderer.
  explicit ProxyRenderer(const TriangleMesh& mesh, const ProxyOptions& options = {});
  ~ProxyRenderer();
  ProxyRenderer(const ProxyRenderer&) = delete;
  ProxyRenderer& operator=(const ProxyRenderer&) = delete;

  // One haptic tick: moves the proxy towards `device_point` (model units)
  // and returns the force for `device_velocity` (model units per second).
  // dt_s (>= 0) is the tick length; it only feeds contact_time_s(). A
  // non-finite input resets the renderer and returns zero force. After
  // construction or reset(), while the device point is inside the part, there
  // is no force (held_off): the surface becomes solid once the device has
  // come out (outside the part but within tool_radius it is in contact at
  // once). Tick-safe: no allocation, locks or I/O; cost a handful of coherent
  // closest-point queries (p50 1-3 us, p99 4-11 us on the 69k bunny here).
  ProxyResult step(const Vec3& device_point, const Vec3& device_velocity, double dt_s);

  // Forgets the contact and the proxy; the next step starts afresh (held off
  // if the device is inside). Tick-safe.
  void reset();

  // Validates and replaces the options (tool radius, stiffness, friction,
  // damping, shading on/off); the contact is kept. shading_options are fixed
  // at construction (a different value throws). Tick-safe unless it throws.
  void set_options(const ProxyOptions& options);
  const ProxyOptions& options() const { return options_; }
  const ShadedNormals& shading() const { return shading_; }
  // Seconds the proxy has been in contact without a break (0 out of contact).
  double contact_time_s() const { return contact_time_s_; }
  std::size_t memory_bytes() const;

 private:
  // A candidate proxy position with its closest surface point and outward normal.
  struct Placement {
    Vec3 point = Vec3::Zero();
    SurfaceHit hit;
    Vec3 normal = Vec3::Zero();
  };
  static const TriangleMesh& checked(const TriangleMesh& mesh, const TriangleBvh* surface,
                                     const ProxyOptions& options);
  void prepare();
  SurfaceHit closest_within(const Vec3& p, double reach) const;
  Vec3 pseudo_normal(const SurfaceHit& hit) const;
  Vec3 outward(const Vec3& p, const SurfaceHit& hit) const;
  double signed_distance(const Vec3& p, const SurfaceHit& hit) const;
  bool settle(const Vec3& p, Placement& out) const;
  bool sweep(const Vec3& from, const Vec3& to, Placement& stop) const;
  void place(const Placement& placement);
  ProxyResult free_result(const Vec3& device_point);
  ProxyResult contact_result(const Vec3& device_point, const Vec3& device_velocity, double dt_s);

  const TriangleMesh& mesh_;
  std::unique_ptr<TriangleBvh> owned_surface_;
  const TriangleBvh* surface_;
  ProxyOptions options_;
  ShadedNormals shading_;
  std::vector<Vec3> face_normals_;
  std::vector<Vec3> vertex_pseudo_normals_;               // angle-weighted, for the inside test
  std::vector<std::array<std::uint32_t, 3>> neighbours_;  // across edge j = v[j] -> v[j+1]
  double skin_ = 0.0;

  bool started_ = false;
  bool contact_ = false;
  bool sliding_ = false;
  Vec3 proxy_ = Vec3::Zero();
  Vec3 proxy_normal_ = Vec3::Zero();
  SurfaceHit proxy_hit_;
  double contact_time_s_ = 0.0;
};

}  // namespace shotpaint::haptics
