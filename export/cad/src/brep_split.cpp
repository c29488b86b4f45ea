// The B-rep split. Skin mode imprints the boundary curves on the part's faces
// (General Fuse splitter), gives every face the material painted on it,
// thickens each painted patch inward (skin_tool.h) and takes it
// out of the part with Booleans, so skins and substrate share their faces
// exactly. Cut mode sweeps each closed boundary along a direction into a
// tube that splits the part.
#include "shotpaint/export/cad/brep_split.h"

#include <BRepAlgoAPI_BuilderAlgo.hxx>
#include <BRepAlgoAPI_Common.hxx>
#include <BRepAlgoAPI_Cut.hxx>
#include <BRepAlgoAPI_Splitter.hxx>
#include <BRepGProp.hxx>
#include <GProp_GProps.hxx>
#include <BRepBuilderAPI_Copy.hxx>
#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_MakeWire.hxx>
#include <BRepBuilderAPI_Sewing.hxx>
#include <BRepBuilderAPI_Transform.hxx>
#include <BRepMesh_IncrementalMesh.hxx>
#include <BRepOffsetAPI_MakeThickSolid.hxx>
#include <BRepPrimAPI_MakePrism.hxx>
#include <BRep_Builder.hxx>
#include <BRep_Tool.hxx>
#include <GeomAPI_Interpolate.hxx>
#include <Poly_Triangulation.hxx>
#include <Standard_Failure.hxx>
#include <TColgp_HArray1OfPnt.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_ListOfShape.hxx>
#include <TopTools_MapOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Compound.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Iterator.hxx>
#include <TopoDS_Wire.hxx>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <string>

#include "body_checks.h"
#include "curve_edges.h"
#include "skin_tool.h"
#include "span_surface.h"
#include "occt_part.h"
#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/paint/triangle_bvh.h"

