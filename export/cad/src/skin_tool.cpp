// The skin tool: tried in turn, the first sound one is taken.
//   1. The simple offset of the whole patch (fast, and right where the patch
//      is smooth across its faces: a fillet running into a plane).
//   2. The offset with its faces extended to their intersections (right
//      across a crease where the simple offset's faces part or cross).
//   3. One simple slab per face, fused. Across a convex crease (the rim of a
//      flat bottom) the slabs overlap and the fuse keeps one skin; across a
//      concave one they leave a notch of at most the thickness along it.
//   4. For a patch that is nearly flat (every normal within 25 degrees of
//      the mean), the patch swept straight inward along its mean normal by
//      the thickness: the skin is then t thick along that normal, at least
//      cos 25 = 0.91 t along the surface's own (the thickness check
//      reports it). The offsets fail on a crescent whose border meets a rim
//      at a tangent (the screw's head: tolerance 5 at t = 0.4); a sweep
//      has no offset corners to meet there.
// Sound means a valid solid whose volume is near the patch's area times the
// thickness and whose tolerances stay far below the thickness. The simple
// offset across a crease gives a solid BRepCheck passes but whose vertices
// it widened to more than the thickness (0.69 mm at t = 0.5 on a bottle's
// rim); it crosses itself and the Booleans then lose the skin.

#include "skin_tool.h"

#include <BRepAdaptor_Surface.hxx>
#include <BRepAlgoAPI_Fuse.hxx>
#include <BRepLProp_SLProps.hxx>
#include <BRepTools.hxx>
#include <BRepCheck_Analyzer.hxx>
#include <BRepGProp.hxx>
#include <BRepOffsetAPI_MakeThickSolid.hxx>
#include <BRepOffset_MakeOffset.hxx>
#include <BRepPrimAPI_MakePrism.hxx>
#include <BRep_Tool.hxx>
#include <GProp_GProps.hxx>
#include <ShapeAnalysis_ShapeTolerance.hxx>
#include <ShapeFix_Shape.hxx>
#include <ShapeFix_ShapeTolerance.hxx>
#include <Standard_Failure.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopTools_ListOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Face.hxx>
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "body_checks.h"
#include "split_pieces.h"

namespace shotpaint {
namespace {

// A tool's widest tolerance may be this share of the thickness.
constexpr double kToleranceShare = 0.05;

bool sound(const TopoDS_Shape& tool, double patch_area, double thickness) {
  if (tool.IsNull() || !BRepCheck_Analyzer(tool).IsValid()) return false;
  if (ShapeAnalysis_ShapeTolerance().Tolerance(tool, 1) > kToleranceShare * thickness) return false;
  const double v = volume_of(tool), flat = patch_area * thickness;
  return v > 0.3 * flat && v < 3.0 * flat;
}

// The tolerances of a shape's vertices and edges, to put back after an
// offset that failed: the offsets widen them in place, on the part's own
// sub-shapes, and the Booleans that follow would meet the widened ones.
class Tolerances {
 public:
  explicit Tolerances(const TopoDS_Shape& shape) {
    for (const TopAbs_ShapeEnum kind : {TopAbs_VERTEX, TopAbs_EDGE, TopAbs_FACE}) {
      TopTools_IndexedMapOfShape map;
      TopExp::MapShapes(shape, kind, map);
      for (int i = 1; i <= map.Extent(); ++i) saved_.emplace_back(map(i), tolerance(map(i)));
    }
  }
  void restore() const {
    ShapeFix_ShapeTolerance fix;
    for (const auto& [s, t] : saved_) fix.SetTolerance(s, t, s.ShapeType());
  }

