// Inside the B-rep translation units only: the OCCT side of BrepPart. Never
// include this next to CGAL (their `Handle` macros clash).
#pragma once

#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS_Shape.hxx>
#include <optional>
#include <vector>

#include "shotpaint/export/cad/brep_part.h"

namespace shotpaint {

struct BrepPart::Impl {
  TopoDS_Shape shape;
  TopTools_IndexedMapOfShape faces;             // 1-based, as OCCT's maps are
  TopTools_IndexedMapOfShape solids;            // 1-based
  std::vector<BrepBodyInfo> bodies;             // one per solid, same order
  std::vector<std::optional<Rgb>> face_colors;  // one per face, 0-based
  mutable std::optional<Box3> bounds;           // computed once, on first use

  // Fills the maps from `shape` and gives every solid and face an entry.
  void index();
};

// A part around a shape built in code (no names or colours yet).
BrepPart make_part(const TopoDS_Shape& shape);

// A part whose solids are `solids`, in order, each with its info (the sizes
// must match; InvalidInputError otherwise). Splits return their bodies so.
BrepPart make_bodies(const std::vector<TopoDS_Shape>& solids, std::vector<BrepBodyInfo> info);

}  // namespace shotpaint
