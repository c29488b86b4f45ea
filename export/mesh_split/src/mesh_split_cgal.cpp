// The only translation unit that includes CGAL. The kernel is exact (Epeck):
// with rounded constructions (Epick) a chain of Booleans left vertices a few
// ulps off the edge they split, and folds there, wherever a cut grazes the
// part's vertices or edges (symmetric parts, curve points on edges). Bodies
// are rounded to doubles once, at the end, and checked as rounded.
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <sstream>

#include "shotpaint/export/mesh_split/mesh_split.h"
#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/paint/triangle_bvh.h"
#include "skin_tool.h"
#include "span_bodies.h"
#include "split_text.h"
#include "sweep_tube.h"

namespace shotpaint {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using Kernel = CGAL::Exact_predicates_exact_constructions_kernel;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;

// The skin tool pokes out of the part by this fraction of the thickness, so
// its outer face never lies on the part's surface.
constexpr double kSkinOvershoot = 0.05;
// Tubes reach past the part by this many part diagonals; holes' tubes reach
// farther, so their caps never lie on the outer tube's. Their walls are cut
// into layers this many mean part edges high.
constexpr double kTubeReach = 0.05;
constexpr double kHoleReach = 0.1;
constexpr double kTubeLayerEdges = 16.0;
// A piece smaller than this fraction of the part's volume counts as empty.
constexpr double kEmptyFraction = 1e-9;
// Edges shorter than this fraction of the part's diagonal are rounding noise.
constexpr double kNeedleFraction = 1e-10;
// A painted triangle lies on its body when its middle is this fraction of
// the part's diagonal from it; a sweep may leave this share of a region's
// surface facing it elsewhere before the cut counts as wrong.
constexpr double kOnSurfaceFraction = 1e-6;
constexpr double kStrayShare = 0.25;
// A triangle faces along a sweep when the cosine to it is above this.
constexpr double kFacingCosine = 0.1;

Vec3 to_vec3(const Point& p) {
  return {CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())};
}

// Builds the halfedge mesh; returns the index of the first triangle that
// could not be added (non-manifold or against its neighbours' orientation).
std::optional<std::size_t> to_cgal(const TriangleMesh& mesh, Mesh& out) {
  out.clear();
  std::vector<Mesh::Vertex_index> vertices;
  vertices.reserve(mesh.positions.size());
  for (const Vec3& p : mesh.positions)
    vertices.push_back(out.add_vertex(Point(p.x(), p.y(), p.z())));
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const Tri& t = mesh.triangles[i];
    if (out.add_face(vertices[t[0]], vertices[t[1]], vertices[t[2]]) == Mesh::null_face()) return i;
  }
  return std::nullopt;
}

TriangleMesh to_plain(const Mesh& mesh) {
  TriangleMesh out;
  std::vector<std::uint32_t> index(mesh.num_vertices() + mesh.number_of_removed_vertices(), 0);
  for (Mesh::Vertex_index v : mesh.vertices()) {
    index[v.idx()] = static_cast<std::uint32_t>(out.positions.size());
    out.positions.push_back(to_vec3(mesh.point(v)));
  }
  for (Mesh::Face_index f : mesh.faces()) {
    Tri t{};
    int j = 0;
    for (Mesh::Vertex_index v : CGAL::vertices_around_face(mesh.halfedge(f), mesh))
      t[j++] = index[v.idx()];
    out.triangles.push_back(t);
  }
  return out;
}

Vec3 centroid(const Mesh& mesh, Mesh::Face_index f) {
  Vec3 sum = Vec3::Zero();
  for (Mesh::Vertex_index v : CGAL::vertices_around_face(mesh.halfedge(f), mesh))
    sum += to_vec3(mesh.point(v));
  return sum / 3.0;
}

// Where the first pair of intersecting triangles meets (their centroids'
// midpoint: close enough to find the spot), if any.
std::optional<Vec3> self_intersection(const Mesh& mesh) {
  std::vector<std::pair<Mesh::Face_index, Mesh::Face_index>> pairs;
  PMP::self_intersections(mesh, std::back_inserter(pairs), CGAL::parameters::maximum_number(1));
  if (pairs.empty()) return std::nullopt;
  return 0.5 * (centroid(mesh, pairs[0].first) + centroid(mesh, pairs[0].second));
}