 private:
  static double tolerance(const TopoDS_Shape& s) {
    switch (s.ShapeType()) {
      case TopAbs_VERTEX:
        return BRep_Tool::Tolerance(TopoDS::Vertex(s));
      case TopAbs_EDGE:
        return BRep_Tool::Tolerance(TopoDS::Edge(s));
      default:
        return BRep_Tool::Tolerance(TopoDS::Face(s));
    }
  }
  std::vector<std::pair<TopoDS_Shape, double>> saved_;
};

TopoDS_Shape simple_offset(const TopoDS_Shape& patch, double thickness) {
  BRepOffsetAPI_MakeThickSolid simple;
  simple.MakeThickSolidBySimple(patch, -thickness);
  simple.Build();
  return simple.IsDone() ? simple.Shape() : TopoDS_Shape();
}

TopoDS_Shape joined_offset(const TopoDS_Shape& patch, double thickness, double diagonal) {
  BRepOffset_MakeOffset joined(patch, -thickness, 1e-7 * diagonal, BRepOffset_Skin,
                               /*Intersection=*/Standard_False, /*SelfInter=*/Standard_False,
                               GeomAbs_Intersection, /*Thickening=*/Standard_True);
  Handle(Deadline) deadline = new Deadline();
  joined.MakeOffsetShape(deadline->Start());
  return joined.IsDone() ? joined.Shape() : TopoDS_Shape();
}

// The slabs fused into one solid, under a Deadline; null when the fuse
// fails. One slab is itself.
TopoDS_Shape fused(const std::vector<TopoDS_Shape>& slabs) {
  if (slabs.size() == 1) return slabs.front();
  TopTools_ListOfShape first, rest;
  first.Append(slabs.front());
  for (std::size_t i = 1; i < slabs.size(); ++i) rest.Append(slabs[i]);
  BRepAlgoAPI_Fuse fuse;
  fuse.SetArguments(first);
  fuse.SetTools(rest);
  fuse.SetRunParallel(false);
  Handle(Deadline) deadline = new Deadline();
  fuse.Build(deadline->Start());
  return fuse.HasErrors() ? TopoDS_Shape() : fuse.Shape();
}

TopoDS_Shape fused_slabs(const TopoDS_Shape& patch, double thickness) {
  std::vector<TopoDS_Shape> slabs;
  for (TopExp_Explorer e(patch, TopAbs_FACE); e.More(); e.Next()) {
    const TopoDS_Shape slab = simple_offset(e.Current(), thickness);
    if (slab.IsNull()) return {};
    slabs.push_back(slab);
  }
  if (slabs.size() < 2) return {};  // one face: the simple offset was it
  return fused(slabs);
}

// The patch's area-weighted mean normal (outward) and the largest angle
// between it and the normal anywhere on a grid of points on its faces.
// Points per parameter direction and face where the patch's normals and
// curvatures are sampled.
constexpr int kGrid = 6;

// Calls visit(props, outward) at kGrid x kGrid points spread over the face's
// parameter box, with the surface's properties to derivative `order`;
// outward is -1 where the face is reversed (its outward normal is then the
// surface's own reversed).
template <class Visit>
void at_grid_points(const TopoDS_Face& face, int order, Visit visit) {
  const BRepAdaptor_Surface surface(face);
  BRepLProp_SLProps props(surface, order, 1e-9);
  double u0, u1, v0, v1;
  BRepTools::UVBounds(face, u0, u1, v0, v1);
  const double outward = face.Orientation() == TopAbs_REVERSED ? -1.0 : 1.0;
  for (int i = 0; i < kGrid; ++i) {
    for (int j = 0; j < kGrid; ++j) {
      props.SetParameters(u0 + (u1 - u0) * (i + 0.5) / kGrid, v0 + (v1 - v0) * (j + 0.5) / kGrid);
      visit(props, outward);
    }
  }
}

std::pair<gp_Vec, double> mean_normal(const TopoDS_Shape& patch) {
  std::vector<gp_Vec> normals;
  gp_Vec sum(0.0, 0.0, 0.0);
  for (TopExp_Explorer e(patch, TopAbs_FACE); e.More(); e.Next()) {
    const TopoDS_Face& face = TopoDS::Face(e.Current());
    GProp_GProps area;
    BRepGProp::SurfaceProperties(face, area);
    at_grid_points(face, 1, [&](BRepLProp_SLProps& props, double outward) {
      if (!props.IsNormalDefined()) return;
      const gp_Vec n = outward * gp_Vec(props.Normal());
      normals.push_back(n);
      sum += n * (area.Mass() / (kGrid * kGrid));
    });
  }
  if (normals.empty() || sum.Magnitude() < 1e-12) return {gp_Vec(), M_PI};
  sum.Normalize();
  double widest = 0.0;
  for (const gp_Vec& n : normals) widest = std::max(widest, n.Angle(sum));
  return {sum, widest};
}

constexpr double kFlatEnough = 25.0 * M_PI / 180.0;

}  // namespace

TopoDS_Shape swept_slab(const TopoDS_Shape& patch, double thickness) {
  const auto [normal, widest] = mean_normal(patch);
  if (widest > kFlatEnough) return {};
  std::vector<TopoDS_Shape> slabs;
  for (TopExp_Explorer e(patch, TopAbs_FACE); e.More(); e.Next()) {
    BRepPrimAPI_MakePrism prism(e.Current(), -thickness * normal);
    if (!prism.IsDone()) return {};
    TopoDS_Shape slab = prism.Shape();
    if (!BRepCheck_Analyzer(slab).IsValid()) {
      // Side walls through a border's tiny edges (a crescent's tips) come
      // out with curves that do not agree; healed, the slab is sound.
      ShapeFix_Shape fix(slab);
      fix.Perform();
      slab = fix.Shape();
    }
    slabs.push_back(slab);
  }
  return fused(slabs);
}

std::optional<ConvexCurve> tightest_convex_curve(const std::vector<TopoDS_Shape>& faces) {
  std::optional<ConvexCurve> out;
  for (const TopoDS_Shape& shape : faces) {
    at_grid_points(TopoDS::Face(shape), 2, [&](BRepLProp_SLProps& props, double outward) {
      if (!props.IsCurvatureDefined()) return;
      // The centre of curvature lies at p + N / k; it is inside the part
      // (the surface convex there) when N / k points against the outward
      // normal, outward * N.
      for (const double k : {props.MaxCurvature(), props.MinCurvature()}) {
        if (std::abs(k) < 1e-12 || outward * k >= 0.0) continue;
        const double radius = 1.0 / std::abs(k);
        if (!out || radius < out->radius) out = ConvexCurve{radius, props.Value()};
      }
    });
  }
  return out;
}

std::optional<TopoDS_Shape> skin_tool(const TopoDS_Shape& patch, double thickness,
                                      double diagonal) {
  const double area = area_of(patch);
  const Tolerances before(patch);
  const auto attempt = [&](auto make) -> std::optional<TopoDS_Shape> {
    try {
      const TopoDS_Shape tool = make();
      if (sound(tool, area, thickness)) return tool;
    } catch (const Standard_Failure&) {
    }
    before.restore();
    return std::nullopt;
  };
  if (auto t = attempt([&] { return simple_offset(patch, thickness); })) return t;
  if (auto t = attempt([&] { return joined_offset(patch, thickness, diagonal); })) return t;
  if (auto t = attempt([&] { return fused_slabs(patch, thickness); })) return t;
  return attempt([&] { return swept_slab(patch, thickness); });
}

}  // namespace shotpaint
