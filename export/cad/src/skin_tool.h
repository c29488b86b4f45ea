// Inside the B-rep translation units only: the solid a skin is cut out with.
#pragma once

#include <TopoDS_Shape.hxx>
#include <gp_Pnt.hxx>
#include <optional>
#include <vector>

namespace shotpaint {

// The skin tool under a patch (a sewn shell of the part's faces, all of one
// material): the region between the patch and its offset `thickness` inward,
// closed by side walls along the patch's border. Nothing when no route gives
// a sound tool (see skin_tool.cpp). The patch's sub-shapes are the part's
// own: a route that fails leaves their tolerances as they were.
std::optional<TopoDS_Shape> skin_tool(const TopoDS_Shape& patch, double thickness,
                                      double diagonal);

// skin_tool's last route on its own: a nearly flat patch (every normal
// within 25 degrees of the area-weighted mean) swept inward along its mean
// normal by `thickness`, one prism per face, fused; null when the patch is
// more curved than that or a prism fails.
TopoDS_Shape swept_slab(const TopoDS_Shape& patch, double thickness);

// Where the faces (a solid's, oriented outward) curve most tightly outward:
// the least radius of convex curvature over a grid of points on each face,
// and a point there. An offset inward by that radius or more folds (a skin
// thicker than a fillet's radius under it). Nothing when no face is convex.
struct ConvexCurve {
  double radius = 0.0;
  gp_Pnt where;
};
std::optional<ConvexCurve> tightest_convex_curve(const std::vector<TopoDS_Shape>& faces);

}  // namespace shotpaint