CGAL::Bbox_3 bbox(const Mesh& mesh) {
  CGAL::Bbox_3 box;
  for (Mesh::Vertex_index v : mesh.vertices()) box += mesh.point(v).bbox();
  return box;
}

double volume(const Mesh& mesh) {
  return mesh.number_of_faces() == 0 ? 0.0 : CGAL::to_double(PMP::volume(mesh));
}

// Checks the part as the Booleans need it and turns it outward if it is
// inside out. Face i of the result is triangle i of `mesh`.
Mesh checked_part(const TriangleMesh& mesh) {
  Mesh part;
  if (const auto bad = to_cgal(mesh, part)) {
    const Tri& t = mesh.triangles[*bad];
    std::ostringstream out;
    out << "the mesh does not bound a volume: triangle " << *bad << " (vertices " << t[0] << ", "
        << t[1] << ", " << t[2]
        << ") meets a neighbour along an edge already used twice or in the same direction "
        << "(non-manifold or inconsistently oriented) near " << text(mesh.positions[t[0]]);
    throw InvalidInputError(out.str());
  }
  std::size_t border = 0;
  Vec3 example = Vec3::Zero();
  for (Mesh::Halfedge_index h : part.halfedges()) {
    if (!part.is_border(h)) continue;
    if (border++ == 0) example = to_vec3(part.point(part.target(h)));
  }
  if (border > 0)
    throw InvalidInputError("the mesh does not bound a volume: it is open, with " +
                            std::to_string(border) +
                            " border edges (holes in the surface), e.g. at " + text(example));
  if (const auto at = self_intersection(part))
    throw InvalidInputError("the mesh self-intersects at " + text(*at) +
                            "; the Booleans need a mesh free of self-intersections");
  // An inside-out mesh passes does_bound_a_volume with a negative volume.
  if (!PMP::does_bound_a_volume(part) || volume(part) < 0.0) {
    PMP::orient_to_bound_a_volume(part);
    if (!PMP::does_bound_a_volume(part) || volume(part) <= 0.0)
      throw InvalidInputError(
          "the mesh does not bound a volume: its shells cannot be oriented consistently");
  }
  return part;
}

// Turns a tool built from plain arrays into a closed, outward CGAL mesh, or
// says what is wrong with it (as `problem`, with a location).
std::optional<std::string> make_tool(const TriangleMesh& plain, Mesh& tool) {
  if (const auto bad = to_cgal(plain, tool))
    return "it is not manifold near " + text(plain.positions[plain.triangles[*bad][0]]);
  if (const auto at = self_intersection(tool)) return "it folds onto itself near " + text(*at);
  if (volume(tool) < 0.0) PMP::reverse_face_orientations(tool);
  if (!PMP::does_bound_a_volume(tool)) return "it does not bound a volume";
  return std::nullopt;
}

// Rounding a body to doubles can leave two vertices a few ulps apart joined
// by a needle that folds, where a cut grazed a vertex or edge of the part.
// Collapsing edges shorter than `min_length` removes those needles.
void collapse_needles(Mesh& mesh, double min_length) {
  const double squared = min_length * min_length;
  for (bool changed = true; changed;) {
    changed = false;
    std::vector<Mesh::Edge_index> short_edges;
    for (Mesh::Edge_index e : mesh.edges()) {
      const Mesh::Halfedge_index h = mesh.halfedge(e);
      if ((to_vec3(mesh.point(mesh.source(h))) - to_vec3(mesh.point(mesh.target(h))))
              .squaredNorm() < squared)
        short_edges.push_back(e);
    }
    for (Mesh::Edge_index e : short_edges) {
      if (mesh.is_removed(e) || !CGAL::Euler::does_satisfy_link_condition(e, mesh)) continue;
      const Mesh::Halfedge_index h = mesh.halfedge(e);
      if ((to_vec3(mesh.point(mesh.source(h))) - to_vec3(mesh.point(mesh.target(h))))
              .squaredNorm() >= squared)
        continue;
      CGAL::Euler::collapse_edge(e, mesh);
      changed = true;
    }
  }
  mesh.collect_garbage();
}

