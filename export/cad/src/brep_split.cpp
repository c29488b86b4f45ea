// The B-rep split. Skin mode imprints the boundary curves on the part's faces
// (General Fuse splitter), gives every face the material painted on it,
// thickens each painted patch inward (skin_tool.h) and takes it out of the
// part with Booleans, so skins and substrate share their faces exactly. Cut
// mode (cut_split.h) cuts each region off along its border with swept or
// spanning surfaces.
#include "shotpaint/export/cad/brep_split.h"

#include <BRepAlgoAPI_Common.hxx>
#include <BRepAlgoAPI_Cut.hxx>
#include <BRepBuilderAPI_Copy.hxx>
#include <BRepBuilderAPI_Sewing.hxx>
#include <Standard_Failure.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_ListOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Compound.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Iterator.hxx>
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <optional>
#include <string>

#include "body_checks.h"
#include "curve_edges.h"
#include "cut_split.h"
#include "measurable_faces.h"
#include "occt_part.h"
#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/paint/triangle_bvh.h"
#include "skin_tool.h"
#include "split_pieces.h"

namespace shotpaint {
namespace {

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
  TopTools_ListOfShape curve_edges;
  for (std::size_t i = 0; i < curves.size(); ++i) {
    for (const TopoDS_Edge& e :
         curve_on_part(part, mesh, on_mesh, curves[i], i, &out.divided).edges) {
      curve_edges.Append(e);
    }
  }
  step(o, "splitting the faces along the curves");
  out.split = whole;  // boundaries all on the part's own edges: nothing to imprint
  if (!curve_edges.IsEmpty()) {
    out.split = split_by(whole, curve_edges, 1e-6 * diagonal, "imprinting the curves on the faces");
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
      std::vector<FusedPiece> pieces;
      try {
        pieces = fuse_pieces(against, tools, 0.0, "cuts out the " + what);
      } catch (const TopologyError& e) {
        // Failed: the next try. Stopped for taking too long: the same fuse
        // on a copy would too, so straight to the Booleans per material.
        if (std::string(e.what()).find("took longer") != std::string::npos) attempt = 1;
        continue;
      }
      for (const FusedPiece& piece : pieces) {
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
        Handle(Deadline) deadline = new Deadline();
        BRepAlgoAPI_Common common(first_takes_shared ? rest : against, tools[k], deadline->Start());
        BRepAlgoAPI_Cut cut(rest, tools[k], deadline->Start());
        if (deadline->passed()) {
          throw TopologyError("split: the Boolean for the " + materials.at(order[k]).name + " " +
                              what + " took longer than " + number(kBooleanSeconds) +
                              " s and was stopped");
        }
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

// A skin this share of the tightest convex radius under it, or thicker, is
// said to fold there when no skin tool is sound.
constexpr double kFoldingShare = 0.9;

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
      const std::vector<TopoDS_Shape> patch(faces.begin(), faces.end());
      if (const auto curve = tightest_convex_curve(patch);
          curve && o.thickness > kFoldingShare * curve->radius) {
        throw InvalidInputError(
            "split: the " + materials.at(m).name + " region cannot be thickened by " +
            number(o.thickness) + ": under it, near (" + number(curve->where.X()) + ", " +
            number(curve->where.Y()) + ", " + number(curve->where.Z()) +
            "), the part curves with a radius of " + number(curve->radius) +
            " (a fillet or a rounded edge), and a skin that thick folds there; a skin thinner "
            "than " + number(curve->radius) + ", or a region that stays off that curve, can be");
      }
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
    // Checked as cut, where most faces are still the part's own and are
    // integrated once; the bodies handed out have the same geometry with
    // faces cut where FreeCAD's volume needs it (with_measurable_faces
    // checks each again: valid, closed, and its volume as before).
    BrepSplitResult result{make_bodies(pieces.solids, pieces.info), {}, pieces.thickness};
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
    step(options, "cutting faces for FreeCAD's volumes");
    for (std::size_t i = 0; i < pieces.solids.size(); ++i) {
      pieces.solids[i] = with_measurable_faces(pieces.solids[i], r.bodies[i].volume);
    }
    result.bodies = make_bodies(pieces.solids, std::move(pieces.info));
    return result;
  } catch (const Standard_Failure& e) {
    throw TopologyError(std::string("split: OpenCASCADE failed: ") + e.GetMessageString());
  } catch (const TopologyError& e) {
    // Every message of the split starts alike, also those of the steps it
    // shares with others (putting curves on faces).
    const std::string text = e.what();
    if (text.rfind("split: ", 0) == 0) throw;
    throw TopologyError("split: " + text);
  }
}

}  // namespace shotpaint
