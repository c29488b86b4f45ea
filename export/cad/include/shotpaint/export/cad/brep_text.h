// A part as BRep text: the form FreeCAD's Part module exchanges shapes in
// (Shape.exportBrepToString / Part.Shape().importBrepFromString), so the
// workbench hands solids across without files.
#pragma once

#include <cstddef>
#include <string>

#include "shotpaint/export/cad/brep_part.h"

namespace shotpaint {

// Throws ParseError("BRep text", ...) when the text is not a BRep shape or
// holds no shape.
BrepPart part_from_brep_text(const std::string& text);

// The whole part's shape as BRep text.
std::string brep_text_of(const BrepPart& part);

// One solid (0-based, in the part's order) as BRep text; throws
// InvalidInputError for an index past the solids.
std::string brep_text_of_solid(const BrepPart& part, std::size_t solid);

}  // namespace shotpaint