// A vertex joining two fans of triangles (corefinement keeps edges manifold,
// but where a tool only grazes the surface a vertex can still pinch): the
// halfedges around it are fewer than those pointing at it.
std::optional<Vec3> pinched_vertex(const Mesh& mesh) {
  std::vector<std::size_t> pointing(mesh.num_vertices() + mesh.number_of_removed_vertices(), 0);
  for (Mesh::Halfedge_index h : mesh.halfedges()) ++pointing[mesh.target(h).idx()];
  for (Mesh::Vertex_index v : mesh.vertices()) {
    std::size_t around = 0;
    for (Mesh::Halfedge_index h : CGAL::halfedges_around_target(mesh.halfedge(v), mesh)) {
      (void)h;
      ++around;
    }
    if (around != pointing[v.idx()]) return to_vec3(mesh.point(v));
  }
  return std::nullopt;
}

// One corefinement of `solid` with `tool`: the part inside the tool and the
// part outside it.
std::pair<Mesh, Mesh> split_by(const Mesh& solid, const Mesh& tool, const std::string& step) {
  Mesh a = solid, b = tool, inside, outside;
  const std::array<boost::optional<Mesh*>, 4> out{boost::none, &inside, &outside, boost::none};
  std::array<bool, 4> manifold{};
  try {
    manifold = PMP::corefine_and_compute_boolean_operations(a, b, out);
  } catch (const std::exception& e) {
    throw TopologyError(step + ": the Boolean failed: " + e.what());
  }
  if (!manifold[1] || !manifold[2])
    throw TopologyError(
        step + ": the Boolean's result is not manifold (the cut touches the part's surface along " +
        "an edge or at a point)");
  for (const Mesh* piece : {&inside, &outside})
    if (const auto at = pinched_vertex(*piece))
      throw TopologyError(
          step + ": the tool grazes the part's surface at " + text(*at) +
          " without crossing it, so a body pinches there; give another cut direction or thickness");
  return {std::move(inside), std::move(outside)};
}

Mesh unite(const Mesh& x, const Mesh& y, const std::string& step) {
  if (x.number_of_faces() == 0) return y;
  if (!CGAL::do_overlap(bbox(x), bbox(y))) {
    Mesh joined = x;
    joined.join(y);
    return joined;
  }
  Mesh a = x, b = y, out;
  bool manifold = false;
  try {
    manifold = PMP::corefine_and_compute_union(a, b, out);
  } catch (const std::exception& e) {
    throw TopologyError(step + ": joining the pieces failed: " + e.what());
  }
  if (!manifold) throw TopologyError(step + ": the pieces touch along an edge or at a point");
  return out;
}

Mesh subtract(const Mesh& x, const Mesh& y, const std::string& step) {
  return split_by(x, y, step).second;
}

struct SplitState {
  Mesh remaining;                   // what is still substrate
  std::map<Material, Mesh> bodies;  // painted bodies by material
  double empty_volume = 0.0;
};

// Cuts `tool` out of what remains and gives it to material m; `take_inside`
// false gives m what lies outside the tool instead.
void take_piece(SplitState& state, Material m, const Mesh& tool, bool take_inside,
                const std::string& step) {
  auto [inside, outside] = split_by(state.remaining, tool, step);
  Mesh& piece = take_inside ? inside : outside;
  if (volume(piece) <= state.empty_volume)
    throw TopologyError(
        step + ": it takes nothing from the part (an earlier cut took that volume, or the tool " +
        "misses the part)");
  state.bodies[m] = unite(state.bodies[m], piece, step);
  state.remaining = std::move(take_inside ? outside : inside);
}

// How a skin tool's inner face is offset, from exact to smooth: mitred
// first, then mean normals over ever wider surroundings.
struct Offsetting {
  bool mitred;
  double radius;  // in thicknesses
};
constexpr Offsetting kOffsettings[] = {{true, 1.0}, {false, 2.0}, {false, 4.0}};

