#include "skin_tool.h"

#include <gtest/gtest.h>

#include <BRepAlgoAPI_Common.hxx>
#include <BRepBuilderAPI_Sewing.hxx>
#include <BRepCheck_Analyzer.hxx>
#include <BRepAlgoAPI_Cut.hxx>
#include <BRepFilletAPI_MakeFillet.hxx>
#include <BRepPrimAPI_MakeBox.hxx>
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <TopExp.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <BRep_Tool.hxx>
#include <ShapeAnalysis_ShapeTolerance.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>

#include "body_checks.h"

namespace shotpaint {
namespace {

// The faces of `box` whose outward normal is +z (top) or -y (front).
TopoDS_Shape top_and_front(const TopoDS_Shape& box) {
  BRepBuilderAPI_Sewing sewing(1e-6);
  for (TopExp_Explorer e(box, TopAbs_FACE); e.More(); e.Next()) {
    const TopoDS_Face& f = TopoDS::Face(e.Current());
    gp_Pnt p;
    gp_Vec du, dv;
    BRep_Tool::Surface(f)->D1(0.0, 0.0, p, du, dv);
    gp_Vec n = du.Crossed(dv);
    if (f.Orientation() == TopAbs_REVERSED) n.Reverse();
    n.Normalize();
    if (n.Z() > 0.99 || n.Y() < -0.99) sewing.Add(f);
  }
  sewing.Perform();
  return sewing.SewedShape();
}

TEST(SkinTool, APatchAcrossASharpEdgeGivesOneSkinUnderBothFaces) {
  // Two faces of a 10 mm cube meeting at a right-angled edge: the simple
  // offset of the pair is not a skin there. The tool is the L-shaped
  // region 1 mm under both faces: 100 + 100 - 10 mm^3, all inside the box.
  const TopoDS_Shape box = BRepPrimAPI_MakeBox(10.0, 10.0, 10.0).Shape();
  const TopoDS_Shape patch = top_and_front(box);
  const double widest_before = ShapeAnalysis_ShapeTolerance().Tolerance(patch, 1);
  const std::optional<TopoDS_Shape> tool = skin_tool(patch, 1.0, 17.3);
  ASSERT_TRUE(tool.has_value());
  EXPECT_TRUE(BRepCheck_Analyzer(*tool).IsValid());
  EXPECT_LT(ShapeAnalysis_ShapeTolerance().Tolerance(*tool, 1), 1e-3);
  EXPECT_NEAR(accurate_volume(*tool), 190.0, 1e-6 * 190.0);
  BRepAlgoAPI_Common inside(box, *tool);
  ASSERT_FALSE(inside.HasErrors());
  EXPECT_NEAR(accurate_volume(inside.Shape()), 190.0, 1e-6 * 190.0);
  // Routes that failed put the part's own tolerances back.
  EXPECT_LE(ShapeAnalysis_ShapeTolerance().Tolerance(patch, 1), std::max(widest_before, 1e-3));
}

TEST(SkinTool, ASmoothPatchIsItsSimpleOffset) {
  const TopoDS_Shape box = BRepPrimAPI_MakeBox(10.0, 10.0, 10.0).Shape();
  for (TopExp_Explorer e(box, TopAbs_FACE); e.More(); e.Next()) {
    const std::optional<TopoDS_Shape> tool = skin_tool(e.Current(), 0.5, 17.3);
    ASSERT_TRUE(tool.has_value());
    EXPECT_NEAR(accurate_volume(*tool), 50.0, 1e-6 * 50.0);
  }
}

TEST(SkinTool, ASkinThickerThanThePatchIsWideIsStillASlab) {
  // A thickness the part cannot hold is the split's to refuse (the bodies'
  // checks); the tool itself is whatever lies under the patch.
  const TopoDS_Shape box = BRepPrimAPI_MakeBox(10.0, 10.0, 10.0).Shape();
  TopExp_Explorer e(box, TopAbs_FACE);
  const std::optional<TopoDS_Shape> tool = skin_tool(e.Current(), 20.0, 17.3);
  ASSERT_TRUE(tool.has_value());
  EXPECT_NEAR(accurate_volume(*tool), 2000.0, 1e-6 * 2000.0);
}

std::vector<TopoDS_Shape> faces_of(const TopoDS_Shape& shape) {
  std::vector<TopoDS_Shape> out;
  for (TopExp_Explorer e(shape, TopAbs_FACE); e.More(); e.Next()) out.push_back(e.Current());
  return out;
}

TEST(TightestConvexCurve, IsAFilletsRadiusAndNeverAHolesOrAPlanes) {
  // A cylinder's side curves outward with its radius; its ends not at all.
  const auto cylinder = tightest_convex_curve(faces_of(BRepPrimAPI_MakeCylinder(5.0, 20.0).Shape()));
  ASSERT_TRUE(cylinder.has_value());
  EXPECT_NEAR(cylinder->radius, 5.0, 1e-9);
  EXPECT_NEAR(std::hypot(cylinder->where.X(), cylinder->where.Y()), 5.0, 1e-9);
  // A box with a round hole through it: the hole's wall curves inward.
  const TopoDS_Shape box = BRepPrimAPI_MakeBox(20.0, 20.0, 10.0).Shape();
  const TopoDS_Shape drilled =
      BRepAlgoAPI_Cut(box, BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(10, 10, -1), gp::DZ()), 3.0, 12.0))
          .Shape();
  EXPECT_EQ(faces_of(drilled).size(), 7u);
  EXPECT_FALSE(tightest_convex_curve(faces_of(drilled)).has_value());
  // The same box with one edge filleted at 1.5: the fillet is the tightest.
  BRepFilletAPI_MakeFillet fillet(box);
  TopTools_IndexedMapOfShape edges;
  TopExp::MapShapes(box, TopAbs_EDGE, edges);
  fillet.Add(1.5, TopoDS::Edge(edges(1)));
  const auto rounded = tightest_convex_curve(faces_of(fillet.Shape()));
  ASSERT_TRUE(rounded.has_value());
  EXPECT_NEAR(rounded->radius, 1.5, 1e-9);
}

TEST(SweptSlab, AFlatPatchIsSweptInwardAlongItsNormalAndACurvedOneIsNot) {
  const TopoDS_Shape box = BRepPrimAPI_MakeBox(10.0, 10.0, 10.0).Shape();
  const TopoDS_Shape patch = top_and_front(box);  // two faces at right angles
  EXPECT_TRUE(swept_slab(patch, 1.0).IsNull());
  for (TopExp_Explorer e(box, TopAbs_FACE); e.More(); e.Next()) {
    const TopoDS_Shape slab = swept_slab(e.Current(), 0.5);
    ASSERT_FALSE(slab.IsNull());
    EXPECT_TRUE(BRepCheck_Analyzer(slab).IsValid());
    EXPECT_NEAR(accurate_volume(slab), 50.0, 1e-9 * 50.0);
    BRepAlgoAPI_Common inside(box, slab);  // inward: all of it inside the box
    ASSERT_FALSE(inside.HasErrors());
    EXPECT_NEAR(accurate_volume(inside.Shape()), 50.0, 1e-6 * 50.0);
  }
  // Half a cylinder's side turns its normal through 180 degrees.
  BRepPrimAPI_MakeCylinder half(5.0, 20.0, M_PI);
  EXPECT_TRUE(swept_slab(half.Cylinder().LateralFace(), 0.5).IsNull());
}

}  // namespace
}  // namespace shotpaint
