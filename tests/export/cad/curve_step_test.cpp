#include "shotpaint/export/cad/curve_step.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <BRepAdaptor_Curve.hxx>
#include <BRep_Tool.hxx>
#include <GCPnts_AbscissaPoint.hxx>
#include <GeomAPI_ProjectPointOnCurve.hxx>
#include <Geom_Curve.hxx>
#include <IGESControl_Reader.hxx>
#include <STEPControl_Reader.hxx>
#include <TopExp.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS.hxx>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numbers>
#include <sstream>
#include <string>

#include "shotpaint/geometry/errors.h"

namespace shotpaint {
namespace {

namespace fs = std::filesystem;

struct Circle {
  Vec3 center;
  double radius;
};

// Circles lie in the plane z = center.z.
double distance_to_circle(const gp_Pnt& p, const Circle& circle) {
  const double dx = p.X() - circle.center.x(), dy = p.Y() - circle.center.y();
  const double dz = p.Z() - circle.center.z();
  return std::hypot(std::hypot(dx, dy) - circle.radius, dz);
}

std::vector<Vec3> arc_points(const Circle& circle, double from, double to, int count,
                             bool end_inclusive) {
  std::vector<Vec3> points;
  const int steps = end_inclusive ? count - 1 : count;
  for (int i = 0; i < count; ++i) {
    const double angle = from + (to - from) * i / steps;
    points.push_back(circle.center + circle.radius * Vec3(std::cos(angle), std::sin(angle), 0.0));
  }
  return points;
}

const Circle kLoop{Vec3(1.0, -2.0, 0.5), 10.0};
const Circle kArc{Vec3(-3.0, 4.0, 0.5), 4.0};

ExportCurve closed_circle(int samples = 64) {
  ExportCurve curve;
  curve.closed = true;
  curve.left = 1;
  curve.right = 2;
  curve.points = arc_points(kLoop, 0.0, 2.0 * std::numbers::pi, samples, false);
  return curve;
}

ExportCurve open_arc() {
  ExportCurve curve;
  curve.closed = false;
  curve.left = 0;
  curve.right = 3;
  curve.points = arc_points(kArc, 0.3, 2.3, 21, true);
  return curve;
}

fs::path fresh_folder(const std::string& name) {
  const fs::path folder = fs::path(SHOTPAINT_TEST_TMP) / ("curve_step_" + name);
  fs::remove_all(folder);
  fs::create_directories(folder);
  return folder;
}

std::size_t entry_count(const fs::path& folder) {
  return static_cast<std::size_t>(
      std::distance(fs::directory_iterator(folder), fs::directory_iterator()));
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

std::vector<TopoDS_Edge> read_edges(const fs::path& path, CurveCadFormat format) {
  TopoDS_Shape shape;
  if (format == CurveCadFormat::kStep) {
    STEPControl_Reader reader;
    EXPECT_EQ(reader.ReadFile(path.c_str()), IFSelect_RetDone);
    reader.TransferRoots();
    shape = reader.OneShape();
  } else {
    IGESControl_Reader reader;
    EXPECT_EQ(reader.ReadFile(path.c_str()), IFSelect_RetDone);
    reader.TransferRoots();
    shape = reader.OneShape();
  }
  TopTools_IndexedMapOfShape map;
  if (!shape.IsNull()) TopExp::MapShapes(shape, TopAbs_EDGE, map);
  std::vector<TopoDS_Edge> edges;
  for (int i = 1; i <= map.Extent(); ++i) edges.push_back(TopoDS::Edge(map(i)));
  return edges;
}

bool endpoints_meet(const TopoDS_Edge& edge) {
  const BRepAdaptor_Curve curve(edge);
  return curve.Value(curve.FirstParameter()).Distance(curve.Value(curve.LastParameter())) < 1e-7;
}

double max_distance_along(const TopoDS_Edge& edge, const Circle& circle) {
  const BRepAdaptor_Curve curve(edge);
  double worst = 0.0;
  const int samples = 1000;
  for (int i = 0; i <= samples; ++i) {
    const double t =
        curve.FirstParameter() + (curve.LastParameter() - curve.FirstParameter()) * i / samples;
    worst = std::max(worst, distance_to_circle(curve.Value(t), circle));
  }
  return worst;
}

// How far the input samples are from the read-back curve: zero for an interpolation.
double max_sample_gap(const TopoDS_Edge& edge, const std::vector<Vec3>& points) {
  double first = 0.0, last = 0.0;
  const Handle(Geom_Curve) curve = BRep_Tool::Curve(edge, first, last);
  double worst = 0.0;
  for (const auto& p : points) {
    GeomAPI_ProjectPointOnCurve projection(gp_Pnt(p.x(), p.y(), p.z()), curve, first, last);
    if (projection.NbPoints() == 0) return INFINITY;
    worst = std::max(worst, projection.LowerDistance());
  }
  return worst;
}

class CurveCad : public ::testing::TestWithParam<CurveCadFormat> {
 protected:
  CurveCadOptions options() const {
    CurveCadOptions o;
    o.format = GetParam();
    return o;
  }
  std::string extension() const { return GetParam() == CurveCadFormat::kStep ? ".step" : ".igs"; }
};

TEST_P(CurveCad, CircleAndArcReadBackAsTwoEdgesOnTheirCircles) {
  const fs::path folder = fresh_folder("roundtrip" + extension());
  const fs::path path = folder / ("curves" + extension());
  const ExportCurve loop = closed_circle();
  const ExportCurve arc = open_arc();
  write_curves_cad(path, {loop, arc}, options());
  EXPECT_EQ(entry_count(folder), 1u);

  const auto edges = read_edges(path, GetParam());
  ASSERT_EQ(edges.size(), 2u);
  const int closed_index = endpoints_meet(edges[0]) ? 0 : 1;
  const TopoDS_Edge& closed_edge = edges[closed_index];
  const TopoDS_Edge& open_edge = edges[1 - closed_index];
  ASSERT_TRUE(endpoints_meet(closed_edge));
  ASSERT_FALSE(endpoints_meet(open_edge));

  EXPECT_LT(max_distance_along(closed_edge, kLoop), 1e-4);
  EXPECT_LT(max_sample_gap(closed_edge, loop.points), 1e-6);
  // Once round, not a fragment of the loop nor twice round.
  EXPECT_NEAR(GCPnts_AbscissaPoint::Length(BRepAdaptor_Curve(closed_edge)),
              2.0 * std::numbers::pi * kLoop.radius, 1e-3);

  EXPECT_LT(max_distance_along(open_edge, kArc), 1e-4);
  EXPECT_LT(max_sample_gap(open_edge, arc.points), 1e-6);
  const BRepAdaptor_Curve open_curve(open_edge);
  const gp_Pnt a = open_curve.Value(open_curve.FirstParameter());
  const gp_Pnt b = open_curve.Value(open_curve.LastParameter());
  const gp_Pnt front(arc.points.front().x(), arc.points.front().y(), arc.points.front().z());
  const gp_Pnt back(arc.points.back().x(), arc.points.back().y(), arc.points.back().z());
  EXPECT_LT(std::min(a.Distance(front) + b.Distance(back), a.Distance(back) + b.Distance(front)),
            1e-6);
}

TEST_P(CurveCad, RepeatedAndNearDuplicatePointsAreMerged) {
  const fs::path path = fresh_folder("duplicates" + extension()) / ("dup" + extension());
  ExportCurve loop = closed_circle();
  loop.points.push_back(loop.points.front());  // closing point repeated
  loop.points.insert(loop.points.begin() + 10, loop.points[10] + Vec3(1e-9, 0, 0));
  ExportCurve arc = open_arc();
  arc.points.insert(arc.points.begin() + 5, arc.points[5]);
  write_curves_cad(path, {loop, arc}, options());

  const auto edges = read_edges(path, GetParam());
  ASSERT_EQ(edges.size(), 2u);
  EXPECT_NE(endpoints_meet(edges[0]), endpoints_meet(edges[1]));
  for (const auto& edge : edges) {
    EXPECT_LT(max_distance_along(edge, endpoints_meet(edge) ? kLoop : kArc), 1e-4);
  }
}

TEST_P(CurveCad, TooFewDistinctPointsThrowAndLeaveNoFile) {
  const fs::path folder = fresh_folder("invalid" + extension());
  const fs::path path = folder / ("bad" + extension());

  ExportCurve single;
  single.points = {Vec3(1, 2, 3)};
  EXPECT_THROW(write_curves_cad(path, {single}, options()), InvalidInputError);

  ExportCurve duplicates;
  duplicates.closed = true;
  duplicates.points = {Vec3(1, 1, 1), Vec3(1, 1, 1), Vec3(1, 1, 1 + 1e-9), Vec3(1, 1, 1)};
  EXPECT_THROW(write_curves_cad(path, {duplicates}, options()), InvalidInputError);
  duplicates.closed = false;
  EXPECT_THROW(write_curves_cad(path, {duplicates}, options()), InvalidInputError);

  ExportCurve segment_loop;  // two distinct points cannot make a periodic curve
  segment_loop.closed = true;
  segment_loop.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 0, 0)};
  EXPECT_THROW(write_curves_cad(path, {segment_loop}, options()), InvalidInputError);