namespace shotpaint {
namespace {

void step(const SplitOptions& o, const std::string& name) { report_step(o, name); }

void check_inputs(const BrepPart& part, const LeafMesh& painted, const SplitOptions& o) {
  require_valid_solids(part, "split: the part");
  check_split_options(o, part.bounds(), "split");
  if (painted.mesh.triangles.empty())
    throw InvalidInputError("split: the painting has no triangles");
  const std::array<double, kMaterialCount> area = leaf_material_areas(painted);
  double total = 0.0;
  for (double a : area) total += a;
  if (area[0] >= total) throw InvalidInputError("split: nothing is painted on the part");
  for (int m = 1; m < kMaterialCount; ++m) {
    if (area[static_cast<std::size_t>(m)] >= total) {
      throw InvalidInputError("split: material " + std::to_string(m) +
                              " covers the whole part, so no substrate is left");
    }
  }
}

// The material painted on a face: an area-weighted vote of its triangles'
// centres (a light mesh of the face) over the painted leaves.
Material material_of_face(const TopoDS_Face& face, const LeafMesh& painted, const TriangleBvh& bvh,
                          double near) {
  TopLoc_Location location;
  const Handle(Poly_Triangulation) tri = BRep_Tool::Triangulation(face, location);
  std::map<Material, double> votes;
  if (tri.IsNull()) return 0;
  const gp_Trsf to_world = location.Transformation();
  for (int t = 1; t <= tri->NbTriangles(); ++t) {
    int n[3];
    tri->Triangle(t).Get(n[0], n[1], n[2]);
    const gp_Pnt a = tri->Node(n[0]).Transformed(to_world),
                 b = tri->Node(n[1]).Transformed(to_world),
                 c = tri->Node(n[2]).Transformed(to_world);
    const Vec3 centre((a.X() + b.X() + c.X()) / 3, (a.Y() + b.Y() + c.Y()) / 3,
                      (a.Z() + b.Z() + c.Z()) / 3);
    const SurfaceHit hit = bvh.closest_point(centre);
    if (!hit.found() || hit.distance > near) continue;  // not on the part's surface
    const double area = 0.5 * gp_Vec(a, b).Crossed(gp_Vec(a, c)).Magnitude();
    votes[painted.materials[hit.triangle]] += area;
  }
  Material best = 0;
  double most = -1.0;
  for (const auto& [m, v] : votes) {
    if (v > most) most = v, best = m;
  }
  return most > 0.0 ? best : kMaterialCount;  // kMaterialCount: not on the surface
}

BrepBodyInfo info_for(const MaterialTable& materials, Material m, const std::string& name) {
  const MaterialInfo& mat = materials.at(m);
  return {name, Rgb{mat.rgb[0] / 255.0, mat.rgb[1] / 255.0, mat.rgb[2] / 255.0}, mat};
}

std::string numbered(const std::string& base, std::size_t k, std::size_t count) {
  return count > 1 ? base + " " + std::to_string(k + 1) : base;
}

void mesh_lightly(const TopoDS_Shape& shape, double diagonal) {
  BRepMesh_IncrementalMesh(shape, 2e-3 * diagonal, false, 0.5, false);
}

struct Pieces {
  std::vector<TopoDS_Shape> solids;
  std::vector<BrepBodyInfo> info;
  std::vector<SkinThickness> thickness;
};

// Appends a material's solids as bodies named "<base>" or "<base> k".
void add_bodies(Pieces& out, const std::vector<TopoDS_Shape>& solids,
                const MaterialTable& materials, Material m, const std::string& base) {
  for (std::size_t k = 0; k < solids.size(); ++k) {
    out.solids.push_back(solids[k]);
    out.info.push_back(info_for(materials, m, numbered(base, k, solids.size())));
  }
}

// The substrate's solids go first, as the report and the files list them.
void put_substrate_first(Pieces& out, const TopoDS_Shape& substrate, const MaterialTable& materials,
                         const std::string& what) {
  const std::vector<TopoDS_Shape> rest = solids_of(substrate);
  if (rest.empty()) throw TopologyError("split: no substrate is left " + what);
  Pieces first;
  add_bodies(first, rest, materials, 0, "substrate");
  out.solids.insert(out.solids.begin(), first.solids.begin(), first.solids.end());
  out.info.insert(out.info.begin(), first.info.begin(), first.info.end());
}

// The pieces' volumes by OCCT's quick rule are good to ~1e-3 (the checks
// integrate them properly): enough to see a piece missing.
constexpr double kRoughVolume = 1e-2;

// A piece of less than this share of the part's volume is empty.
constexpr double kEmptyShare = 1e-9;

// The solids of `shape` that hold some volume.
std::vector<TopoDS_Shape> solids_with_volume(const TopoDS_Shape& shape, double part_volume) {
  std::vector<TopoDS_Shape> out;
  for (const TopoDS_Shape& s : solids_of(shape)) {
    if (std::abs(volume_of(s)) > kEmptyShare * part_volume) out.push_back(s);
  }
  return out;
}

// The part's pieces after one general fuse with `tools` (a Common and a
// Cut per tool took several times as long), each with the indices of the
// tools it lies in: a piece that is also one of a tool's pieces is inside
// that tool.
struct FusedPiece {
  TopoDS_Shape solid;
  std::vector<std::size_t> tools;
};
std::vector<FusedPiece> fuse_pieces(const TopoDS_Shape& part,
                                    const std::vector<TopoDS_Shape>& tools, double fuzzy,
                                    const std::string& what) {
  BRepAlgoAPI_BuilderAlgo fuse;
  TopTools_ListOfShape arguments;
  arguments.Append(part);
  for (const TopoDS_Shape& t : tools) arguments.Append(t);
  fuse.SetArguments(arguments);
  fuse.SetRunParallel(false);
  if (fuzzy > 0.0) fuse.SetFuzzyValue(fuzzy);
  fuse.Build();
  if (fuse.HasErrors()) throw TopologyError("split: the Boolean that " + what + " failed");
  const auto images = [&](const TopoDS_Shape& argument) {
    std::vector<TopoDS_Shape> out;
    const TopTools_ListOfShape& modified = fuse.Modified(argument);
    if (modified.IsEmpty()) {
      if (!fuse.IsDeleted(argument)) out = solids_of(argument);
      return out;
    }
    // The history can list a solid more than once (on its own and inside a
    // compound): each counts once, or a skin would be two bodies.
    TopTools_MapOfShape seen;
    for (const TopoDS_Shape& piece : modified) {
      for (const TopoDS_Shape& solid : solids_of(piece)) {
        if (seen.Add(solid)) out.push_back(solid);
      }
    }
    return out;
  };
  std::vector<std::vector<TopoDS_Shape>> tool_pieces;
  for (const TopoDS_Shape& t : tools) tool_pieces.push_back(images(t));
  // Coincident faces can leave a solid that bounds nothing: it is no body.
  const double nothing = kEmptyShare * volume_of(part);
  std::vector<FusedPiece> out;
  for (const TopoDS_Shape& piece : images(part)) {
    if (std::abs(volume_of(piece)) <= nothing) continue;
    FusedPiece f{piece, {}};
    for (std::size_t k = 0; k < tools.size(); ++k) {
      for (const TopoDS_Shape& t : tool_pieces[k]) {
        if (t.IsSame(piece)) f.tools.push_back(k);
      }
    }
    out.push_back(std::move(f));
  }
  return out;
}

TopoDS_Compound compound_of(const std::vector<TopoDS_Shape>& shapes) {
  TopoDS_Compound c;
  BRep_Builder builder;
  builder.MakeCompound(c);
  for (const TopoDS_Shape& s : shapes) builder.Add(c, s);
  return c;
}

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", v);
  return text;
}

// How far the bodies' volumes may sum from the part's (relative), and how
// much they may share.
constexpr double kSumTolerance = 1e-6;

// The part with its faces split along the boundary curves, and each painted
// material's faces.
struct Imprinted {
  DividedPart divided;  // the part with its closed faces cut in two
  TopoDS_Shape split;   // the same, its faces split along the curves
  std::map<Material, std::vector<TopoDS_Face>> patches;
  const TopoDS_Shape& whole() const { return divided.part.impl().shape; }
};

Imprinted imprint(const BrepPart& part, const TessellatedPart& mesh, const LeafMesh& painted,
                  const std::vector<SmoothBoundary>& curves, const SplitOptions& o) {
  const double diagonal = part.bounds().diagonal();
  step(o, "putting the boundary curves on the faces");
  const TriangleBvh on_mesh(mesh.mesh);
  // Closed faces cut in two first: a curve round a handle then crosses
  // ordinary edges, which imprinting and the Booleans handle far better
  // than a loop across one face's seam.
  Imprinted out{divide_closed_faces(part), {}, {}};
  const TopoDS_Shape& whole = out.whole();
  BRepAlgoAPI_Splitter splitter;
  TopTools_ListOfShape arguments, curve_edges;
  arguments.Append(whole);
  for (std::size_t i = 0; i < curves.size(); ++i) {
    for (const TopoDS_Edge& e :
         curve_on_part(part, mesh, on_mesh, curves[i], i, &out.divided).edges) {
      curve_edges.Append(e);
    }
  }
  step(o, "splitting the faces along the curves");
  out.split = whole;  // boundaries all on the part's own edges: nothing to imprint
  if (!curve_edges.IsEmpty()) {
    splitter.SetArguments(arguments);
    splitter.SetTools(curve_edges);
    splitter.SetFuzzyValue(1e-6 * diagonal);
    splitter.Build();
    if (splitter.HasErrors()) {
      throw TopologyError("split: imprinting the curves on the faces failed");
    }
    out.split = splitter.Shape();
  }

  step(o, "finding each face's material");
  const TriangleBvh on_paint(painted.mesh);
  mesh_lightly(out.split, diagonal);
  for (TopExp_Explorer e(out.split, TopAbs_FACE); e.More(); e.Next()) {
    const TopoDS_Face& f = TopoDS::Face(e.Current());
    const Material m = material_of_face(f, painted, on_paint, 1e-2 * diagonal);
    if (m != 0 && m < kMaterialCount) out.patches[m].push_back(f);
  }
  if (out.patches.empty()) throw TopologyError("split: no face of the part came out painted");
  return out;
}

double area_of(const TopoDS_Shape& shape) {
  GProp_GProps props;
  BRepGProp::SurfaceProperties(shape, props);
  return props.Mass();
}

TopoDS_Shape sewn(const std::vector<TopoDS_Face>& faces, double diagonal) {
  BRepBuilderAPI_Sewing sewing(1e-6 * diagonal);
  for (const TopoDS_Face& f : faces) sewing.Add(f);
  sewing.Perform();
  return sewing.SewedShape();
}

// What the tools take out of the imprinted part: one list of solids per
// tool, and the rest. `what` names the tools in messages ("skins", "caps").
// A piece inside several tools is an error unless `first_takes_shared`,
// when it goes to the first of them (as if the tools cut in turn).
struct TakenOut {
  std::vector<std::vector<TopoDS_Shape>> taken;
  std::vector<TopoDS_Shape> rest;
};
TakenOut take_out(const BrepPart& part, const Imprinted& imprinted,
                  const std::vector<TopoDS_Shape>& tools_of, const std::vector<Material>& order,
                  const MaterialTable& materials, const std::string& what,
                  bool first_takes_shared) {
  // Tries, in turn:
  //   0. one fuse against the part with its closed faces divided, not yet
  //      imprinted (a third of the time of a fuse against the imprinted
  //      faces);
  //   1. one fuse against a copy of the imprinted part;
  //   2. a Common and a Cut per material against another copy (slowest).
  // A try whose pieces miss a body, or whose rough volumes do not add up to
  // the part, gives way to the next. A fuse may widen the tolerances of its
  // arguments' edges in place, and the part and the tools share edges with
  // the imprinted faces, so tries 1 and 2 work on copies, taken in one piece
  // so that what they share stays shared. (OCCT's non-destructive mode lost
  // the skins of a band round the handle; fusing copies of the undivided
  // part made try 0 as slow as try 1.)
  std::vector<TopoDS_Shape> spare_pieces = {imprinted.split};
  spare_pieces.insert(spare_pieces.end(), tools_of.begin(), tools_of.end());
  const TopoDS_Compound originals = compound_of(spare_pieces);
  const double part_volume = part.volume();
  TakenOut out;
  for (int attempt = 0; attempt < 3; ++attempt) {
    out.rest.clear();
    out.taken.assign(order.size(), {});
    TopoDS_Shape against = imprinted.whole();
    std::vector<TopoDS_Shape> tools = tools_of;
    if (attempt > 0) {
      tools.clear();
      const TopoDS_Shape copy = BRepBuilderAPI_Copy(originals).Shape();
      bool first = true;  // the copy of the imprinted part, then the tools
      for (TopoDS_Iterator it(copy); it.More(); it.Next(), first = false) {
        if (first) {
          against = it.Value();
        } else {
          tools.push_back(it.Value());
        }
      }
    }
    if (attempt < 2) {
      for (const FusedPiece& piece : fuse_pieces(against, tools, 0.0, "cuts out the " + what)) {
        if (piece.tools.size() > 1 && !first_takes_shared) {
          throw TopologyError("split: the " + materials.at(order[piece.tools[0]]).name + " and " +
                              materials.at(order[piece.tools[1]]).name + " " + what +
                              " overlap "
                              "(thinner skins, or regions further apart, would keep them apart)");
        }
        (piece.tools.empty() ? out.rest : out.taken[piece.tools[0]]).push_back(piece.solid);
      }
    } else {
      TopoDS_Shape rest = against;
      for (std::size_t k = 0; k < tools.size(); ++k) {
        BRepAlgoAPI_Common common(first_takes_shared ? rest : against, tools[k]);
        BRepAlgoAPI_Cut cut(rest, tools[k]);
        if (common.HasErrors() || cut.HasErrors()) {
          throw TopologyError("split: the Boolean for the " + materials.at(order[k]).name + " " +
                              what + " failed");
        }
        out.taken[k] = solids_with_volume(common.Shape(), part_volume);
        rest = cut.Shape();
      }
      out.rest = solids_with_volume(rest, part_volume);
    }
    double sum = 0.0;
    for (const TopoDS_Shape& x : out.rest) sum += volume_of(x);
    for (const auto& list : out.taken) {
      for (const TopoDS_Shape& x : list) sum += volume_of(x);
    }
    const bool complete =
        !out.rest.empty() &&
        std::none_of(out.taken.begin(), out.taken.end(), [](const auto& k) { return k.empty(); });
    if (complete && std::abs(sum - part_volume) <= kRoughVolume * part_volume) break;
  }
  return out;
}

Pieces skin_split(const BrepPart& part, const TessellatedPart& mesh, const LeafMesh& painted,
                  const std::vector<SmoothBoundary>& curves, const MaterialTable& materials,
                  const SplitOptions& o) {
  const double diagonal = part.bounds().diagonal();
  Imprinted imprinted = imprint(part, mesh, painted, curves, o);
  std::vector<Material> order;
  std::vector<TopoDS_Shape> tools_of;
  for (const auto& [m, faces] : imprinted.patches) {
    step(o, "thickening the " + materials.at(m).name + " skin");
    const std::optional<TopoDS_Shape> tool = skin_tool(sewn(faces, diagonal), o.thickness, diagonal);
    if (!tool) {
      throw TopologyError("split: the " + materials.at(m).name + " region cannot be thickened by " +
                          number(o.thickness) +
                          " (the part is too curved or too thin under it there); a thinner skin, "
                          "or a region that stays off sharp edges, can be");
    }
    order.push_back(m);
    tools_of.push_back(*tool);
  }

  step(o, "cutting the skins out of the part");
  const TakenOut cut = take_out(part, imprinted, tools_of, order, materials, "skins", false);
  Pieces out;
  for (std::size_t k = 0; k < order.size(); ++k) {
    const Material m = order[k];
    if (cut.taken[k].empty()) {
      throw TopologyError("split: the " + materials.at(m).name + " skin came out empty");
    }
    step(o, "measuring the " + materials.at(m).name + " skin's thickness");
    const TopoDS_Compound skin = compound_of(cut.taken[k]);
    const std::vector<TopoDS_Shape> patch(imprinted.patches[m].begin(),
                                          imprinted.patches[m].end());
    const ThicknessSamples t = skin_thickness(skin, patch, o.thickness);
    out.thickness.push_back({materials.at(m).name, t.values.size(), t.min, t.median, t.max});
    add_bodies(out, cut.taken[k], materials, m, materials.at(m).name + " skin");
  }
  put_substrate_first(out, compound_of(cut.rest), materials, "after the skins");
  return out;
}

// A span that does not cut through the part all round is left inside a
// piece as an internal face.
bool has_internal_face(const TopoDS_Shape& solid) {
  for (TopExp_Explorer e(solid, TopAbs_FACE); e.More(); e.Next()) {
    if (e.Current().Orientation() == TopAbs_INTERNAL) return true;
  }
  return false;
}

// Cut mode with spanning surfaces: a surface across every loop of the
// regions' borders (span_surface.h), reaching past the loop all round; the
// part split by all of them at once, and each piece given the material
// painted on most of its share of the part's surface. A cap painted on an
// end is cut off where the surface across its border crosses the part, a
// band's slice between its two loops.
Pieces span_split(const BrepPart& part, const TessellatedPart& mesh, const LeafMesh& painted,
                  const std::vector<SmoothBoundary>& curves, const MaterialTable& materials,
                  const SplitOptions& o) {
  const double diagonal = part.bounds().diagonal();
  step(o, "spanning each region's border");
  const TriangleBvh on_mesh(mesh.mesh);
  std::vector<std::vector<Vec3>> on_part;
  for (std::size_t i = 0; i < curves.size(); ++i) {
    on_part.push_back(curve_points_on_part(part, mesh, on_mesh, curves[i], i));
  }
  const std::vector<std::vector<Vec3>> loops = border_loops(curves, on_part, diagonal);
  TopTools_ListOfShape arguments, spans;
  arguments.Append(part.impl().shape);
  for (std::size_t k = 0; k < loops.size(); ++k) {
    spans.Append(span_face(loops[k], diagonal, "border loop " + std::to_string(k)));
  }
  step(o, "cutting the part along the spanning surfaces");
  BRepAlgoAPI_Splitter splitter;
  splitter.SetArguments(arguments);
  splitter.SetTools(spans);
  splitter.SetRunParallel(false);
  splitter.Build();
  if (splitter.HasErrors()) {
    throw TopologyError("split: the Boolean that cuts along the spanning surfaces failed");
  }
  step(o, "finding each piece's material");
  const std::vector<TopoDS_Shape> pieces = solids_with_volume(splitter.Shape(), part.volume());
  if (std::any_of(pieces.begin(), pieces.end(), has_internal_face)) {
    throw TopologyError("split: a surface spanning a region's border ends inside the part "
                        "instead of cutting through it all round (the border winds too far "
                        "from one smooth surface); sweep it (--surface sweep) or use skin mode");
  }
  mesh_lightly(splitter.Shape(), diagonal);
  const TriangleBvh on_paint(painted.mesh);
  std::map<Material, std::vector<TopoDS_Shape>> by_material;
  for (const TopoDS_Shape& piece : pieces) {
    std::map<Material, double> votes;
    for (TopExp_Explorer e(piece, TopAbs_FACE); e.More(); e.Next()) {
      const TopoDS_Face& f = TopoDS::Face(e.Current());
      const Material m = material_of_face(f, painted, on_paint, 1e-2 * diagonal);
      if (m < kMaterialCount) votes[m] += area_of(f);  // the spans are on no material
    }
    Material best = 0;
    double most = 0.0;
    for (const auto& [m, v] : votes) {
      if (v > most) most = v, best = m;
    }
    by_material[best].push_back(piece);
  }
  Pieces out;
  const std::array<double, kMaterialCount> painted_area = leaf_material_areas(painted);
  for (Material m = 1; m < kMaterialCount; ++m) {
    if (!(painted_area[m] > 0.0)) continue;
    if (by_material[m].empty()) {
      throw TopologyError("split: the surface spanning the " + materials.at(m).name +
                          " region's border cuts nothing off the part: the border lies flat on "
                          "one face (it is its own span) or folds over an edge (no one smooth "
                          "surface crosses the part along it); sweep it (--surface sweep) or "
                          "use skin mode");
    }
    add_bodies(out, by_material[m], materials, m, materials.at(m).name + " (cut)");
  }
  put_substrate_first(out, compound_of(by_material[0]), materials, "outside the cuts");
  return out;
}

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
    char text[64];
    std::snprintf(text, sizeof text, "(%.3g, %.3g, %.3g)", d.x(), d.y(), d.z());
    throw InvalidInputError("split: along " + std::string(text) + " the cut through " + name +
                            " would run along the part's surface, not through it; give a "
                            "--direction across the region, or --surface span, or use skin mode");
  }
}