std::optional<std::string> build_checked_skin_tool(const TriangleMesh& part,
                                                   const LeafMesh& painted,
                                                   const std::vector<std::uint32_t>& triangles,
                                                   double thickness, const Offsetting& offsetting,
                                                   Mesh& tool) {
  const std::vector<Vec3> offsets = skin_offsets(part, painted.base_of, triangles,
                                                 offsetting.radius * thickness, offsetting.mitred);
  return make_tool(build_skin_tool(part, offsets, triangles, thickness, kSkinOvershoot * thickness),
                   tool);
}

// Each material's skin in one Boolean when the tool of all its patches is
// sound; else patch by patch (their skins would overlap under the surface:
// the later one gets what the earlier left); else the same, offset more
// smoothly. One Boolean per patch is kept for when it is needed.
void split_skins(const TriangleMesh& part, const LeafMesh& painted, double thickness,
                 const MaterialTable& materials, SplitState& state) {
  std::map<Material, std::vector<std::uint32_t>> by_material;
  for (std::uint32_t i = 0; i < painted.materials.size(); ++i)
    if (painted.materials[i] != 0) by_material[painted.materials[i]].push_back(i);
  for (const auto& [m, triangles] : by_material) {
    const std::string name = "skin of '" + materials.at(m).name + "'";
    std::vector<std::vector<std::uint32_t>> patches;
    std::optional<std::string> problem;
    std::uint32_t where = triangles.front();
    bool done = false;
    for (const Offsetting& offsetting : kOffsettings) {
      Mesh tool;
      problem = build_checked_skin_tool(part, painted, triangles, thickness, offsetting, tool);
      if (!problem) {
        take_piece(state, m, tool, true, name);
        done = true;
        break;
      }
      if (patches.empty()) patches = patch_components(part, triangles);
      if (patches.size() == 1) continue;
      std::vector<Mesh> tools(patches.size());
      bool sound = true;
      for (std::size_t p = 0; p < patches.size() && sound; ++p) {
        problem =
            build_checked_skin_tool(part, painted, patches[p], thickness, offsetting, tools[p]);
        if (problem) {
          sound = false;
          where = patches[p].front();
        }
      }
      if (!sound) continue;
      for (std::size_t p = 0; p < patches.size(); ++p)
        take_piece(state, m, tools[p], true, name + ", patch " + std::to_string(p));
      done = true;
      break;
    }
    if (done) continue;
    std::ostringstream out;
    out << name << ", patch near " << text(part.positions[part.triangles[where][0]])
        << ": the patch offset inward by the thickness " << thickness << " is no valid solid ("
        << *problem << "): the thickness is too large for the surface's curvature there";
    throw InvalidInputError(out.str());
  }
}

