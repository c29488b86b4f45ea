#include "body_checks.h"

#include <BRepAdaptor_Surface.hxx>
#include <BRepAlgoAPI_Common.hxx>
#include <BRepBndLib.hxx>
#include <BRepBuilderAPI_Copy.hxx>
#include <BRepCheck_Analyzer.hxx>
#include <BRepGProp.hxx>
#include <BRepGProp_Domain.hxx>
#include <BRepGProp_Face.hxx>
#include <BRepGProp_MeshProps.hxx>
#include <BRepGProp_Vinert.hxx>
#include <BRepGProp_VinertGK.hxx>
#include <BRepLProp_SLProps.hxx>
#include <BRepTools.hxx>
#include <BRep_Builder.hxx>
#include <BRep_Tool.hxx>
#include <Bnd_Box.hxx>
#include <GProp_GProps.hxx>
#include <Geom2d_Curve.hxx>
#include <GeomAdaptor_Surface.hxx>
#include <GeomConvert.hxx>
#include <GeomConvert_ApproxSurface.hxx>
#include <GeomLProp_SLProps.hxx>
#include <Geom_BSplineSurface.hxx>
#include <Geom_CylindricalSurface.hxx>
#include <Geom_OffsetSurface.hxx>
#include <Geom_RectangularTrimmedSurface.hxx>
#include <Geom_SphericalSurface.hxx>
#include <Geom_Surface.hxx>
#include <Geom_SurfaceOfLinearExtrusion.hxx>
#include <Geom_ToroidalSurface.hxx>
#include <IntCurvesFace_ShapeIntersector.hxx>
#include <OSD_Parallel.hxx>
#include <Poly_Triangulation.hxx>
#include <Standard_Failure.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_DataMapOfShapeReal.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Vertex.hxx>
#include <algorithm>
#include <cmath>
#include <gp_Lin.hxx>
#include <string>
#include <vector>

#include "occt_part.h"
#include "shotpaint/geometry/errors.h"

