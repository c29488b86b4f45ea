// A curve's points are on the tessellation. Each one maps to its face's
// (u, v) through the triangle it lies in (to_face_point). Where consecutive
// points lie on different faces, the crossing is taken on their shared edge
// and placed in each face's (u, v) through that edge's p-curves, so both runs
// end exactly on the edge. A 2D interpolation per run keeps the 3D edge on
// the surface everywhere, not only at the points.
#include "curve_edges.h"

#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepClass_FaceClassifier.hxx>
#include <BRepLib.hxx>
#include <BRep_Tool.hxx>
#include <Geom2dAPI_Interpolate.hxx>
#include <Geom2d_BSplineCurve.hxx>
#include <GeomAPI_ProjectPointOnCurve.hxx>
#include <Geom_Curve.hxx>
#include <Geom_Surface.hxx>
#include <ShapeBuild_ReShape.hxx>
#include <ShapeUpgrade_ShapeDivideClosed.hxx>
#include <Standard_Failure.hxx>
#include <TColgp_HArray1OfPnt2d.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedDataMapOfShapeListOfShape.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Face.hxx>
#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <utility>

#include "occt_part.h"
#include "shotpaint/geometry/errors.h"

namespace shotpaint {
namespace {

constexpr std::size_t kMaxInterpolationPoints = 40;

struct Mapped {
  std::uint32_t face;
  Vec2 uv;
  Vec3 point;
};

// One stretch of the curve on one face, with its ends' (u, v).
struct Run {
  std::uint32_t face;
  std::vector<Vec2> uv;
  std::vector<Vec3> points;
};

const TopoDS_Face& face_of(const BrepPart::Impl& p, std::uint32_t f) {
  return TopoDS::Face(p.faces(static_cast<int>(f) + 1));
}

// Where the curve passes from face a to face b between points x and y: the
// point of their shared edge nearest the chord's middle, in both faces' (u, v).
struct Crossing {
  Vec2 uv_a, uv_b;
  Vec3 point;
};

// The point nearest the chord's middle on the edges of `face` that `take`
// accepts, with its (u, v) on both sides as `sides` gives them from the edge
// and its parameter; nothing when no edge is taken.
template <class Take, class Sides>
std::optional<Crossing> nearest_on_edges(const TopoDS_Face& face, const Mapped& x, const Mapped& y,
                                         Take take, Sides sides) {
  const Vec3 middle = 0.5 * (x.point + y.point);
  const gp_Pnt m(middle.x(), middle.y(), middle.z());
  double best = std::numeric_limits<double>::infinity();
  std::optional<Crossing> out;
  for (TopExp_Explorer e(face, TopAbs_EDGE); e.More(); e.Next()) {
    const TopoDS_Edge& edge = TopoDS::Edge(e.Current());
    if (!take(edge)) continue;
    double first = 0.0, last = 0.0;
    const Handle(Geom_Curve) c = BRep_Tool::Curve(edge, first, last);
    if (c.IsNull()) continue;
    GeomAPI_ProjectPointOnCurve project(m, c, first, last);
    if (project.NbPoints() == 0 || project.LowerDistance() >= best) continue;
    best = project.LowerDistance();
    const auto [uv_a, uv_b] = sides(edge, project.LowerDistanceParameter());
    const gp_Pnt q = project.NearestPoint();
    out = Crossing{uv_a, uv_b, Vec3(q.X(), q.Y(), q.Z())};
  }
  return out;
}

Vec2 uv_on(const TopoDS_Edge& edge, const TopoDS_Face& face, double t) {
  double first = 0.0, last = 0.0;
  const gp_Pnt2d q = BRep_Tool::CurveOnSurface(edge, face, first, last)->Value(t);
  return Vec2(q.X(), q.Y());
}

Crossing cross(const BrepPart::Impl& p, const TopTools_IndexedDataMapOfShapeListOfShape& edge_faces,
               const Mapped& x, const Mapped& y, const std::string& curve_name) {
  const TopoDS_Face& a = face_of(p, x.face);
  const TopoDS_Face& b = face_of(p, y.face);
  const std::optional<Crossing> c = nearest_on_edges(
      a, x, y,
      [&](const TopoDS_Edge& edge) {
        for (const TopoDS_Shape& f : edge_faces.FindFromKey(edge)) {
          if (f.IsSame(b)) return true;
        }
        return false;
      },
      [&](const TopoDS_Edge& edge, double t) {
        return std::pair{uv_on(edge, a, t), uv_on(edge, b, t)};
      });
  if (!c) {
    throw TopologyError(curve_name + " passes from face " + std::to_string(x.face) + " to face " +
                        std::to_string(y.face) + ", which share no edge");
  }
  return *c;
}

// Whether the step from x to y (on one face) jumps across the face's seam:
// its (u, v) leaps by more than half a period.
bool crosses_seam(const BrepPart::Impl& p, const Mapped& x, const Mapped& y) {
  if (x.face != y.face) return false;
  const Handle(Geom_Surface) s = BRep_Tool::Surface(face_of(p, x.face));
  const bool u_jump = s->IsUPeriodic() && std::abs(y.uv.x() - x.uv.x()) > 0.5 * s->UPeriod();
  const bool v_jump = s->IsVPeriodic() && std::abs(y.uv.y() - x.uv.y()) > 0.5 * s->VPeriod();
  return u_jump || v_jump;
}

// Where the curve crosses its face's seam between x and y: the point of the
// seam edge nearest the chord's middle, in (u, v) on the side of x (uv_a)
// and on the side of y (uv_b). The seam edge has one p-curve per side.
Crossing cross_seam(const BrepPart::Impl& p, const Mapped& x, const Mapped& y,
                    const std::string& curve_name) {
  const TopoDS_Face& face = face_of(p, x.face);
  const std::optional<Crossing> c = nearest_on_edges(
      face, x, y, [&](const TopoDS_Edge& edge) { return BRep_Tool::IsClosed(edge, face); },
      [&](const TopoDS_Edge& edge, double t) {
        Vec2 a = uv_on(edge, face, t), b = uv_on(TopoDS::Edge(edge.Reversed()), face, t);
        if ((a - x.uv).norm() + (b - y.uv).norm() > (b - x.uv).norm() + (a - y.uv).norm()) {
          std::swap(a, b);
        }
        return std::pair{a, b};
      });
  if (!c) {
    throw TopologyError(curve_name + " jumps across face " + std::to_string(x.face) +
                        ", which has no seam edge to cross");
  }
  return *c;
}

TopoDS_Edge edge_on_face(const BrepPart::Impl& p, const Run& run, bool periodic, double tolerance,
                         const std::string& curve_name) {
  std::vector<Vec2> uv;
  std::vector<Vec3> kept;
  for (std::size_t i = 0; i < run.uv.size(); ++i) {
    // OCCT throws on interpolation points closer than its tolerance.
    if (!kept.empty() && (run.points[i] - kept.back()).norm() <= tolerance) continue;
    uv.push_back(run.uv[i]);
    kept.push_back(run.points[i]);
  }
  if (periodic && kept.size() > 1 && (kept.front() - kept.back()).norm() <= tolerance) {
    uv.pop_back();
    kept.pop_back();
  }
  // Few points make few knots: a B-spline through hundreds of points, and
  // the faces it trims, leave OCCT's volume integration 1e-3 off.
  if (uv.size() > kMaxInterpolationPoints) {
    std::vector<Vec2> fewer;
    const std::size_t last = periodic ? uv.size() : uv.size() - 1;
    const std::size_t count = periodic ? kMaxInterpolationPoints : kMaxInterpolationPoints - 1;
    for (std::size_t k = 0; k < count; ++k) fewer.push_back(uv[k * last / count]);
    if (!periodic) fewer.push_back(uv.back());  // the run's end stays on its edge
    uv = std::move(fewer);
  }
  if (uv.size() < (periodic ? 3u : 2u)) {
    throw TopologyError(curve_name + " has too few distinct points on face " +
                        std::to_string(run.face) + " to make an edge");
  }
  Handle(TColgp_HArray1OfPnt2d) points = new TColgp_HArray1OfPnt2d(1, static_cast<int>(uv.size()));
  for (std::size_t i = 0; i < uv.size(); ++i) {
    points->SetValue(static_cast<int>(i) + 1, gp_Pnt2d(uv[i].x(), uv[i].y()));
  }
  Geom2dAPI_Interpolate interpolate(points, periodic, 1e-12);
  interpolate.Perform();
  if (!interpolate.IsDone()) {
    throw TopologyError(curve_name + ": no (u, v) interpolation on face " +
                        std::to_string(run.face));
  }
  const Handle(Geom_Surface) surface = BRep_Tool::Surface(face_of(p, run.face));
  BRepBuilderAPI_MakeEdge make(interpolate.Curve(), surface);
  if (!make.IsDone()) {
    throw TopologyError(curve_name + ": no edge on face " + std::to_string(run.face));
  }
  TopoDS_Edge edge = make.Edge();
  BRepLib::BuildCurves3d(edge, tolerance);
  return edge;
}

}  // namespace

DividedPart divide_closed_faces(const BrepPart& part) {
  const BrepPart::Impl& original = part.impl();
  ShapeUpgrade_ShapeDivideClosed divide(original.shape);
  divide.SetNbSplitPoints(1);
  divide.Perform();
  DividedPart out{make_part(divide.Result()), {}};
  const BrepPart::Impl& now = out.part.impl();
  const Handle(ShapeBuild_ReShape) context = divide.GetContext();
  out.pieces.resize(static_cast<std::size_t>(original.faces.Extent()));
  for (int f = 1; f <= original.faces.Extent(); ++f) {
    std::vector<std::uint32_t>& pieces = out.pieces[std::size_t(f - 1)];
    const TopoDS_Shape became = context->Value(original.faces(f));
    for (TopExp_Explorer e(became, TopAbs_FACE); e.More(); e.Next()) {
      const int index = now.faces.FindIndex(e.Current());
      if (index > 0) pieces.push_back(std::uint32_t(index - 1));
    }
    if (!pieces.empty()) continue;
    // The history can name the pieces under another location (parts from
    // STEP assemblies); they still lie on the face's own surface.
    TopLoc_Location at;
    const Handle(Geom_Surface) surface = BRep_Tool::Surface(TopoDS::Face(original.faces(f)), at);
    for (int g = 1; g <= now.faces.Extent(); ++g) {
      TopLoc_Location there;
      if (BRep_Tool::Surface(TopoDS::Face(now.faces(g)), there) == surface && there == at) {
        pieces.push_back(std::uint32_t(g - 1));
      }
    }
    if (pieces.empty()) {
      // Not traceable: the split goes on on the part as it was.
      DividedPart same{make_part(original.shape), {}};
      for (int k = 0; k < original.faces.Extent(); ++k) same.pieces.push_back({std::uint32_t(k)});
      return same;
    }
  }
  return out;
}

namespace {

// The piece of face f (divided) whose domain holds uv; the first piece when
// none does to the tolerance (a point exactly on the cut).
std::uint32_t piece_holding(const DividedPart& divided, std::uint32_t f, const Vec2& uv,
                            double tolerance) {
  const std::vector<std::uint32_t>& pieces = divided.pieces.at(f);
  if (pieces.empty())
    throw TopologyError("face " + std::to_string(f) + " was lost dividing the part");
  for (std::uint32_t piece : pieces) {
    const TopoDS_Face& face = TopoDS::Face(divided.part.impl().faces(int(piece) + 1));
    BRepClass_FaceClassifier classify(face, gp_Pnt2d(uv.x(), uv.y()), tolerance);
    if (classify.State() == TopAbs_IN || classify.State() == TopAbs_ON) return piece;
  }
  return pieces.front();
}

std::string curve_name(const SmoothBoundary& curve, std::size_t index) {
  return "curve " + std::to_string(index) + " (materials " +
         std::to_string(int{curve.traced.left}) + "/" + std::to_string(int{curve.traced.right}) +
         ")";
}

// Every point of the curve on its face (a piece of it when `divided`).
std::vector<Mapped> map_onto_faces(const BrepPart& part, const TessellatedPart& mesh,
                                   const TriangleBvh& bvh, const SmoothBoundary& curve,
                                   const std::string& name, const DividedPart* divided) {
  if (curve.points.size() < 2) throw TopologyError(name + " has fewer than 2 points");
  std::vector<Mapped> mapped;
  mapped.reserve(curve.points.size());
  for (const Vec3& x : curve.points) {
    const SurfaceHit hit = bvh.closest_point(x);
    if (!hit.found()) throw TopologyError(name + ": the tessellation has no triangles");
    const FacePoint f = to_face_point(part, mesh, hit.triangle, hit.barycentric);
    const std::uint32_t face = divided ? piece_holding(*divided, f.face, f.uv, 1e-9) : f.face;
    mapped.push_back({face, f.uv, f.point});
  }
  return mapped;
}

}  // namespace

std::vector<Vec3> curve_points_on_part(const BrepPart& part, const TessellatedPart& mesh,
                                       const TriangleBvh& bvh, const SmoothBoundary& curve,
                                       std::size_t index) {
  std::vector<Vec3> out;
  for (const Mapped& m :
       map_onto_faces(part, mesh, bvh, curve, curve_name(curve, index), nullptr)) {
    out.push_back(m.point);
  }
  return out;
}

namespace {

// A point of the curve put on an edge of the part.
struct OnEdge {
  int edge = 0;  // in the part's edge map, 1-based
  double t = 0.0;
  Vec3 point = Vec3::Zero();
};

// The mean length of the traced staircase's edges: how finely the painting
// can place a boundary there.
double traced_edge_length(const SmoothBoundary& curve) {
  const std::vector<Vec3>& x = curve.traced.points;
  if (x.size() < 2) return 0.0;
  double length = 0.0;
  for (std::size_t i = 1; i < x.size(); ++i) length += (x[i] - x[i - 1]).norm();
  std::size_t edges = x.size() - 1;
  if (curve.traced.closed) length += (x.front() - x.back()).norm(), ++edges;
  return length / double(edges);
}

// The curve's stretches that run along an edge of the part, within `snap`,
// for at least three times `snap` along it, crossing it on the way, or
// crossing it there and back however short: each of their points on that
// edge. A boundary
// the painting could only place to within a leaf, running beside a face's
// edge (the junction of a fillet and the face it rounds, most often), is
// meant to end on that edge; imprinted as it is, it would zigzag across the
// edge and leave slivers the thickening and the Booleans cannot take.
std::vector<std::optional<OnEdge>> stretches_on_edges(const BrepPart::Impl& p,
                                                      const TopTools_IndexedMapOfShape& edges,
                                                      const std::vector<Mapped>& mapped,
                                                      bool closed, double snap) {
  const std::size_t n = mapped.size();
  std::vector<std::optional<OnEdge>> near(n);
  if (!(snap > 0.0)) return near;
  for (std::size_t i = 0; i < n; ++i) {
    const TopoDS_Face& face = face_of(p, mapped[i].face);
    const gp_Pnt x(mapped[i].point.x(), mapped[i].point.y(), mapped[i].point.z());
    double best = snap;
    for (TopExp_Explorer e(face, TopAbs_EDGE); e.More(); e.Next()) {
      const TopoDS_Edge& edge = TopoDS::Edge(e.Current());
      if (BRep_Tool::Degenerated(edge) || BRep_Tool::IsClosed(edge, face)) continue;
      double first = 0.0, last = 0.0;
      const Handle(Geom_Curve) c = BRep_Tool::Curve(edge, first, last);
      if (c.IsNull()) continue;
      GeomAPI_ProjectPointOnCurve project(x, c, first, last);
      if (project.NbPoints() == 0 || project.LowerDistance() > best) continue;
      best = project.LowerDistance();
      const gp_Pnt q = project.NearestPoint();
      near[i] = OnEdge{edges.FindIndex(edge), project.LowerDistanceParameter(),
                       Vec3(q.X(), q.Y(), q.Z())};
    }
  }
  // Keep only stretches long enough to run along the edge, not across it.
  std::vector<std::optional<OnEdge>> kept(n);
  const bool all = std::all_of(near.begin(), near.end(),
                               [&](const auto& o) { return o && o->edge == near.front()->edge; });
  if (closed && all) return near;
  std::size_t i = 0;
  // A closed curve's stretch may wrap round its start: begin after a gap.
  std::size_t start = 0;
  if (closed) {
    while (start < n && near[start]) ++start;
    if (start == n) start = 0;
  }
  while (i < n) {
    const std::size_t first = (start + i) % n;
    if (!near[first]) {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j + 1 < n && near[(start + j + 1) % n] &&
           near[(start + j + 1) % n]->edge == near[first]->edge) {
      ++j;
    }
    // Along the edge, not across it: a curve crossing the edge has all its
    // near points project onto the edge close to one point. And zigzagging
    // across it: a curve that only comes near an edge and stays on its face
    // is imprinted as it is (snapping it would join the edge at a grazing
    // angle, which leaves slivers of its own).
    // A stretch that crosses the edge and comes back (twice or more) is a
    // zigzag however short it is: snapped too.
    const double along = (near[(start + j) % n]->point - near[first]->point).norm();
    int crossings = 0;
    for (std::size_t k = i; k < j; ++k) {
      crossings += mapped[(start + k) % n].face != mapped[(start + k + 1) % n].face;
    }
    if ((along >= 3.0 * snap && crossings >= 1) || crossings >= 2) {
      for (std::size_t k = i; k <= j; ++k) kept[(start + k) % n] = near[(start + k) % n];
    }
    i = j + 1;
  }
  return kept;
}

// Whether `edge` is one of `face`'s edges.
bool bounds(const TopoDS_Face& face, const TopoDS_Edge& edge) {
  for (TopExp_Explorer e(face, TopAbs_EDGE); e.More(); e.Next()) {
    if (e.Current().IsSame(edge)) return true;
  }
  return false;
}

}  // namespace

CurveOnPart curve_on_part(const BrepPart& part, const TessellatedPart& mesh, const TriangleBvh& bvh,
                          const SmoothBoundary& curve, std::size_t index,
                          const DividedPart* divided) {
  const BrepPart::Impl& p = divided ? divided->part.impl() : part.impl();
  const std::string name = curve_name(curve, index);
  const double tolerance = 1e-7 * part.bounds().diagonal();
  CurveOnPart out;
  std::vector<Mapped> mapped = map_onto_faces(part, mesh, bvh, curve, name, divided);

  TopTools_IndexedDataMapOfShapeListOfShape edge_faces;
  TopExp::MapShapesAndAncestors(p.shape, TopAbs_EDGE, TopAbs_FACE, edge_faces);
  TopTools_IndexedMapOfShape edges;
  TopExp::MapShapes(p.shape, TopAbs_EDGE, edges);
  const bool closed = curve.traced.closed;
  const std::size_t n = mapped.size();
  std::vector<std::optional<OnEdge>> on_edge =
      stretches_on_edges(p, edges, mapped, closed, 0.5 * traced_edge_length(curve));
  // A point on an edge can only end or start a run on a face the edge bounds.
  const auto edge_of = [&](const OnEdge& o) { return TopoDS::Edge(edges(o.edge)); };
  const auto snapped = [&](std::size_t i) { return on_edge[i % n].has_value(); };
  if (closed && std::all_of(on_edge.begin(), on_edge.end(), [](const auto& o) { return o; })) {
    out.on_edges = true;  // the boundary is the part's own edges: nothing to imprint
    return out;
  }
  // A closed curve starts right after a change of face, the crossing of a
  // seam or the end of a stretch on an edge, so no run wraps round.
  const auto breaks = [&](const Mapped& x, const Mapped& y) {
    return x.face != y.face || crosses_seam(p, x, y);
  };
  std::size_t start = 0;
  bool any_snapped = false;
  if (closed) {
    for (std::size_t i = 0; i < n; ++i) {
      if (snapped(i) && !snapped(i + 1)) {
        start = (i + 1) % n;
        any_snapped = true;
        break;
      }
    }
    if (!any_snapped) {
      for (std::size_t i = 0; i < n; ++i) {
        if (breaks(mapped[i], mapped[(i + 1) % n])) {
          start = (i + 1) % n;
          break;
        }
      }
    }
  } else {
    any_snapped = std::any_of(on_edge.begin(), on_edge.end(), [](const auto& o) { return o; });
  }
  const std::size_t steps = closed ? n : n - 1;
  std::vector<Run> runs;
  std::optional<Run> run;
  bool crossed = any_snapped;
  // Starts a run on face `face` at a point on an edge, where the curve comes
  // off it.
  const auto run_from_edge = [&](const OnEdge& o, std::uint32_t face) {
    return Run{face, {uv_on(edge_of(o), face_of(p, face), o.t)}, {o.point}};
  };
  try {
    const std::size_t first = start % n;
    if (!snapped(first)) {
      if (closed && snapped(first + n - 1) &&
          bounds(face_of(p, mapped[first].face), edge_of(*on_edge[(first + n - 1) % n]))) {
        run = run_from_edge(*on_edge[(first + n - 1) % n], mapped[first].face);
        run->uv.push_back(mapped[first].uv);
        run->points.push_back(mapped[first].point);
      } else {
        run = Run{mapped[first].face, {mapped[first].uv}, {mapped[first].point}};
      }
    }
    for (std::size_t k = 0; k < steps; ++k) {
      const std::size_t ix = (start + k) % n, iy = (start + k + 1) % n;
      const Mapped& x = mapped[ix];
      const Mapped& y = mapped[iy];
      if (snapped(iy)) {
        // Onto an edge: the run ends where the curve reaches it.
        if (run) {
          const TopoDS_Edge e = edge_of(*on_edge[iy]);
          if (!bounds(face_of(p, run->face), e)) {
            throw TopologyError(name + " runs along an edge that face " +
                                std::to_string(run->face) + " does not reach");
          }
          run->uv.push_back(uv_on(e, face_of(p, run->face), on_edge[iy]->t));
          run->points.push_back(on_edge[iy]->point);
          runs.push_back(std::move(*run));
          run.reset();
        }
        continue;
      }
      if (!run) {
        // Off an edge onto face y's: the run starts on the edge.
        const OnEdge& o = *on_edge[ix];
        if (!bounds(face_of(p, y.face), edge_of(o))) {
          throw TopologyError(name + " leaves an edge into face " + std::to_string(y.face) +
                              ", which the edge does not bound");
        }
        run = run_from_edge(o, y.face);
        run->uv.push_back(y.uv);
        run->points.push_back(y.point);
        continue;
      }
      if (!breaks(x, y)) {
        run->uv.push_back(y.uv);
        run->points.push_back(y.point);
        continue;
      }
      const Crossing c =
          x.face == y.face ? cross_seam(p, x, y, name) : cross(p, edge_faces, x, y, name);
      run->uv.push_back(c.uv_a);
      run->points.push_back(c.point);
      runs.push_back(std::move(*run));
      run = Run{y.face, {c.uv_b, y.uv}, {c.point, y.point}};
      crossed = true;
    }
    if (run) {
      if (closed && crossed && !any_snapped) {
        // The last step crossed into the first run's face: that crossing is
        // where the first run begins.
        runs.front().uv.insert(runs.front().uv.begin(), run->uv.front());
        runs.front().points.insert(runs.front().points.begin(), run->points.front());
      } else {
        runs.push_back(std::move(*run));
      }
    }
    for (const Run& r : runs) {
      out.edges.push_back(edge_on_face(p, r, closed && !crossed, tolerance, name));
    }
  } catch (const Standard_Failure& e) {
    throw TopologyError(name +
                        ": OpenCASCADE failed putting it on the faces: " + e.GetMessageString());
  }
  return out;
}

}  // namespace shotpaint
