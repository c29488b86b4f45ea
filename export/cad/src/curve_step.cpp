// The only translation unit of the curve export that sees OpenCASCADE. Keep it
// free of CGAL: their `Handle` macros clash.
#include "shotpaint/export/cad/curve_step.h"

#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRep_Builder.hxx>
#include <GeomAPI_Interpolate.hxx>
#include <Geom_BSplineCurve.hxx>
#include <IGESControl_Writer.hxx>
#include <IGESData_IGESEntity.hxx>
#include <STEPControl_Writer.hxx>
#include <Standard_Failure.hxx>
#include <StepRepr_RepresentationItem.hxx>
#include <TColgp_HArray1OfPnt.hxx>
#include <TCollection_HAsciiString.hxx>
#include <TopoDS_Compound.hxx>
#include <TopoDS_Edge.hxx>
#include <TransferBRep.hxx>
#include <TransferBRep_ShapeMapper.hxx>
#include <Transfer_FinderProcess.hxx>
#include <XSControl_TransferWriter.hxx>
#include <XSControl_WorkSession.hxx>
#include <cmath>
#include <string>
#include <utility>

#include "occt_console.h"
#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/io/atomic_file.h"

namespace shotpaint {
namespace {

std::string curve_label(std::size_t index, const ExportCurve& curve) {
  return "curve " + std::to_string(index) + " (materials " + std::to_string(int{curve.left}) + "/" +
         std::to_string(int{curve.right}) + ")";
}

// Entity names end up in CAD trees; IGES labels hold 8 characters, so keep it short.
std::string edge_name(std::size_t index, const ExportCurve& curve) {
  return "c" + std::to_string(index) + "m" + std::to_string(int{curve.left}) + "m" +
         std::to_string(int{curve.right});
}

// GeomAPI_Interpolate throws on consecutive points within its tolerance, and a
// periodic interpolation also compares the last point with the first. Merging
// them here turns the thrown exception into a rule we can state.
std::vector<gp_Pnt> distinct_points(const ExportCurve& curve, double tolerance) {
  std::vector<gp_Pnt> kept;
  kept.reserve(curve.points.size());
  for (const auto& p : curve.points) {
    const gp_Pnt point(p.x(), p.y(), p.z());
    if (kept.empty() || kept.back().Distance(point) > tolerance) kept.push_back(point);
  }
  if (curve.closed) {
    while (kept.size() > 1 && kept.back().Distance(kept.front()) <= tolerance) kept.pop_back();
  }
  return kept;
}

TopoDS_Edge interpolated_edge(std::size_t index, const ExportCurve& curve, double tolerance) {
  for (const auto& p : curve.points) {
    if (!p.allFinite())
      throw InvalidInputError(curve_label(index, curve) + " has a non-finite point");
  }
  const std::vector<gp_Pnt> points = distinct_points(curve, tolerance);
  const std::size_t needed = curve.closed ? 3 : 2;
  if (points.size() < needed) {
    throw InvalidInputError(curve_label(index, curve) + " has " + std::to_string(points.size()) +
                            " distinct points; a " + (curve.closed ? "closed" : "open") +
                            " curve needs at least " + std::to_string(needed));
  }
  Handle(TColgp_HArray1OfPnt) array = new TColgp_HArray1OfPnt(1, static_cast<int>(points.size()));
  for (std::size_t i = 0; i < points.size(); ++i)
    array->SetValue(static_cast<int>(i) + 1, points[i]);
  try {
    GeomAPI_Interpolate interpolate(array, curve.closed ? Standard_True : Standard_False,
                                    tolerance);
    interpolate.Perform();
    if (!interpolate.IsDone()) {
      throw InvalidInputError(curve_label(index, curve) + ": B-spline interpolation failed");
    }
    BRepBuilderAPI_MakeEdge make_edge(interpolate.Curve());
    if (!make_edge.IsDone()) {
      throw InvalidInputError(curve_label(index, curve) + ": cannot make an edge of its B-spline");
    }
    return make_edge.Edge();
  } catch (const Standard_Failure& failure) {
    throw InvalidInputError(curve_label(index, curve) +
                            ": OpenCASCADE: " + failure.GetMessageString());
  }
}

// The translators keep a map from our shapes to the entities they made; names
// go on those entities. A shape the translator folded away simply stays unnamed.
void name_step_entities(STEPControl_Writer& writer, const std::vector<TopoDS_Edge>& edges,
                        const std::vector<ExportCurve>& curves) {
  const Handle(Transfer_FinderProcess) process = writer.WS()->TransferWriter()->FinderProcess();
  for (std::size_t i = 0; i < edges.size(); ++i) {
    Handle(StepRepr_RepresentationItem) item;
    if (process->FindTypedTransient(TransferBRep::ShapeMapper(process, edges[i]),
                                    STANDARD_TYPE(StepRepr_RepresentationItem), item)) {
      item->SetName(new TCollection_HAsciiString(edge_name(i, curves[i]).c_str()));
    }
  }
}

void name_iges_entities(IGESControl_Writer& writer, const std::vector<TopoDS_Edge>& edges,
                        const std::vector<ExportCurve>& curves) {
  const Handle(Transfer_FinderProcess)& process = writer.TransferProcess();
  for (std::size_t i = 0; i < edges.size(); ++i) {
    Handle(IGESData_IGESEntity) entity;
    if (process->FindTypedTransient(TransferBRep::ShapeMapper(process, edges[i]),
                                    STANDARD_TYPE(IGESData_IGESEntity), entity)) {
      entity->SetLabel(new TCollection_HAsciiString(edge_name(i, curves[i]).c_str()));
    }
  }
}

void write_step(const std::filesystem::path& target, const std::filesystem::path& temporary,
                const TopoDS_Compound& compound, const std::vector<TopoDS_Edge>& edges,
                const std::vector<ExportCurve>& curves) {
  STEPControl_Writer writer;
  if (writer.Transfer(compound, STEPControl_AsIs) != IFSelect_RetDone) {
    throw IoError(target.string() + ": OpenCASCADE could not translate the curves to STEP");
  }
  name_step_entities(writer, edges, curves);
  if (writer.Write(temporary.c_str()) != IFSelect_RetDone) {
    throw IoError(target.string() + ": cannot write STEP file");
  }
}

void write_iges(const std::filesystem::path& target, const std::filesystem::path& temporary,
                const TopoDS_Compound& compound, const std::vector<TopoDS_Edge>& edges,
                const std::vector<ExportCurve>& curves) {
  IGESControl_Writer writer("MM", 0);
  if (!writer.AddShape(compound)) {
    throw IoError(target.string() + ": OpenCASCADE could not translate the curves to IGES");
  }
  name_iges_entities(writer, edges, curves);
  writer.ComputeModel();
  if (!writer.Write(temporary.c_str())) throw IoError(target.string() + ": cannot write IGES file");
}

}  // namespace

void write_curves_cad(const std::filesystem::path& path, const std::vector<ExportCurve>& curves,
                      const CurveCadOptions& options) {
  if (!(options.point_tolerance > 0.0) || !std::isfinite(options.point_tolerance)) {
    throw InvalidInputError("point_tolerance must be positive and finite, got " +
                            std::to_string(options.point_tolerance));
  }
  if (curves.empty()) throw InvalidInputError(path.string() + ": no curves to write");
  // Every curve is built before the file is opened, so bad input leaves nothing behind.
  std::vector<TopoDS_Edge> edges;
  edges.reserve(curves.size());
  for (std::size_t i = 0; i < curves.size(); ++i) {
    edges.push_back(interpolated_edge(i, curves[i], options.point_tolerance));
  }
  TopoDS_Compound compound;
  BRep_Builder builder;
  builder.MakeCompound(compound);
  for (const auto& edge : edges) builder.Add(compound, edge);

  write_file_atomically(path, [&](const std::filesystem::path& temporary) {
    const occt::MutedConsole muted;
    try {
      if (options.format == CurveCadFormat::kStep) {
        write_step(path, temporary, compound, edges, curves);
      } else {
        write_iges(path, temporary, compound, edges, curves);
      }
    } catch (const Standard_Failure& failure) {
      throw IoError(path.string() + ": OpenCASCADE: " + failure.GetMessageString());
    }
  });
}

}  // namespace shotpaint
