// Inside the B-rep translation units only: the solid a skin is cut out with.
#pragma once

#include <TopoDS_Shape.hxx>
#include <optional>

namespace shotpaint {

// The skin tool under a patch (a sewn shell of the part's faces, all of one
// material): the region between the patch and its offset `thickness` inward,
// closed by side walls along the patch's border. Nothing when no route gives
// a sound tool (see skin_tool.cpp). The patch's sub-shapes are the part's
// own: a route that fails leaves their tolerances as they were.
std::optional<TopoDS_Shape> skin_tool(const TopoDS_Shape& patch, double thickness,
                                      double diagonal);

}  // namespace shotpaint