  // A good curve before the bad one must not get a file written either.
  EXPECT_THROW(write_curves_cad(path, {closed_circle(), single}, options()), InvalidInputError);

  ExportCurve not_finite = open_arc();
  not_finite.points[3].x() = std::nan("");
  EXPECT_THROW(write_curves_cad(path, {not_finite}, options()), InvalidInputError);

  EXPECT_THROW(write_curves_cad(path, {}, options()), InvalidInputError);

  CurveCadOptions bad_tolerance = options();
  bad_tolerance.point_tolerance = 0.0;
  EXPECT_THROW(write_curves_cad(path, {open_arc()}, bad_tolerance), InvalidInputError);

  EXPECT_EQ(entry_count(folder), 0u);
}

TEST_P(CurveCad, WritesNothingToStdout) {
  const fs::path path = fresh_folder("quiet" + extension()) / ("q" + extension());
  ::testing::internal::CaptureStdout();
  write_curves_cad(path, {closed_circle(), open_arc()}, options());
  std::cout << std::flush;
  const std::string printed = ::testing::internal::GetCapturedStdout();
  EXPECT_EQ(printed, "");
  EXPECT_TRUE(fs::exists(path));
}

TEST_P(CurveCad, ErrorNamesTheCurve) {
  ExportCurve single;
  single.points = {Vec3(1, 2, 3)};
  single.left = 4;
  single.right = 7;
  try {
    write_curves_cad(fresh_folder("message" + extension()) / ("m" + extension()),
                     {open_arc(), single}, options());
    FAIL() << "no exception";
  } catch (const InvalidInputError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("curve 1"), std::string::npos) << message;
    EXPECT_NE(message.find("4/7"), std::string::npos) << message;
  }
}