// One closed boundary's sweep: its region, its points on the part and the
// direction it is swept along.
struct Sweep {
  Material material;
  std::vector<Vec3> points;
  Vec3 direction;
  std::string name;
};

// Every boundary's sweep, before any is built. Throws InvalidInputError
// where a sweep cannot cut the region off: an open boundary, a region
// facing no one way, a sweep sliding along the surface.
std::vector<Sweep> plan_sweeps(const BrepPart& part, const TessellatedPart& mesh,
                               const TriangleBvh& on_mesh, const LeafMesh& painted,
                               const std::vector<SmoothBoundary>& curves,
                               const MaterialTable& materials, const SplitOptions& o) {
  const std::array<double, kMaterialCount> areas = leaf_material_areas(painted);
  std::vector<Sweep> out;
  for (std::size_t i = 0; i < curves.size(); ++i) {
    const SmoothBoundary& c = curves[i];
    const std::string name = "curve " + std::to_string(i);
    if (!c.traced.closed) {
      throw InvalidInputError("split: a sweep needs closed boundaries; " + name +
                              " ends where three materials meet (--surface span cuts along it)");
    }
    Vec3 d = o.direction;
    if (!(d.norm() > 0.0)) {
      // A region wrapping round the part (a band) has normals cancelling out:
      // its mean normal says nothing about where it faces.
      const Vec3 sum = painted_normal_sum(painted, c.traced.left);
      const double area = 2.0 * areas[c.traced.left];
      if (!(sum.norm() > kLeastMeanNormal * area)) {
        throw InvalidInputError("split: the " + materials.at(c.traced.left).name +
                                " region wraps round the part, so it faces no one way to sweep "
                                "along; give --direction, or --surface span, or use skin mode");
      }
      d = sum;
    }
    d.normalize();
    std::vector<Vec3> points = curve_points_on_part(part, mesh, on_mesh, c, i);
    require_cut_across(on_mesh, points, d, name);
    out.push_back({c.traced.left, std::move(points), d, name});
  }
  return out;
}

