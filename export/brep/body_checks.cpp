#include "body_checks.h"

#include <cmath>
#include <string>

#include <BRepAlgoAPI_Common.hxx>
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
