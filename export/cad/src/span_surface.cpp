#include "span_surface.h"

#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_MakeWire.hxx>
#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <gp_Circ.hxx>
#include <Geom_BezierSurface.hxx>
#include <TColgp_Array2OfPnt.hxx>
#include <Geom_Plane.hxx>
#include <Precision.hxx>
#include <Standard_Failure.hxx>
#include <TopoDS_Wire.hxx>
#include <algorithm>
#include <cmath>
#include <limits>
#include <cstdio>
#include <string>

#include "shotpaint/geometry/errors.h"
#include "split_pieces.h"

namespace shotpaint {
namespace {

// A loop within this share of its size of its mean plane is cut by that
// plane.
constexpr double kFlatShare = 0.02;
// How far past the loop a span reaches, as a share of the loop's size.
constexpr double kReachShare = 0.15;
// Open curves whose ends lie within this share of the part's size of each
// other meet at one junction.
constexpr double kJoinShare = 1e-2;
// A loop the fitted surface misses by more than this share of its size is
// too twisted to span.
constexpr double kLeastFitShare = 0.25;

// The fit's penalty on its coefficients, per loop point.
constexpr double kRidge = 1e-2;

gp_Pnt pnt(const Vec3& x) { return gp_Pnt(x.x(), x.y(), x.z()); }

struct MeanPlane {
  Vec3 centre, normal, u, v;  // u, v: the plane's axes, u along the loop's longest spread
  double deviation = 0.0;  // farthest point from it
  double radius = 0.0;     // farthest point from the centre, in the plane
};

MeanPlane mean_plane(const std::vector<Vec3>& loop) {
  MeanPlane p;
  p.centre = Vec3::Zero();
  for (const Vec3& x : loop) p.centre += x;
  p.centre /= double(loop.size());
  Eigen::Matrix3d spread = Eigen::Matrix3d::Zero();
  for (const Vec3& x : loop) spread += (x - p.centre) * (x - p.centre).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solve(spread);
  p.normal = solve.eigenvectors().col(0).normalized();
  p.v = solve.eigenvectors().col(1).normalized();
  p.u = solve.eigenvectors().col(2).normalized();
  for (const Vec3& x : loop) {
    const double off = (x - p.centre).dot(p.normal);
    p.deviation = std::max(p.deviation, std::abs(off));
    p.radius = std::max(p.radius, (x - p.centre - off * p.normal).norm());
  }
  return p;
}

TopoDS_Face disc(const MeanPlane& p) {
  const gp_Ax2 axes(pnt(p.centre), gp_Dir(p.normal.x(), p.normal.y(), p.normal.z()));
  const double r = (1.0 + kReachShare) * p.radius;
  const TopoDS_Wire rim = BRepBuilderAPI_MakeWire(BRepBuilderAPI_MakeEdge(gp_Circ(axes, r))).Wire();
  return BRepBuilderAPI_MakeFace(rim, /*OnlyPlane=*/Standard_True).Face();
}

// The loop's heights over its mean plane, fitted by a quadratic in the
// plane's coordinates (least squares), as a Bezier patch reaching past the
// loop: smooth by construction, never bulging away from the loop as a thin
// plate through its points did (a span of 2514 mm^2 across a loop round a
// cylinder of radius 10). It passes the loop within `fit` (set here), which
// is how ragged the loop is.
TopoDS_Face quadratic_patch(const std::vector<Vec3>& loop, const MeanPlane& p, double* fit) {
  const auto n = static_cast<Eigen::Index>(loop.size());
  Eigen::MatrixXd terms = Eigen::MatrixXd::Zero(n + 5, 6);
  Eigen::VectorXd heights = Eigen::VectorXd::Zero(n + 5);
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const Vec3 d = loop[i] - p.centre;
    const double u = d.dot(p.u) / p.radius, v = d.dot(p.v) / p.radius;
    const auto row = static_cast<Eigen::Index>(i);
    terms.row(row) << 1.0, u, v, u * u, u * v, v * v;
    heights(row) = d.dot(p.normal);
  }
  // On a round loop u^2 + v^2 is nearly constant, so the fit barely sees
  // one mix of the constant and the squares: unchecked it took coefficients
  // of 646 (the patch diving a metre inside a loop of radius 10). A small
  // penalty on every coefficient but the constant (in the loop's own scale)
  // keeps them to what the loop's shape needs.
  for (Eigen::Index j = 1; j < 6; ++j) terms(n + j - 1, j) = std::sqrt(kRidge * double(n));
  const Eigen::VectorXd k = terms.colPivHouseholderQr().solve(heights);
  *fit = (terms.topRows(n) * k - heights.head(n)).cwiseAbs().maxCoeff();
  const auto height = [&](double u, double v) {
    u /= p.radius, v /= p.radius;
    return k(0) + k(1) * u + k(2) * v + k(3) * u * u + k(4) * u * v + k(5) * v * v;
  };
  // The patch is quadratic in u and in v over the square [-reach, reach]^2:
  // a Bezier patch of degree 2 whose poles follow from its values at the
  // square's corners, edge middles and centre (the middle pole of a
  // quadratic through f0, f1, f2 at -1, 0, 1 is 2 f1 - (f0 + f2) / 2).
  const double reach = (1.0 + kReachShare) * p.radius;
  Vec3 value[3][3];
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const double u = (i - 1) * reach, v = (j - 1) * reach;
      value[i][j] = p.centre + u * p.u + v * p.v + height(u, v) * p.normal;
    }
  }
  const auto middle = [](const Vec3& a, const Vec3& b, const Vec3& c) {
    return Vec3(2.0 * b - 0.5 * (a + c));
  };
  Vec3 along_u[3][3];
  for (int j = 0; j < 3; ++j) {
    along_u[0][j] = value[0][j];
    along_u[1][j] = middle(value[0][j], value[1][j], value[2][j]);
    along_u[2][j] = value[2][j];
  }
  TColgp_Array2OfPnt poles(1, 3, 1, 3);
  for (int i = 0; i < 3; ++i) {
    poles.SetValue(i + 1, 1, pnt(along_u[i][0]));
    poles.SetValue(i + 1, 2, pnt(middle(along_u[i][0], along_u[i][1], along_u[i][2])));
    poles.SetValue(i + 1, 3, pnt(along_u[i][2]));
  }
  BRepBuilderAPI_MakeFace face(Handle(Geom_Surface)(new Geom_BezierSurface(poles)),
                               Precision::Confusion());
  return face.IsDone() ? face.Face() : TopoDS_Face();
}

}  // namespace