Pieces sweep_split(const BrepPart& part, const std::vector<Sweep>& sweeps,
                   const MaterialTable& materials, const SplitOptions& o) {
  const double diagonal = part.bounds().diagonal();
  step(o, "sweeping the cutting surfaces");
  std::map<Material, std::vector<TopoDS_Shape>> cutters;
  for (const Sweep& s : sweeps) {
    cutters[s.material].push_back(sweep_cutter(s.points, s.direction, diagonal, s.name));
  }
  // All cutters in one general fuse; a piece inside several goes to the
  // lowest material, as if the materials were cut out in turn.
  step(o, "cutting the part along the sweeps");
  std::vector<TopoDS_Shape> tools;
  std::vector<Material> material_of;
  for (const auto& [m, list] : cutters) {
    for (const TopoDS_Shape& cutter : list) tools.push_back(cutter), material_of.push_back(m);
  }
  std::map<Material, std::vector<TopoDS_Shape>> inside;
  std::vector<TopoDS_Shape> rest;
  for (const FusedPiece& piece :
       fuse_pieces(part.impl().shape, tools, 1e-5 * diagonal, "cuts along the boundaries")) {
    if (piece.tools.empty()) {
      rest.push_back(piece.solid);
    } else {
      inside[material_of[piece.tools.front()]].push_back(piece.solid);
    }
  }
  Pieces out;
  for (const auto& [m, list] : cutters) {
    if (inside[m].empty()) {
      throw TopologyError(
          "split: the sweep of the " + materials.at(m).name + " boundary misses the part" +
          (out.solids.empty() ? std::string()
                              : " (or only what earlier cuts took already: regions on opposite "
                                "sides cut along one line; use skin mode for them)"));
    }
    add_bodies(out, inside[m], materials, m, materials.at(m).name + " (cut)");
  }
  const TopoDS_Compound substrate = compound_of(rest);
  put_substrate_first(out, substrate, materials, "outside the cuts");
  return out;
}

