#include "body_checks.h"

#include <cmath>
#include <string>

#include <algorithm>

#include <BRepAdaptor_Surface.hxx>
#include <BRepAlgoAPI_Common.hxx>
#include <BRepLProp_SLProps.hxx>
#include <GeomLProp_SLProps.hxx>
#include <Geom_Surface.hxx>
#include <IntCurvesFace_ShapeIntersector.hxx>
#include <Poly_Triangulation.hxx>
#include <TopoDS.hxx>
#include <gp_Lin.hxx>
#include <BRepCheck_Analyzer.hxx>
#include <BRepGProp.hxx>
#include <BRep_Tool.hxx>
#include <GProp_GProps.hxx>
#include <ShapeUpgrade_ShapeDivideArea.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedMapOfShape.hxx>

#include "occt_part.h"
#include "shotpaint/geometry/errors.h"

namespace shotpaint {
namespace {
constexpr double kAreaFraction = 5e-4;
const double kHeadOn = std::cos(30.0 * M_PI / 180.0);
}  // namespace

std::vector<TopoDS_Shape> solids_of(const TopoDS_Shape& shape) {
  TopTools_IndexedMapOfShape map;
  TopExp::MapShapes(shape, TopAbs_SOLID, map);
  std::vector<TopoDS_Shape> out;
  for (int i = 1; i <= map.Extent(); ++i) out.push_back(map(i));
  return out;
}

double volume_of(const TopoDS_Shape& shape) {
  GProp_GProps props;
  BRepGProp::VolumeProperties(shape, props);
  return props.Mass();
}

double accurate_volume(const TopoDS_Shape& shape) {
  // OCCT's Gauss rule loses up to 1e-3 of a body's volume on faces trimmed
  // by the curves a split leaves; its adaptive variant returned volumes 10%
  // off, and Gauss-Kronrod took a minute a body. Dividing the faces into
  // pieces of at most a fraction of the area first: on the toothbrush's
  // splits, 1/1000 left 1.1e-6 of the part's volume unaccounted for, 1/3000
  // 5e-9 but at four times the cost.
  GProp_GProps area;
  BRepGProp::SurfaceProperties(shape, area);
  ShapeUpgrade_ShapeDivideArea divide(shape);
  divide.MaxArea() = kAreaFraction * area.Mass();
  divide.Perform();
  return volume_of(divide.Result());
}

ThicknessSamples skin_thickness(const TopoDS_Shape& skin, const std::vector<TopoDS_Shape>& patch,
                                double thickness) {
  ThicknessSamples out;
  IntCurvesFace_ShapeIntersector rays;
  rays.Load(skin, 1e-7 * thickness);
  for (const TopoDS_Shape& shape : patch) {
    const TopoDS_Face& face = TopoDS::Face(shape);
    TopLoc_Location location;
    const Handle(Poly_Triangulation) tri = BRep_Tool::Triangulation(face, location);
    if (tri.IsNull()) continue;
    const Handle(Geom_Surface) surface = BRep_Tool::Surface(face);
    const bool reversed = face.Orientation() == TopAbs_REVERSED;
    if (!tri->HasUVNodes()) continue;
    for (int t = 1; t <= tri->NbTriangles(); ++t) {
      int n[3];
      tri->Triangle(t).Get(n[0], n[1], n[2]);
      const gp_XY uv = (tri->UVNode(n[0]).XY() + tri->UVNode(n[1]).XY() + tri->UVNode(n[2]).XY()) / 3.0;
      GeomLProp_SLProps props(surface, uv.X(), uv.Y(), 1, 1e-9);
      if (!props.IsNormalDefined()) continue;
      gp_Dir outward = props.Normal();
      if (reversed) outward.Reverse();
      const gp_Pnt start = props.Value().Translated(gp_Vec(outward) * (1e-3 * thickness));
      const gp_Lin ray(start, outward.Reversed());
      rays.Perform(ray, 2e-3 * thickness, 3.0 * thickness);
      double best = -1.0;
      for (int i = 1; i <= rays.NbPnt(); ++i) {
        const double w = rays.WParameter(i) - 1e-3 * thickness;
        if (w < 0.05 * thickness) continue;  // the outer face itself
        // The inner face is met nearly head-on; a side wall at a slant.
        BRepAdaptor_Surface hit(rays.Face(i));
        BRepLProp_SLProps at(hit, rays.UParameter(i), rays.VParameter(i), 1, 1e-9);
        if (!at.IsNormalDefined() || std::abs(at.Normal().Dot(outward)) < kHeadOn) continue;
        if (best < 0.0 || w < best) best = w;
      }
      if (best > 0.0) out.values.push_back(best);
    }
  }
  if (!out.values.empty()) {
    std::vector<double> sorted = out.values;
    std::sort(sorted.begin(), sorted.end());
    out.min = sorted.front();
    out.max = sorted.back();
    out.median = sorted[sorted.size() / 2];
  }
  return out;
}

SplitReport check_bodies(const BrepPart& bodies, double input_volume) {
  const BrepPart::Impl& p = bodies.impl();
  SplitReport report;
  report.input_volume = input_volume;
  double sum = 0.0;
  for (int s = 1; s <= p.solids.Extent(); ++s) {
    const TopoDS_Shape& solid = p.solids(s);
    const BrepBodyInfo& info = p.bodies[static_cast<std::size_t>(s - 1)];
    BodyReport b;
    b.name = info.name;
    if (info.material) {
      b.material = info.material->name;
      b.material_id = info.material->id;
    }
    b.valid = BRepCheck_Analyzer(solid).IsValid();
    b.closed = true;
    for (TopExp_Explorer e(solid, TopAbs_SHELL); e.More(); e.Next()) {
      b.closed = b.closed && BRep_Tool::IsClosed(e.Current());
    }
    b.volume = accurate_volume(solid);
    sum += b.volume;
    report.bodies.push_back(b);
  }
  report.volume_sum_error = input_volume > 0.0 ? std::abs(sum - input_volume) / input_volume : 0.0;
  for (int i = 1; i <= p.solids.Extent(); ++i) {
    for (int j = i + 1; j <= p.solids.Extent(); ++j) {
      BRepAlgoAPI_Common common(p.solids(i), p.solids(j));
      if (common.HasErrors()) {
        throw TopologyError("checking the bodies: the overlap of " + report.bodies[i - 1].name +
                            " and " + report.bodies[j - 1].name + " could not be computed");
      }
      report.overlap_volume += std::max(0.0, accurate_volume(common.Shape()));
    }
  }
  return report;
}

}  // namespace shotpaint
