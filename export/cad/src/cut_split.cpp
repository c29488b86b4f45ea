#include "cut_split.h"

#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_MakeWire.hxx>
#include <BRepClass3d_SolidClassifier.hxx>
#include <BRepClass_FaceClassifier.hxx>
#include <BRepGProp.hxx>
#include <BRepGProp_Face.hxx>
#include <BRepPrimAPI_MakePrism.hxx>
#include <BRepTools.hxx>
#include <GProp_GProps.hxx>
#include <GeomAPI_Interpolate.hxx>
#include <TColgp_HArray1OfPnt.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_ListOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Wire.hxx>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <set>
#include <string>

#include "body_checks.h"
#include "curve_edges.h"
#include "occt_part.h"
#include "shotpaint/geometry/errors.h"
#include "span_surface.h"

namespace shotpaint {
namespace {

// A B-spline through every point of a smooth curve (hundreds) has as many
// knots, and so has its intersection with the part: OCCT's volume
// integration then loses 1e-3 of a body's volume. The curve is smooth, so a
// few dozen of its points carry it (the test measures how far the result
// strays from the rest).
constexpr std::size_t kMaxInterpolationPoints = 40;
std::vector<gp_Pnt> thin_out(const std::vector<gp_Pnt>& points) {
  if (points.size() <= kMaxInterpolationPoints) return points;
  std::vector<gp_Pnt> out;
  for (std::size_t k = 0; k < kMaxInterpolationPoints; ++k) {
    out.push_back(points[k * points.size() / kMaxInterpolationPoints]);
  }
  return out;
}

// The prism a closed boundary sweeps along d: the curve projected onto a
// plane across d (which leaves the sweep unchanged), filled, and extruded
// from one side of the part to the other. A closed solid, so the part is cut
// with ordinary Booleans.
TopoDS_Shape sweep_cutter(const std::vector<Vec3>& points, const Vec3& d, double diagonal,
                          const std::string& name) {
  Vec3 centre = Vec3::Zero();
  for (const Vec3& x : points) centre += x;
  centre /= double(points.size());
  std::vector<gp_Pnt> kept;
  for (const Vec3& x : points) {
    const Vec3 flat = x - (x - centre).dot(d) * d - diagonal * d;
    const gp_Pnt q(flat.x(), flat.y(), flat.z());
    if (kept.empty() || kept.back().Distance(q) > 1e-7 * diagonal) kept.push_back(q);
  }
  while (kept.size() > 1 && kept.front().Distance(kept.back()) <= 1e-7 * diagonal) kept.pop_back();
  if (kept.size() < 3) throw TopologyError("split: " + name + " is too short to sweep");
  kept = thin_out(kept);
  Handle(TColgp_HArray1OfPnt) array = new TColgp_HArray1OfPnt(1, static_cast<int>(kept.size()));
  for (std::size_t k = 0; k < kept.size(); ++k) array->SetValue(static_cast<int>(k) + 1, kept[k]);
  GeomAPI_Interpolate interpolate(array, /*periodic=*/true, 1e-9 * diagonal);
  interpolate.Perform();
  if (!interpolate.IsDone()) throw TopologyError("split: " + name + " cannot be interpolated");
  const TopoDS_Wire wire =
      BRepBuilderAPI_MakeWire(BRepBuilderAPI_MakeEdge(interpolate.Curve())).Wire();
  BRepBuilderAPI_MakeFace face(wire, /*OnlyPlane=*/true);
  if (!face.IsDone()) {
    throw TopologyError("split: " + name +
                        ", seen along the sweep, does not bound a flat region "
                        "(it crosses itself)");
  }
  const gp_Vec sweep(2.0 * diagonal * d.x(), 2.0 * diagonal * d.y(), 2.0 * diagonal * d.z());
  return BRepPrimAPI_MakePrism(face.Face(), sweep).Shape();
}

// Below this ratio of |sum of normals| to area, a region faces no one way.
constexpr double kLeastMeanNormal = 0.3;
// A sweep meeting the surface at the curve more obliquely than this (the
// cosine between sweep and normal, median over the curve) slides along it.
constexpr double kLeastSweepCosine = 0.25;

std::string direction_text(const Vec3& d) {
  char text[80];
  std::snprintf(text, sizeof text, "(%.3g, %.3g, %.3g)", d.x(), d.y(), d.z());
  return text;
}

// The cutting surface runs along d through the curve: where d lies nearly
// in the surface there (a band round a handle cut along its axis), it would
// slide along the part instead of cutting it.
void require_cut_across(const TriangleBvh& surface, const std::vector<Vec3>& points, const Vec3& d,
                        const std::string& name) {
  std::vector<double> cosines;
  for (const Vec3& x : points) {
    const SurfaceHit hit = surface.closest_point(x);
    if (!hit.found()) continue;
    const TriangleMesh& m = surface.mesh();
    const Tri& t = m.triangles[hit.triangle];
    const Vec3 n =
        (m.positions[t[1]] - m.positions[t[0]]).cross(m.positions[t[2]] - m.positions[t[0]]);
    if (n.norm() > 0.0) cosines.push_back(std::abs(n.normalized().dot(d)));
  }
  if (cosines.empty()) return;
  std::nth_element(cosines.begin(), cosines.begin() + cosines.size() / 2, cosines.end());
  const double median = cosines[cosines.size() / 2];
  if (median < kLeastSweepCosine) {
    throw InvalidInputError("split: along " + direction_text(d) + " the cut through " + name +
                            " would run along the part's surface, not through it; give a "
                            "--direction across the region, or --surface span, or use skin mode");
  }
}

// A span that does not cut through the part all round is left inside a
// piece as an internal face.
bool has_internal_face(const TopoDS_Shape& solid) {
  for (TopExp_Explorer e(solid, TopAbs_FACE); e.More(); e.Next()) {
    if (e.Current().Orientation() == TopAbs_INTERNAL) return true;
  }
  return false;
}

// An error's text without the "split: " every split message starts with.
std::string reason(const std::exception& e) {
  const std::string text = e.what();
  return text.rfind("split: ", 0) == 0 ? text.substr(7) : text;
}

// One region's cut: its border's loops, and the direction they are swept
// along (none: spanned).
struct RegionCut {
  Material material = 0;
  std::vector<std::vector<Vec3>> loops;
  std::vector<int> closed_curve;  // per loop, as region_loops gives it
  std::optional<Vec3> sweep;
};

// The direction region m's loops can be swept along to cut it off, or
// InvalidInputError saying why none can.
Vec3 sweep_direction(const RegionCut& r, const LeafMesh& painted, double area,
                     const TriangleBvh& on_mesh, const MaterialTable& materials,
                     const SplitOptions& o) {
  Vec3 d = o.direction;
  if (!(d.norm() > 0.0)) {
    // A region wrapping round the part (a band) has normals cancelling out:
    // its mean normal says nothing about where it faces.
    const Vec3 sum = painted_normal_sum(painted, r.material);
    if (!(sum.norm() > kLeastMeanNormal * 2.0 * area)) {
      throw InvalidInputError("split: the " + materials.at(r.material).name +
                              " region wraps round the part, so it faces no one way to sweep "
                              "along; give --direction, or --surface span, or use skin mode");
    }
    d = sum;
  }
  d.normalize();
  for (std::size_t k = 0; k < r.loops.size(); ++k) {
    require_cut_across(on_mesh, r.loops[k], d,
                       "the " + materials.at(r.material).name + " region's border" +
                           (r.loops.size() > 1 ? " (loop " + std::to_string(k) + ")" : ""));
  }
  return d;
}


// A point inside `solid`: a little way in from a point of one of its faces.
gp_Pnt inside_point(const TopoDS_Shape& solid, double diagonal) {
  for (const double depth : {1e-4, 1e-5, 1e-6, 1e-3}) {
    for (TopExp_Explorer e(solid, TopAbs_FACE); e.More(); e.Next()) {
      const TopoDS_Face& f = TopoDS::Face(e.Current());
      double u0 = 0.0, u1 = 0.0, v0 = 0.0, v1 = 0.0;
      BRepTools::UVBounds(f, u0, u1, v0, v1);
      const BRepGProp_Face surface(f);
      for (const double a : {0.5, 0.3, 0.7}) {
        for (const double b : {0.5, 0.3, 0.7}) {
          const gp_Pnt2d uv(u0 + a * (u1 - u0), v0 + b * (v1 - v0));
          if (BRepClass_FaceClassifier(f, uv, 1e-9).State() != TopAbs_IN) continue;
          gp_Pnt p;
          gp_Vec n;
          surface.Normal(uv.X(), uv.Y(), p, n);  // outward, the face's orientation heeded
          if (n.Magnitude() == 0.0) continue;
          const gp_Pnt q = p.Translated(-depth * diagonal * n.Normalized());
          BRepClass3d_SolidClassifier in(solid, q, 1e-9 * diagonal);
          if (in.State() == TopAbs_IN) return q;
        }
      }
    }
  }
  throw TopologyError("split: a piece of the cut has no inside to tell its material by");
}

Pieces bodies_of(std::map<Material, std::vector<TopoDS_Shape>>& by_material,
                 const std::vector<RegionCut>& regions, const MaterialTable& materials);

// Every region swept: one general fuse of the part with the prisms, a piece
// inside prisms of several regions going to the lowest material. (The
// spans' route, a split and a point classified in each piece, took 0.79 s
// on linkrods' cut against this one's 0.21 s.)
Pieces swept_pieces(const BrepPart& part,
                    const std::vector<std::pair<Material, TopoDS_Shape>>& prisms,
                    const std::vector<RegionCut>& regions, const MaterialTable& materials) {
  const double diagonal = part.bounds().diagonal();
  std::vector<TopoDS_Shape> tools;
  for (const auto& [m, prism] : prisms) tools.push_back(prism);
  std::map<Material, std::vector<TopoDS_Shape>> by_material;
  for (const FusedPiece& piece :
       fuse_pieces(part.impl().shape, tools, 1e-5 * diagonal, "cuts along the sweeps")) {
    Material owner = 0;
    for (std::size_t k : piece.tools) {
      if (owner == 0 || prisms[k].first < owner) owner = prisms[k].first;
    }
    by_material[owner].push_back(piece.solid);
  }
  return bodies_of(by_material, regions, materials);
}

// Splits the part by every region's prisms and spans, and gives each piece
// its material.
Pieces cut_regions(const BrepPart& part, const LeafMesh& painted,
                   const std::vector<RegionCut>& regions, const MaterialTable& materials,
                   const SplitOptions& o) {
  const double diagonal = part.bounds().diagonal();
  step(o, "making the cutting surfaces");
  TopTools_ListOfShape tools;
  std::vector<std::pair<Material, TopoDS_Shape>> prisms;
  std::set<int> spanned;  // closed curves spanned already
  for (const RegionCut& r : regions) {
    const std::string name = "the " + materials.at(r.material).name + " region's border";
    for (std::size_t k = 0; k < r.loops.size(); ++k) {
      const std::string loop = name + (r.loops.size() > 1 ? " (loop " + std::to_string(k) + ")" : "");
      if (r.sweep) {
        prisms.emplace_back(r.material, sweep_cutter(r.loops[k], *r.sweep, diagonal, loop));
        tools.Append(prisms.back().second);
        continue;
      }
      // A closed curve between two spanned regions is spanned once.
      const int c = r.closed_curve[k];
      if (c >= 0 && !spanned.insert(c).second) continue;
      tools.Append(span_face(r.loops[k], loop));
    }
  }
  step(o, "cutting the part");
  if (std::none_of(regions.begin(), regions.end(), [](const RegionCut& r) { return !r.sweep; })) {
    return swept_pieces(part, prisms, regions, materials);
  }
  const TopoDS_Shape cut =
      split_by(part.impl().shape, tools, 1e-7 * diagonal, "the Boolean that cuts the part");
  const std::vector<TopoDS_Shape> pieces = solids_with_volume(cut, part.volume());
  if (std::any_of(pieces.begin(), pieces.end(), has_internal_face)) {
    throw TopologyError("split: a surface spanning a region's border ends inside the part "
                        "instead of cutting through it all round (the border winds too far "
                        "from one smooth surface); sweep it (--surface sweep) or use skin mode");
  }

  step(o, "finding each piece's material");
  mesh_lightly(cut, diagonal);
  const TriangleBvh on_paint(painted.mesh);
  std::map<Material, std::vector<TopoDS_Shape>> by_material;
  for (const TopoDS_Shape& piece : pieces) {
    std::optional<Material> owner;
    if (!prisms.empty()) {
      const gp_Pnt q = inside_point(piece, diagonal);
      for (const auto& [m, prism] : prisms) {
        if (owner && *owner <= m) continue;
        if (BRepClass3d_SolidClassifier(prism, q, 1e-9 * diagonal).State() == TopAbs_IN) owner = m;
      }
    }
    if (!owner) {
      // Outside every prism: the material painted on most of its surface,
      // if that region was spanned.
      std::map<Material, double> votes;
      for (TopExp_Explorer e(piece, TopAbs_FACE); e.More(); e.Next()) {
        const TopoDS_Face& f = TopoDS::Face(e.Current());
        const Material m = material_of_face(f, painted, on_paint, 1e-2 * diagonal);
        if (m < kMaterialCount) votes[m] += area_of(f);  // spans lie on no material
      }
      Material best = 0;
      double most = 0.0;
      for (const auto& [m, v] : votes) {
        if (v > most) most = v, best = m;
      }
      const bool spanned_region = std::any_of(regions.begin(), regions.end(), [&](const RegionCut& r) {
        return r.material == best && !r.sweep;
      });
      owner = spanned_region ? best : Material{0};
    }
    by_material[*owner].push_back(piece);
  }
  return bodies_of(by_material, regions, materials);
}

Pieces bodies_of(std::map<Material, std::vector<TopoDS_Shape>>& by_material,
                 const std::vector<RegionCut>& regions, const MaterialTable& materials) {
  Pieces out;
  for (const RegionCut& r : regions) {
    const std::vector<TopoDS_Shape>& got = by_material[r.material];
    if (got.empty()) {
      const std::string name = materials.at(r.material).name;
      throw TopologyError(
          r.sweep ? "split: the sweep of the " + name + " region's border misses the part (or "
                    "only what another region's cut took: regions on opposite sides cut along "
                    "one line; use skin mode for them)"
                  : "split: the surface spanning the " + name + " region's border cuts nothing "
                    "off the part: the border lies flat on one face (it is its own span) or "
                    "folds over an edge (no one smooth surface crosses the part along it); "
                    "sweep it (--surface sweep) or use skin mode");
    }
    add_bodies(out, got, materials, r.material, materials.at(r.material).name + " (cut)");
  }
  put_substrate_first(out, compound_of(by_material[0]), materials, "outside the cuts");
  return out;
}

}  // namespace

Pieces cut_split(const BrepPart& part, const TessellatedPart& mesh, const LeafMesh& painted,
                 const std::vector<SmoothBoundary>& curves, const MaterialTable& materials,
                 const SplitOptions& o) {
  const double diagonal = part.bounds().diagonal();
  step(o, "finding each region's border");
  const TriangleBvh on_mesh(mesh.mesh);
  std::vector<std::vector<Vec3>> on_part;
  for (std::size_t i = 0; i < curves.size(); ++i) {
    on_part.push_back(curve_points_on_part(part, mesh, on_mesh, curves[i], i));
  }
  const std::array<double, kMaterialCount> areas = leaf_material_areas(painted);
  std::vector<RegionCut> regions;
  bool any_swept = false;
  for (Material m = 1; m < kMaterialCount; ++m) {
    if (!(areas[m] > 0.0)) continue;
    RegionCut r;
    r.material = m;
    r.loops = region_loops(curves, on_part, m, diagonal, &r.closed_curve);
    const std::string name = "the " + materials.at(m).name + " region";
    if (o.surface != CutSurface::kSpan) {
      try {
        r.sweep = sweep_direction(r, painted, areas[m], on_mesh, materials, o);
        step(o, name + ": swept along " + direction_text(*r.sweep));
        any_swept = true;
      } catch (const InvalidInputError& no_sweep) {
        if (o.surface == CutSurface::kSweep) throw;
        step(o, name + ": no sweep will do (" + reason(no_sweep) +
                    "): spanning each region's border instead");
      }
    }
    if (!r.sweep && o.surface == CutSurface::kSpan) step(o, name + ": spanning its border");
    regions.push_back(std::move(r));
  }
  if (o.surface != CutSurface::kAuto || !any_swept) {
    return cut_regions(part, painted, regions, materials, o);
  }
  try {
    return cut_regions(part, painted, regions, materials, o);
  } catch (const TopologyError& swept_failed) {
    step(o, "the sweep failed (" + reason(swept_failed) +
                "): spanning each region's border instead");
    for (RegionCut& r : regions) r.sweep.reset();
    try {
      return cut_regions(part, painted, regions, materials, o);
    } catch (const Error& e) {
      throw TopologyError(std::string(swept_failed.what()) +
                          "; and spanning the borders instead failed too: " + reason(e));
    }
  }
}

}  // namespace shotpaint