// An error's text without the "split: " every split message starts with.
std::string reason(const std::exception& e) {
  const std::string text = e.what();
  return text.rfind("split: ", 0) == 0 ? text.substr(7) : text;
}

// Cut mode: the sweep or the span as asked; automatically, the sweep where
// it can cut every region off (it keeps the region's side walls straight
// along one direction, as a mold opens) and the span where it cannot.
Pieces cut_split(const BrepPart& part, const TessellatedPart& mesh, const LeafMesh& painted,
                 const std::vector<SmoothBoundary>& curves, const MaterialTable& materials,
                 const SplitOptions& o) {
  if (o.surface == CutSurface::kSpan) return span_split(part, mesh, painted, curves, materials, o);
  const TriangleBvh on_mesh(mesh.mesh);
  if (o.surface == CutSurface::kSweep) {
    return sweep_split(part, plan_sweeps(part, mesh, on_mesh, painted, curves, materials, o),
                       materials, o);
  }
  std::vector<Sweep> sweeps;
  try {
    sweeps = plan_sweeps(part, mesh, on_mesh, painted, curves, materials, o);
  } catch (const InvalidInputError& no_sweep) {
    step(o, "no sweep will do (" + reason(no_sweep) + "): spanning each region's border instead");
    try {
      return span_split(part, mesh, painted, curves, materials, o);
    } catch (const TopologyError& e) {
      throw TopologyError(std::string(no_sweep.what()) +
                          "; and spanning the borders instead failed: " + reason(e));
    }
  }
  try {
    return sweep_split(part, sweeps, materials, o);
  } catch (const TopologyError& sweep_failed) {
    step(o, "the sweep failed (" + reason(sweep_failed) +
                "): spanning each region's border instead");
    try {
      return span_split(part, mesh, painted, curves, materials, o);
    } catch (const Error& e) {
      throw TopologyError(std::string(sweep_failed.what()) +
                          "; and spanning the borders instead failed too: " + reason(e));
    }
  }
}

}  // namespace