void split_cuts(const std::vector<CutRegion>& regions, const std::vector<SmoothBoundary>& curves,
                const MaterialTable& materials, const TriangleMesh& part,
                const std::vector<Material>& painted_materials, SplitState& state) {
  const double diagonal = bounding_box(part).diagonal();
  double edges = 0.0;
  for (const Tri& t : part.triangles)
    for (int j = 0; j < 3; ++j)
      edges += (part.positions[t[(j + 1) % 3]] - part.positions[t[j]]).norm();
  const double layer =
      std::max(kTubeLayerEdges * edges / (3.0 * part.triangles.size()), 1e-3 * diagonal);
  // The tube through the mesh's own border meets the surface along existing
  // edges; where that border folds seen along the sweep (a repaint's tiny
  // zigzag), the smooth curve it follows makes the tube instead.
  auto tube = [&](const std::vector<Vec3>& border, int k, const Vec3& d, double reach,
                  const std::string& step) {
    double low = std::numeric_limits<double>::infinity(), high = -low;
    for (const Vec3& p : part.positions) {
      low = std::min(low, p.dot(d));
      high = std::max(high, p.dot(d));
    }
    Mesh out;
    std::optional<std::string> problem;
    for (const std::vector<Vec3>* loop : {&border, &curves[static_cast<std::size_t>(k)].points}) {
      try {
        problem = make_tool(
            build_sweep_tube(*loop, d, low - reach * diagonal, high + reach * diagonal, layer),
            out);
      } catch (const InvalidInputError& e) {
        problem = e.what();
      }
      if (!problem) return out;
    }
    throw InvalidInputError(step + ": the tube swept by curve " + std::to_string(k) + " along " +
                            text(d) + " is no valid solid (" + *problem +
                            "); give another cut direction");
  };
  for (const CutRegion& region : regions) {
    const std::string step = "cut of '" + materials.at(region.material).name + "'";
    if (region.outer_curve >= 0) {
      Mesh cutter = tube(region.outer, region.outer_curve, region.direction, kTubeReach, step);
      for (std::size_t h = 0; h < region.holes.size(); ++h) {
        const int k = region.hole_curves[h];
        cutter = subtract(cutter, tube(region.holes[h], k, region.direction, kHoleReach, step),
                          step + ", hole " + std::to_string(k));
      }
      take_piece(state, region.material, cutter, true, step);
    } else {
      Mesh holes;
      for (std::size_t h = 0; h < region.holes.size(); ++h)
        holes = unite(
            holes, tube(region.holes[h], region.hole_curves[h], region.direction, kHoleReach, step),
            step);
      take_piece(state, region.material, holes, false, step);
    }
  }
  // A sweep cuts right only where, seen along it, the border encloses its
  // region. A region reaching round the part's outline (a cap past the
  // equator) counts as a hole of the outline seen along the sweep, and its
  // body comes out as the ring outside the column. So the painted triangles
  // facing along their region's sweep (the side it is cut from) must lie on
  // their own body; those facing away may rightly go with another's column
  // (the floor under an unpainted hole's column).
  std::map<Material, std::vector<Vec3>> directions;
  for (const CutRegion& region : regions) directions[region.material].push_back(region.direction);
  for (const auto& [m, body] : state.bodies) {
    const TriangleMesh plain = to_plain(body);
    const TriangleBvh surface(plain);  // keeps a reference to the mesh
    double area = 0.0, stray = 0.0;
    for (std::size_t t = 0; t < part.triangles.size(); ++t) {
      if (painted_materials[t] != m) continue;
      const Tri& tri = part.triangles[t];
      const Vec3 a = part.positions[tri[0]], b = part.positions[tri[1]], c = part.positions[tri[2]];
      const Vec3 n = (b - a).cross(c - a);
      const double s = 0.5 * n.norm();
      bool facing = false;
      for (const Vec3& d : directions[m]) facing = facing || n.dot(d) > kFacingCosine * 2.0 * s;
      if (!facing) continue;
      area += s;
      if (surface.closest_point((a + b + c) / 3.0).distance > kOnSurfaceFraction * diagonal)
        stray += s;
    }
    if (stray > kStrayShare * area) {
      std::ostringstream out;
      out << "cut of '" << materials.at(m).name << "': the sweep leaves "
          << std::lround(100.0 * stray / area)
          << " % of the region's surface facing it outside the region's body (seen along the "
             "sweep, the border does not enclose the region: it reaches round the part's "
             "outline); span its border (--surface span) or give another direction";
      throw TopologyError(out.str());
    }
  }
}