TEST_P(CurveCad, UnwritableTargetsAreIoErrors) {
  const fs::path folder = fresh_folder("unwritable" + extension());
  EXPECT_THROW(write_curves_cad(folder / "missing" / ("c" + extension()), {open_arc()}, options()),
               IoError);

  const fs::path taken = folder / ("taken" + extension());
  fs::create_directories(taken / "inner");
  EXPECT_THROW(write_curves_cad(taken, {open_arc()}, options()), IoError);
  EXPECT_TRUE(fs::is_directory(taken / "inner"));
  EXPECT_EQ(entry_count(folder), 1u);
}

TEST_P(CurveCad, ReadOnlyFolderIsIoError) {
  if (::geteuid() == 0) GTEST_SKIP() << "root ignores folder permissions";
  const fs::path locked = fresh_folder("locked" + extension());
  fs::create_directory(locked);
  fs::permissions(locked, fs::perms::owner_read | fs::perms::owner_exec);
  EXPECT_THROW(write_curves_cad(locked / ("c" + extension()), {open_arc()}, options()), IoError);
  fs::permissions(locked, fs::perms::owner_all);
  EXPECT_EQ(entry_count(locked), 0u);
}

INSTANTIATE_TEST_SUITE_P(Formats, CurveCad,
                         ::testing::Values(CurveCadFormat::kStep, CurveCadFormat::kIges),
                         [](const ::testing::TestParamInfo<CurveCadFormat>& format) {
                           return format.param == CurveCadFormat::kStep ? "Step" : "Iges";
                         });

// Names are "c<index>m<left>m<right>" (IGES labels hold 8 characters).
TEST(CurveCadNames, StepAndIgesEntitiesCarryCurveNames) {
  const fs::path folder = fresh_folder("names");
  write_curves_cad(folder / "named.step", {closed_circle(), open_arc()});
  const std::string step = read_text(folder / "named.step");
  EXPECT_NE(step.find("'c0m1m2'"), std::string::npos);
  EXPECT_NE(step.find("'c1m0m3'"), std::string::npos);

  CurveCadOptions iges;
  iges.format = CurveCadFormat::kIges;
  write_curves_cad(folder / "named.igs", {closed_circle(), open_arc()}, iges);
  // The label is field 18 of a directory entry's second line: columns 57-64.
  int labelled = 0;
  std::istringstream lines(read_text(folder / "named.igs"));
  std::string line;
  while (std::getline(lines, line)) {
    if (line.size() >= 73 && line[72] == 'D') {
      const std::string label = line.substr(56, 8);
      if (label.find("c0m1m2") == 0 || label.find("c1m0m3") == 0) ++labelled;
    }
  }
  EXPECT_EQ(labelled, 2);
}

}  // namespace
}  // namespace shotpaint