BrepSplitResult split_part(const BrepPart& part, const TessellatedPart& mesh,
                           const LeafMesh& painted, const std::vector<SmoothBoundary>& curves,
                           const MaterialTable& materials, const SplitOptions& options) {
  step(options, "checking the part and the painting");
  check_inputs(part, painted, options);
  if (curves.empty()) throw InvalidInputError("split: the painting has no boundary curves");
  try {
    Pieces pieces = options.mode == SplitMode::kSkin
                        ? skin_split(part, mesh, painted, curves, materials, options)
                        : cut_split(part, mesh, painted, curves, materials, options);
    step(options, "checking the bodies");
    BrepSplitResult result{
        make_bodies(pieces.solids, std::move(pieces.info)), {}, std::move(pieces.thickness)};
    result.report = check_bodies(result.bodies, part.impl().shape);
    for (const BodyReport& b : result.report.bodies) {
      if (!b.valid || !b.closed) {
        throw TopologyError("split: the body " + b.name + " came out " +
                            (b.valid ? "open" : "invalid") + " (BRepCheck_Analyzer)");
      }
    }
    // Bodies that do not add up to the part, or overlap, are no split.
    const SplitReport& r = result.report;
    if (r.volume_sum_error > kSumTolerance) {
      throw TopologyError("split: the bodies' volumes add up to the part's only within " +
                          number(r.volume_sum_error) + " (the checks ask for " +
                          number(kSumTolerance) + ")");
    }
    if (r.overlap_volume > kSumTolerance * r.input_volume) {
      throw TopologyError("split: the bodies overlap by " + number(r.overlap_volume) +
                          " (the checks ask for none)");
    }
    return result;
  } catch (const Standard_Failure& e) {
    throw TopologyError(std::string("split: OpenCASCADE failed: ") + e.GetMessageString());
  }
}

}  // namespace shotpaint