std::vector<std::vector<Vec3>> region_loops(const std::vector<SmoothBoundary>& curves,
                                            const std::vector<std::vector<Vec3>>& on_part,
                                            Material m, double diagonal,
                                            std::vector<int>* closed_curve) {
  std::vector<std::vector<Vec3>> loops;
  const auto add = [&](std::vector<Vec3> loop, int curve) {
    loops.push_back(std::move(loop));
    if (closed_curve) closed_curve->push_back(curve);
  };
  // The region's open curves, each walked with the region on its left.
  std::vector<std::vector<Vec3>> pieces;
  for (std::size_t i = 0; i < curves.size(); ++i) {
    const BoundaryCurve& t = curves[i].traced;
    if (t.left != m && t.right != m) continue;
    if (t.closed) {
      add(on_part[i], static_cast<int>(i));
      continue;
    }
    pieces.push_back(on_part[i]);
    if (t.left != m) std::reverse(pieces.back().begin(), pieces.back().end());
  }
  const double join = kJoinShare * diagonal;
  std::vector<bool> used(pieces.size(), false);
  for (std::size_t first = 0; first < pieces.size(); ++first) {
    if (used[first]) continue;
    used[first] = true;
    std::vector<Vec3> loop = pieces[first];
    for (;;) {
      const Vec3 end = loop.back();
      std::size_t next = pieces.size();
      double nearest = join;
      for (std::size_t k = 0; k < pieces.size(); ++k) {
        const double d = (pieces[k].front() - end).norm();
        if (!used[k] && d <= nearest) nearest = d, next = k;
      }
      if (next == pieces.size()) {
        if ((end - loop.front()).norm() <= join) break;  // back where it began
        throw TopologyError("split: the border of the region of material " + std::to_string(m) +
                            " does not close into loops (a curve ends where none goes on)");
      }
      used[next] = true;
      loop.insert(loop.end(), pieces[next].begin(), pieces[next].end());
    }
    add(std::move(loop), -1);
  }
  return loops;
}

TopoDS_Face span_face(const std::vector<Vec3>& loop, const std::string& name) {
  if (loop.size() < 3) throw TopologyError("split: " + name + " is too short to span");
  const MeanPlane p = mean_plane(loop);
  TopoDS_Face face;
  double fit = 0.0;
  try {
    face = p.deviation <= kFlatShare * p.radius ? disc(p) : quadratic_patch(loop, p, &fit);
  } catch (const Standard_Failure&) {
  }
  if (face.IsNull() || fit > kLeastFitShare * p.radius) {
    throw TopologyError("split: no smooth surface spans " + name +
                        " (it winds too far out of any one; it strays " + number(fit) +
                        " from the best); cut with a sweep (--surface sweep) or use skin mode");
  }
  return face;
}

}  // namespace shotpaint
