// Force shading (mesh-painting paper, section 6): smooth normals for the
// force direction, so that sliding over a faceted surface feels like sliding
// over the smooth one. Vertex normals are computed once; at a contact the
// normal is blended barycentrically from them (eq. 10), and for a sphere tool
// averaged over the vertices inside the tool (eq. 11). The force's magnitude
// still comes from the real (faceted) geometry.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "shotpaint/geometry/paint/triangle_bvh.h"
#include "shotpaint/geometry/triangle_mesh.h"

namespace shotpaint::haptics {

enum class VertexNormalWeighting {
  kAngle,  // each triangle weighted by its corner angle at the vertex (mesh-independent)
  kArea,   // each triangle weighted by its area
};

// How the sphere tool's normal weighs the vertices inside it.
enum class SphereNormalWeighting {
  // The paper's eq. 11 as written: every vertex strictly inside counts fully;
  // with none inside, the eq. 10 normal at the contact. Jumps when a vertex
  // enters or leaves the sphere.
  kUniform,
  // Weight (1 - (d/R)^2)^2 at distance d, falling smoothly to 0 at the rim,
  // plus the eq. 10 normal at the contact with weight 1: continuous as the
  // tool moves, and equal to eq. 10 when no vertex is inside.
  kSmooth,
};

// Unit normal of every vertex: the weighted average of its triangles' normals
// (zero for a vertex in no non-degenerate triangle). Throws InvalidInputError
// for a triangle index past the positions. Not tick-safe (allocates).
std::vector<Vec3> vertex_normals(const TriangleMesh& mesh,
                                 VertexNormalWeighting weighting = VertexNormalWeighting::kAngle);

// Eq. 10: the hit triangle's vertex normals blended with the hit's
// barycentric weights, normalized; continuous across edges because
// neighbours share their edge's vertex normals. Precondition: hit.found(),
// `normals` from vertex_normals(mesh). Zero if the blend vanishes. Tick-safe.
Vec3 interpolated_normal(const TriangleMesh& mesh, const std::vector<Vec3>& normals,
                         const SurfaceHit& hit);

// The triangle across each edge j (v[j] -> v[j+1]) of every triangle, or
// 0xFFFFFFFF on a border or an edge shared by more than two triangles.
// Precondition: valid indices. Not tick-safe (allocates).
std::vector<std::array<std::uint32_t, 3>> triangle_neighbours(const TriangleMesh& mesh);

struct ShadingOptions {
  VertexNormalWeighting vertex_weighting = VertexNormalWeighting::kAngle;
  SphereNormalWeighting sphere_weighting = SphereNormalWeighting::kSmooth;
  // Edges whose two face normals differ by more than this stay sharp: eq. 10
  // does not average normals across them, so a CAD part's flat faces feel
  // flat up to their edges. 180 averages across every edge, as the paper does
  // (which rounds a box into a dome). Must lie in [0, 180].
  double crease_angle_deg = 60.0;
};

// Vertex normals of one mesh plus a bounding-volume tree over its vertices
// (leaves of 8) for the sphere-tool average. Built once, O(V log V); the
// mesh must outlive it and not move. Memory: one Vec3 per vertex and three
// per triangle (the corner normals eq. 10 blends) plus about 0.25 tree nodes
// (56 bytes) per vertex.
class ShadedNormals {
 public:
  // Throws InvalidInputError for a triangle index past the positions or a
  // crease angle outside [0, 180].
  explicit ShadedNormals(const TriangleMesh& mesh, const ShadingOptions& options = {});

  // Eq. 10 at `hit`: the hit triangle's corner normals blended with the
  // hit's barycentric weights, normalized. A corner's normal averages the
  // triangles around its vertex that are reached without crossing a crease
  // (all of them when there is none: then it is the vertex normal), so the
  // result is continuous across every edge that is not a crease. Tick-safe.
  Vec3 at(const SurfaceHit& hit) const;

  // Eq. 11 for a sphere tool of `radius` touching the surface at `contact`:
  // the paper's tool sphere is centred on the surface, so the sphere averaged
  // over is centred at contact.point. Returns a unit normal (the eq. 10 one
  // when no vertex counts, or radius is 0). Precondition: contact.found(),
  // radius >= 0. Tick-safe: the tree walk uses a fixed stack and sums as it
  // goes (no scratch list). A subtree of 64 vertices or more lying wholly
  // inside the sphere adds its precomputed moments instead of its vertices,
  // so the cost is O(log V + vertices near the sphere's surface), not of all
  // the vertices inside it.
  Vec3 in_sphere(const SurfaceHit& contact, double radius) const;

  // One normal per vertex over all its triangles (vertex_normals()); eq. 11 averages these.
  const std::vector<Vec3>& vertex_normals() const { return normals_; }
  // The normal of corner k of triangle t is corner_normals()[3 t + k].
  const std::vector<Vec3>& corner_normals() const { return corner_normals_; }
  const ShadingOptions& options() const { return options_; }
  std::size_t memory_bytes() const;

 private:
  struct Node {
    Box3 box;
    std::uint32_t first;  // leaf: first index into order_; inner: right child (left is next)
    std::uint32_t count;  // leaf: vertex count; inner: 0
    std::uint32_t moments = 0xFFFFFFFFu;  // index into moments_, for larger subtrees
  };
  // Sums over a subtree's vertices of n_v times powers of y = x_v - origin,
  // enough to evaluate the smooth eq. 11 weight (1 - |x - c|^2 / r^2)^2
  // summed over the subtree for any centre c in one go, when the subtree
  // lies wholly inside the tool sphere.
  struct Moments {
    Vec3 origin = Vec3::Zero();
    Vec3 s0 = Vec3::Zero();                        // sum n
    Eigen::Matrix3d s1 = Eigen::Matrix3d::Zero();  // sum n y^T
    Vec3 s2 = Vec3::Zero();                        // sum n |y|^2
    std::array<Eigen::Matrix3d, 3> m{Eigen::Matrix3d::Zero(), Eigen::Matrix3d::Zero(),
                                     Eigen::Matrix3d::Zero()};  // sum n_i y y^T
    Eigen::Matrix3d s3 = Eigen::Matrix3d::Zero();               // sum n |y|^2 y^T
    Vec3 s4 = Vec3::Zero();                                     // sum n |y|^4
  };
  void build_corner_normals();
  // Inner nodes of kMomentsFrom vertices or more get their subtree's moments.
  void add_moments(std::uint32_t index, std::uint32_t begin, std::uint32_t end);
  Vec3 weighted_sum(const Moments& m, const Vec3& centre, double r2, bool smooth) const;

  const TriangleMesh& mesh_;
  ShadingOptions options_;
  std::vector<Vec3> normals_;
  std::vector<Vec3> corner_normals_;
  std::vector<Node> nodes_;
  std::vector<Moments> moments_;
  std::vector<std::uint32_t> order_;  // vertices with a normal, grouped by leaf
};

}  // namespace shotpaint::haptics
