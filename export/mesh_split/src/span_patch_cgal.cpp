#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/fair.h>
#include <CGAL/Polygon_mesh_processing/refine.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>
#include <CGAL/Surface_mesh.h>

#include <cmath>
#include <iterator>
#include <tuple>

#include "span_patch.h"

namespace shotpaint {

namespace PMP = CGAL::Polygon_mesh_processing;
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;

std::optional<SpanPatch> span_loop(const std::vector<Vec3>& loop, const std::vector<Vec3>& outside,
                                   bool fair) {
  if (loop.size() < 3) return std::nullopt;
  std::vector<Point> points;
  points.reserve(loop.size());
  for (const Vec3& p : loop) points.emplace_back(p.x(), p.y(), p.z());
  std::vector<std::tuple<int, int, int>> triangles;
  if (outside.size() == loop.size()) {
    std::vector<Point> third;
    for (const Vec3& p : outside) third.emplace_back(p.x(), p.y(), p.z());
    PMP::triangulate_hole_polyline(points, third, std::back_inserter(triangles));
  } else {
    PMP::triangulate_hole_polyline(points, std::back_inserter(triangles));
  }
  if (triangles.empty()) return std::nullopt;

  Mesh mesh;
  std::vector<Mesh::Vertex_index> vertex;
  for (const Point& p : points) vertex.push_back(mesh.add_vertex(p));
  for (const auto& [a, b, c] : triangles) {
    if (mesh.add_face(vertex[a], vertex[b], vertex[c]) == Mesh::null_face()) return std::nullopt;
  }
  std::vector<Mesh::Face_index> new_faces;
  std::vector<Mesh::Vertex_index> new_vertices;
  PMP::refine(mesh, faces(mesh), std::back_inserter(new_faces), std::back_inserter(new_vertices),
              PMP::parameters::density_control_factor(std::sqrt(2.0)));
  // Continuity 0: the membrane (Laplacian) fairing. Higher orders need two
  // rings of held vertices round the patch; it has one, the loop.
  if (fair && !new_vertices.empty() &&
      !PMP::fair(mesh, new_vertices, PMP::parameters::fairing_continuity(0))) {
    return std::nullopt;
  }

  SpanPatch out;
  const std::uint32_t n = static_cast<std::uint32_t>(loop.size());
  for (Mesh::Vertex_index v : mesh.vertices()) {
    if (static_cast<std::uint32_t>(v) < n) continue;
    const Point& p = mesh.point(v);
    out.inner.emplace_back(p.x(), p.y(), p.z());
  }
  for (Mesh::Face_index f : mesh.faces()) {
    std::array<std::uint32_t, 3> t{};
    int k = 0;
    for (Mesh::Vertex_index v : vertices_around_face(mesh.halfedge(f), mesh)) {
      t[static_cast<std::size_t>(k++)] = static_cast<std::uint32_t>(v);
    }
    out.triangles.push_back(t);
  }
  return out;
}

}  // namespace shotpaint
