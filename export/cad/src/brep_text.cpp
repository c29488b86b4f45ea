#include "shotpaint/export/cad/brep_text.h"

#include <BRepTools.hxx>
#include <BRep_Builder.hxx>
#include <Standard_Failure.hxx>
#include <TopoDS_Shape.hxx>
#include <sstream>

#include "occt_console.h"
#include "occt_part.h"
#include "shotpaint/geometry/errors.h"

namespace shotpaint {
namespace {

std::string text_of(const TopoDS_Shape& shape) {
  std::ostringstream out;
  BRepTools::Write(shape, out);
  return out.str();
}

}  // namespace

BrepPart part_from_brep_text(const std::string& text) {
  const occt::MutedConsole quiet;
  TopoDS_Shape shape;
  BRep_Builder builder;
  std::istringstream in(text);
  try {
    BRepTools::Read(shape, in, builder);
  } catch (const Standard_Failure& e) {
    throw ParseError("BRep text", "text", std::string("not a BRep shape: ") + e.GetMessageString());
  }
  if (shape.IsNull()) throw ParseError("BRep text", "text", "not a BRep shape, or an empty one");
  return make_part(shape);
}

std::string brep_text_of(const BrepPart& part) { return text_of(part.impl().shape); }

std::string brep_text_of_solid(const BrepPart& part, std::size_t solid) {
  if (solid >= part.solid_count()) {
    throw InvalidInputError("solid " + std::to_string(solid) + " of a part with " +
                            std::to_string(part.solid_count()) + " solids");
  }
  return text_of(part.impl().solids(static_cast<int>(solid) + 1));
}

}  // namespace shotpaint