// Cut by spanning surfaces: the bodies come assembled (span_bodies.h); here
// each is checked to be a closed surface free of self-intersections, which
// says whether every spanning surface stays inside the part. Faired spans
// first; where one crosses the part's surface, all of them unfaired.
void split_spans(const TriangleMesh& part, const LeafMesh& painted, const MaterialTable& materials,
                 SplitState& state) {
  // The closed mesh of a body, or where it crosses itself.
  auto checked = [&](const TriangleMesh& plain, const std::string& what,
                     Mesh& mesh) -> std::optional<Vec3> {
    // Measured first on the plain triangles: a region lying flat and its
    // span may share whole triangles, which no halfedge mesh holds.
    double six = 0.0;
    for (const Tri& t : plain.triangles)
      six += plain.positions[t[0]].dot(plain.positions[t[1]].cross(plain.positions[t[2]]));
    if (six / 6.0 <= state.empty_volume) {
      throw InvalidInputError("the surface spanning the border of " + what +
                              " cuts nothing off (the region lies flat, its own spanning "
                              "surface); sweep it (--surface sweep) or use skin mode");
    }
    if (const auto bad = to_cgal(plain, mesh); bad || !CGAL::is_closed(mesh)) {
      throw TopologyError("the surfaces spanning the regions' borders do not close " + what +
                          (bad ? " (near " + text(plain.positions[plain.triangles[*bad][0]]) + ")"
                               : std::string()));
    }
    return self_intersection(mesh);
  };
  for (const bool fair : {true, false}) {
    const SpannedBodies spanned =
        split_by_spanning_surfaces(part, painted.materials, materials, fair);
    std::map<Material, Mesh> bodies;
    Mesh substrate;
    std::string what;
    std::optional<Vec3> crossing;
    for (const auto& [m, plain] : spanned.bodies) {
      what = "the " + materials.at(m).name + " region";
      crossing = checked(plain, what, bodies[m]);
      if (crossing) break;
    }
    if (!crossing) {
      what = "the substrate";
      crossing = checked(spanned.substrate, what, substrate);
    }
    if (!crossing) {
      state.bodies = std::move(bodies);
      state.remaining = std::move(substrate);
      return;
    }
    if (!fair) {
      throw TopologyError("the surface spanning the border of " + what +
                          " crosses the part's surface near " + text(*crossing) +
                          " (the border winds too far from one smooth surface, or the part is "
                          "thin there); sweep it (--surface sweep) or use skin mode");
    }
  }
}

BodyReport check_body(const MeshBody& body, const Mesh& mesh) {
  BodyReport report;
  report.name = body.name;
  report.material = body.material.name;
  report.material_id = body.material.id;
  const auto at = self_intersection(mesh);
  report.valid = !at.has_value() && mesh.number_of_faces() > 0;
  report.closed = CGAL::is_closed(mesh) && report.valid && PMP::does_bound_a_volume(mesh);
  report.volume = volume(mesh);
  if (!report.valid || !report.closed)
    throw TopologyError("body '" + body.name + "' came out of the Booleans " +
                        (at ? "self-intersecting near " + text(*at) : std::string("not closed")));
  return report;
}

// The volume two bodies share. Bodies that only touch may make the
// intersection degenerate; the union then measures it instead.
double shared_volume(const Mesh& x, const Mesh& y) {
  if (!CGAL::do_overlap(bbox(x), bbox(y))) return 0.0;
  Mesh a = x, b = y, out;
  try {
    if (PMP::corefine_and_compute_intersection(a, b, out)) return volume(out);
    Mesh c = x, d = y, joined;
    if (PMP::corefine_and_compute_union(c, d, joined))
      return volume(x) + volume(y) - volume(joined);
  } catch (const std::exception& e) {
    throw TopologyError(std::string("measuring the overlap of two bodies failed: ") + e.what());
  }
  throw TopologyError(
      "measuring the overlap of two bodies failed: neither their intersection nor union is "
      "manifold");
}

void check_inputs(const LeafMesh& painted, const SplitOptions& options) {
  const TriangleMesh& mesh = painted.mesh;
  if (mesh.triangles.empty()) throw InvalidInputError("the mesh has no triangles");
  if (painted.materials.size() != mesh.triangles.size())
    throw InvalidInputError("the leaf mesh has " + std::to_string(painted.materials.size()) +
                            " materials for " + std::to_string(mesh.triangles.size()) +
                            " triangles");
  for (const Vec3& p : mesh.positions)
    if (!p.allFinite())
      throw InvalidInputError("the mesh has a vertex that is not finite: " + text(p));
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    for (std::uint32_t v : mesh.triangles[i])
      if (v >= mesh.positions.size())
        throw InvalidInputError("triangle " + std::to_string(i) + " names vertex " +
                                std::to_string(v) + " of " + std::to_string(mesh.positions.size()));
    if (painted.materials[i] >= kMaterialCount)
      throw InvalidInputError("triangle " + std::to_string(i) + " has material " +
                              std::to_string(painted.materials[i]) + ", outside 0.." +
                              std::to_string(kMaterialCount - 1));
  }
  check_split_options(options, bounding_box(mesh), "split");
}

}  // namespace