namespace shotpaint {
namespace {
const double kHeadOn = std::cos(30.0 * M_PI / 180.0);
constexpr int kLeastRaysPerFace = 32;

// OCCT's plain Gauss rule misses up to 16% of a split body's volume: it takes
// a fixed number of points across the trimmed, many-knot B-spline and offset
// faces a split leaves. Cutting every face into pieces of 1/2000 of the area
// first still left up to 7e-7 of a skin's volume and took 20 s a body.
// Gauss-Kronrod to a relative tolerance, face by face, is exact on analytic
// faces and within 2e-10 on the tests' spline solids, and a split's volumes
// sum to the part's within 6e-9 (the checks ask for 1e-6). A tighter 1e-12
// took 2-4 times as long on linkrods.step's B-spline web, and did not
// converge there: its fallback was 1.3e-9 off. OCCT's adaptive Gauss rule is
// faster but was 1e-9 off on a rational loft and up to 1% off on sweeps.
constexpr double kFaceTolerance = 1e-9;  // relative, per face

// A canonic surface with a radius of (nearly) nothing, such as a torus
// offset by exactly its minor radius: its vanishing Jacobian keeps
// Gauss-Kronrod busy for minutes.
bool collapsed(const Handle(Geom_Surface) & s) {
  if (const auto torus = Handle(Geom_ToroidalSurface)::DownCast(s); !torus.IsNull()) {
    return torus->MinorRadius() <= 1e-9 * torus->MajorRadius();
  }
  if (const auto cylinder = Handle(Geom_CylindricalSurface)::DownCast(s); !cylinder.IsNull()) {
    return cylinder->Radius() <= 1e-12;
  }
  if (const auto sphere = Handle(Geom_SphericalSurface)::DownCast(s); !sphere.IsNull()) {
    return sphere->Radius() <= 1e-12;
  }
  return false;
}

// OCCT's Gauss-Kronrod splits a face's boundary curves at their knots only
// on B-spline surfaces; on a sweep (the cut-through mode's cutting surfaces)
// it chases every knot of the curves adaptively, ~100 times slower. The same
// face on the sweep written exactly as a B-spline surface (same parameters,
// so the edges' curves on it stay) integrates fast, and closer to the truth.
//
// A skin's inner faces are offsets of the part's. An offset of a plane,
// cylinder, cone, sphere or torus is one of those again, with the same
// (u, v), and is integrated as such. One without (an offset of a B-spline,
// or of a fillet's torus by its own radius, which collapses to a circle) is
// integrated on a B-spline within 1e-9 of it, same (u, v): as an offset, one
// such face under a 2 mm fillet took 150 s.
TopoDS_Face with_spline_surface(const TopoDS_Face& face) {
  TopLoc_Location location;
  const Handle(Geom_Surface) given = BRep_Tool::Surface(face, location);
  double u0, u1, v0, v1;
  BRepTools::UVBounds(face, u0, u1, v0, v1);
  Handle(Geom_Surface) spline;
  try {
    if (given->IsKind(STANDARD_TYPE(Geom_OffsetSurface))) {
      spline = Handle(Geom_OffsetSurface)::DownCast(given)->Surface();
      if (spline.IsNull() || collapsed(spline)) {
        Bnd_Box box;
        BRepBndLib::Add(face, box, /*useTriangulation=*/false);
        const Handle(GeomAdaptor_Surface) bounded = new GeomAdaptor_Surface(given, u0, u1, v0, v1);
        GeomConvert_ApproxSurface approx(bounded, 1e-9 * std::sqrt(box.SquareExtent()), GeomAbs_C1,
                                         GeomAbs_C1, 9, 9, 100, 0);
        if (!approx.HasResult()) return face;
        spline = approx.Surface();
      }
    } else if (given->IsKind(STANDARD_TYPE(Geom_SurfaceOfLinearExtrusion))) {
      spline = GeomConvert::SurfaceToBSplineSurface(
          new Geom_RectangularTrimmedSurface(given, u0, u1, v0, v1));
    } else {
      return face;
    }
  } catch (const Standard_Failure&) {
    return face;
  }
  // A copy, so the body's own edges keep only their own curves.
  const TopoDS_Face copy = TopoDS::Face(BRepBuilderAPI_Copy(face).Shape());
  const TopoDS_Face forward = TopoDS::Face(copy.Oriented(TopAbs_FORWARD));
  BRep_Tool::Surface(copy, location);  // the copy's placement of its surface
  BRep_Builder builder;
  TopTools_IndexedMapOfShape edges;
  TopExp::MapShapes(copy, TopAbs_EDGE, edges);
  for (int i = 1; i <= edges.Extent(); ++i) {
    const TopoDS_Edge edge = TopoDS::Edge(edges(i).Oriented(TopAbs_FORWARD));
    const double tolerance = BRep_Tool::Tolerance(edge);
    double first, last;
    if (BRep_Tool::IsClosed(edge, forward)) {  // a seam: one curve per side
      const Handle(Geom2d_Curve) side = BRep_Tool::CurveOnSurface(edge, forward, first, last);
      const Handle(Geom2d_Curve) other =
          BRep_Tool::CurveOnSurface(TopoDS::Edge(edge.Reversed()), forward, first, last);
      builder.UpdateEdge(edge, side, other, spline, location, tolerance);
    } else {
      builder.UpdateEdge(edge, BRep_Tool::CurveOnSurface(edge, forward, first, last), spline,
                         location, tolerance);
    }
    builder.Range(edge, spline, location, first, last);
  }
  builder.UpdateFace(copy, spline, location, BRep_Tool::Tolerance(copy));
  return copy;
}

// A face's share of the volume: the flux of (p - origin) / 3 through it.
double face_volume(const TopoDS_Face& face, const gp_Pnt& origin) {
  TopLoc_Location location;
  if (BRep_Tool::Surface(face, location).IsNull()) {
    // Faces known only by their triangles (meshes read as B-rep).
    const Handle(Poly_Triangulation)& triangles = BRep_Tool::Triangulation(face, location);
    if (triangles.IsNull()) return 0.0;
    BRepGProp_MeshProps mesh(BRepGProp_MeshProps::Vinert);
    mesh.SetLocation(origin);
    mesh.Perform(triangles, location, face.Orientation());
    return mesh.Mass();
  }
  const bool natural = face.NbChildren() == 0;  // no wires: the surface's own bounds
  const TopoDS_Face spline_face = natural ? face : with_spline_surface(face);
  BRepGProp_Face surface(/*IsUseSpan=*/true);
  surface.Load(spline_face);
  BRepGProp_Domain boundary;
  if (!natural) boundary.Init(spline_face);
  BRepGProp_VinertGK integral;
  integral.SetLocation(origin);
  const double error = natural ? integral.Perform(surface, kFaceTolerance)
                               : integral.Perform(surface, boundary, kFaceTolerance);
  if (error >= 0.0) return integral.Mass();
  // OCCT gives up (a negative error) when a span does not converge: the
  // adaptive Gauss rule's rougher share then, which the volume sum check shows.
  BRepGProp_Vinert gauss;
  gauss.SetLocation(origin);
  if (natural) {
    gauss.Perform(surface, kFaceTolerance);
  } else {
    boundary.Init(spline_face);  // from its first edge again
    gauss.Perform(surface, boundary, kFaceTolerance);
  }
  return gauss.Mass();
}

// Bodies cut from one part do not close exactly: their faces meet within the
// edges' tolerance, so the flux sum depends slightly on `origin` (on the
// demo's skins ~1e-7 of their volume over the part's extent). One origin for
// all the bodies of a split makes those leaks cancel across shared faces.
//
// A split leaves most of the part's faces as they were, shared (same TShape
// and location) by the part and one of the bodies: `known` keeps each face's
// share once measured, so checking the bodies integrates only the faces the
// split made. A face met with the other orientation has the opposite share.
double volume_about(const TopoDS_Shape& shape, const gp_Pnt& origin,
                    TopTools_DataMapOfShapeReal* known = nullptr) {
  double volume = 0.0;
  for (TopExp_Explorer e(shape, TopAbs_FACE); e.More(); e.Next()) {
    const TopoDS_Face& face = TopoDS::Face(e.Current());
    const TopAbs_Orientation orientation = face.Orientation();
    if (orientation != TopAbs_FORWARD && orientation != TopAbs_REVERSED) continue;
    if (known == nullptr) {
      volume += face_volume(face, origin);
      continue;
    }
    const TopoDS_Shape forward = face.Oriented(TopAbs_FORWARD);
    if (!known->IsBound(forward)) known->Bind(forward, face_volume(TopoDS::Face(forward), origin));
    const double share = known->Find(forward);
    volume += orientation == TopAbs_FORWARD ? share : -share;
  }
  return volume;
}

// The middle of the shape's bounding box: from there the faces' shares stay
// of the body's size, and do not cancel each other to lose digits.
gp_Pnt middle_of(const TopoDS_Shape& shape) {
  Bnd_Box box;
  BRepBndLib::Add(shape, box, /*useTriangulation=*/false);
  if (box.IsVoid()) return gp_Pnt(0.0, 0.0, 0.0);
  double x0, y0, z0, x1, y1, z1;
  box.Get(x0, y0, z0, x1, y1, z1);
  return gp_Pnt(0.5 * (x0 + x1), 0.5 * (y0 + y1), 0.5 * (z0 + z1));
}
}  // namespace

bool shells_closed(const TopoDS_Shape& shape) {
  for (TopExp_Explorer e(shape, TopAbs_SHELL); e.More(); e.Next()) {
    if (!BRep_Tool::IsClosed(e.Current())) return false;
  }
  return true;
}

std::vector<TopoDS_Shape> solids_of(const TopoDS_Shape& shape) {
  TopTools_IndexedMapOfShape map;
  TopExp::MapShapes(shape, TopAbs_SOLID, map);
  std::vector<TopoDS_Shape> out;
  for (int i = 1; i <= map.Extent(); ++i) out.push_back(map(i));
  return out;
}

double volume_of(const TopoDS_Shape& shape) {
  // BRepGProp::VolumeProperties's rule face by face, about the point it
  // takes (the mean of the vertices as an explorer meets them: the plain
  // rule's error depends on it), with the faces shared out between cores.
  gp_XYZ centre(0.0, 0.0, 0.0);
  int vertices = 0;
  for (TopExp_Explorer e(shape, TopAbs_VERTEX); e.More(); e.Next(), ++vertices) {
    centre += BRep_Tool::Pnt(TopoDS::Vertex(e.Current())).XYZ();
  }
  if (vertices > 0) centre /= vertices;
  std::vector<TopoDS_Face> faces;
  for (TopExp_Explorer e(shape, TopAbs_FACE); e.More(); e.Next()) {
    const TopoDS_Face& face = TopoDS::Face(e.Current());
    if (BRep_Tool::Surface(face).IsNull() || vertices == 0) {  // triangles only: OCCT's own way
      GProp_GProps props;
      BRepGProp::VolumeProperties(shape, props);
      return props.Mass();
    }
    const TopAbs_Orientation o = face.Orientation();
    if (o == TopAbs_FORWARD || o == TopAbs_REVERSED) faces.push_back(face);
  }
  std::vector<double> share(faces.size(), 0.0);
  OSD_Parallel::For(0, static_cast<int>(faces.size()), [&](int i) {
    const TopoDS_Face& face = faces[static_cast<std::size_t>(i)];
    BRepGProp_Face surface;
    surface.Load(face);
    BRepGProp_Vinert gauss;
    gauss.SetLocation(gp_Pnt(centre));
    if (face.NbChildren() == 0) {
      gauss.Perform(surface);
    } else {
      BRepGProp_Domain boundary(face);
      gauss.Perform(surface, boundary);
    }
    share[static_cast<std::size_t>(i)] = gauss.Mass();
  });
  double volume = 0.0;
  for (double v : share) volume += v;
  return volume;
}

double accurate_volume(const TopoDS_Shape& shape) { return volume_about(shape, middle_of(shape)); }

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
    // Each triangle split m x m ways, so that a face meshed with only a few
    // triangles (a flat face: two) still gets kLeastRaysPerFace rays.
    const int m =
        std::max(1, int(std::ceil(std::sqrt(double(kLeastRaysPerFace) / tri->NbTriangles()))));
    std::vector<gp_XY> at;
    for (int t = 1; t <= tri->NbTriangles(); ++t) {
      int n[3];
      tri->Triangle(t).Get(n[0], n[1], n[2]);
      const gp_XY u0 = tri->UVNode(n[0]).XY(), u1 = tri->UVNode(n[1]).XY(),
                  u2 = tri->UVNode(n[2]).XY();
      for (int i = 0; i < m; ++i) {
        for (int j = 0; i + j < m; ++j) {  // centres of the sub-triangles, both ways up
          at.push_back(u0 + (u1 - u0) * ((i + 1.0 / 3.0) / m) + (u2 - u0) * ((j + 1.0 / 3.0) / m));
          if (i + j + 1 < m) {
            at.push_back(u0 + (u1 - u0) * ((i + 2.0 / 3.0) / m) +
                         (u2 - u0) * ((j + 2.0 / 3.0) / m));
          }
        }
      }
    }
    for (const gp_XY& uv : at) {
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
        BRepLProp_SLProps there(hit, rays.UParameter(i), rays.VParameter(i), 1, 1e-9);
        if (!there.IsNormalDefined() || std::abs(there.Normal().Dot(outward)) < kHeadOn) continue;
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

namespace {
SplitReport check_bodies_about(const BrepPart& bodies, double input_volume, const gp_Pnt& origin,
                               TopTools_DataMapOfShapeReal* known) {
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
    b.closed = shells_closed(solid);
    b.volume = volume_about(solid, origin, known);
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
      report.overlap_volume += std::max(0.0, volume_about(common.Shape(), origin));
    }
  }
  return report;
}
}  // namespace

SplitReport check_bodies(const BrepPart& bodies, double input_volume) {
  return check_bodies_about(bodies, input_volume, middle_of(bodies.impl().shape), nullptr);
}

SplitReport check_bodies(const BrepPart& bodies, const TopoDS_Shape& input) {
  const gp_Pnt origin = middle_of(input);
  TopTools_DataMapOfShapeReal known;
  const double input_volume = volume_about(input, origin, &known);
  return check_bodies_about(bodies, input_volume, origin, &known);
}

}  // namespace shotpaint