MeshSplitResult split_mesh(const LeafMesh& painted, const std::vector<SmoothBoundary>& curves,
                           const MaterialTable& materials, const SplitOptions& options) {
  check_inputs(painted, options);
  const bool any_painted = std::any_of(painted.materials.begin(), painted.materials.end(),
                                       [](Material m) { return m != 0; });
  if (!any_painted) throw InvalidInputError("nothing is painted: there is no region to split off");
  const Material first = painted.materials[0];
  if (std::all_of(painted.materials.begin(), painted.materials.end(),
                  [&](Material m) { return m == first; }))
    throw InvalidInputError("the region painted '" + materials.at(first).name +
                            "' covers the whole part: nothing would be left of the substrate");
  const Box3 box = bounding_box(painted.mesh);
  const Mesh part = checked_part(painted.mesh);
  const TriangleMesh oriented = to_plain(part);
  SplitState state;
  state.remaining = part;
  const double input_volume = volume(part);
  state.empty_volume = kEmptyFraction * input_volume;
  if (options.mode == SplitMode::kSkin) {
    split_skins(oriented, painted, options.thickness, materials, state);
  } else if (options.surface == CutSurface::kSpan) {
    split_spans(oriented, painted, materials, state);
  } else {
    try {
      const std::vector<CutRegion> regions =
          plan_cut_regions(curves, painted, options.direction, materials);
      split_cuts(regions, curves, materials, oriented, painted.materials, state);
    } catch (const Error& sweep) {
      if (options.surface != CutSurface::kAuto) throw;
      // Auto: where no sweep cuts, the surfaces spanning the borders may.
      report_step(options, std::string("spanning each region's border instead (") +
                               sweep.what() + ")");
      state = SplitState{part, {}, state.empty_volume};
      try {
        split_spans(oriented, painted, materials, state);
      } catch (const Error& span) {
        throw InvalidInputError(std::string(sweep.what()) +
                                "; and spanning the borders instead failed too: " + span.what());
      }
    }
  }
  if (volume(state.remaining) <= state.empty_volume)
    throw TopologyError(
        "nothing is left of the substrate: the painted regions take the whole volume");

  // Rounded to doubles, as they are handed on.
  MeshSplitResult result;
  std::vector<Mesh> rounded;
  auto add_body = [&](const std::string& name, const MaterialInfo& material, const Mesh& exact) {
    Mesh mesh;
    if (const auto pinch = pinched_vertex(exact); pinch || to_cgal(to_plain(exact), mesh))
      throw TopologyError("body '" + name + "' came out of the Booleans pinched" +
                          (pinch ? " at " + text(*pinch) : std::string()) +
                          ": two of its parts touch at a point");
    if (self_intersection(mesh)) collapse_needles(mesh, kNeedleFraction * box.diagonal());
    result.bodies.push_back({name, material, to_plain(mesh)});
    rounded.push_back(std::move(mesh));
  };
  add_body("substrate", materials.at(0), state.remaining);
  const std::string suffix = options.mode == SplitMode::kSkin ? " skin" : " (cut)";
  for (const auto& [m, mesh] : state.bodies)
    add_body(materials.at(m).name + suffix, materials.at(m), mesh);
  SplitReport& report = result.report;
  report.input_volume = input_volume;
  double sum = 0.0;
  for (std::size_t i = 0; i < rounded.size(); ++i) {
    report.bodies.push_back(check_body(result.bodies[i], rounded[i]));
    sum += report.bodies.back().volume;
  }
  report.volume_sum_error = std::abs(sum - input_volume) / input_volume;
  for (std::size_t i = 0; i < rounded.size(); ++i)
    for (std::size_t j = i + 1; j < rounded.size(); ++j)
      report.overlap_volume += shared_volume(rounded[i], rounded[j]);
  return result;
}

}  // namespace shotpaint
