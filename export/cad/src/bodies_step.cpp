// Bodies through an XCAF document, so that names, colours and materials reach
// the file by the translators' own routes (the ones FreeCAD and other CAD
// readers look for) instead of entities we would assemble by hand.
#include "shotpaint/export/cad/bodies_step.h"

#include <IGESCAFControl_Writer.hxx>
#include <IGESControl_Controller.hxx>
#include <Interface_Static.hxx>
#include <Quantity_Color.hxx>
#include <STEPCAFControl_Controller.hxx>
#include <STEPCAFControl_Writer.hxx>
#include <Standard_Failure.hxx>
#include <TCollection_AsciiString.hxx>
#include <TCollection_ExtendedString.hxx>
#include <TCollection_HAsciiString.hxx>
#include <TDF_Label.hxx>
#include <TDataStd_Name.hxx>
#include <TDocStd_Document.hxx>
#include <XCAFApp_Application.hxx>
#include <XCAFDoc_ColorTool.hxx>
#include <XCAFDoc_DocumentTool.hxx>
#include <XCAFDoc_MaterialTool.hxx>
#include <XCAFDoc_ShapeTool.hxx>
#include <string>

#include "edge_curve_segments.h"
#include "occt_console.h"
#include "occt_part.h"
#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/io/atomic_file.h"

namespace shotpaint {
namespace {

// The translators read their settings from process-wide statics; we change
// one for our file only and hand the caller's value back afterwards.
class ScopedStatic {
 public:
  ScopedStatic(const char* name, const char* value) : name_(name) {
    if (const char* old = Interface_Static::CVal(name)) saved_ = old;
    Interface_Static::SetCVal(name, value);
  }
  ~ScopedStatic() {
    if (!saved_.empty()) Interface_Static::SetCVal(name_, saved_.c_str());
  }
  ScopedStatic(const ScopedStatic&) = delete;
  ScopedStatic& operator=(const ScopedStatic&) = delete;

 private:
  const char* name_;
  std::string saved_;
};

class XcafDocument {
 public:
  XcafDocument() : app_(XCAFApp_Application::GetApplication()) {
    app_->NewDocument("MDTV-XCAF", doc_);
  }
  ~XcafDocument() { app_->Close(doc_); }
  XcafDocument(const XcafDocument&) = delete;
  XcafDocument& operator=(const XcafDocument&) = delete;
  const Handle(TDocStd_Document) & get() const { return doc_; }

 private:
  Handle(XCAFApp_Application) app_;
  Handle(TDocStd_Document) doc_;
};

std::optional<Rgb> display_color(const BrepBodyInfo& info) {
  if (info.color) return info.color;
  if (info.material) {
    const auto& c = info.material->rgb;
    return Rgb{c[0] / 255.0, c[1] / 255.0, c[2] / 255.0};
  }
  return std::nullopt;
}

// Quantity_Color throws on components outside [0, 1]; saying which body is
// wrong, before any file is opened, is the clearer failure.
void require_valid_colors(const std::filesystem::path& path, const BrepPart::Impl& part) {
  for (std::size_t i = 0; i < part.bodies.size(); ++i) {
    const auto& c = part.bodies[i].color;
    const auto ok = [](double v) { return v >= 0.0 && v <= 1.0; };  // false for NaN
    if (c && !(ok(c->r) && ok(c->g) && ok(c->b))) {
      throw InvalidInputError(path.string() + ": body " + std::to_string(i + 1) + " (" +
                              part.bodies[i].name +
                              ") has a colour outside [0, 1]: " + std::to_string(c->r) + ", " +
                              std::to_string(c->g) + ", " + std::to_string(c->b));
    }
  }
}

// CAD trees list bodies by name; an unnamed one still gets a distinct label.
std::string body_name(const BrepBodyInfo& info, int index) {
  return info.name.empty() ? "body " + std::to_string(index) : info.name;
}

void fill_document(const Handle(TDocStd_Document) & doc, const BrepPart::Impl& part) {
  const Handle(XCAFDoc_ShapeTool) shapes = XCAFDoc_DocumentTool::ShapeTool(doc->Main());
  const Handle(XCAFDoc_ColorTool) colors = XCAFDoc_DocumentTool::ColorTool(doc->Main());
  const Handle(XCAFDoc_MaterialTool) materials = XCAFDoc_DocumentTool::MaterialTool(doc->Main());
  for (int s = 1; s <= part.solids.Extent(); ++s) {
    const BrepBodyInfo& info = part.bodies[static_cast<std::size_t>(s - 1)];
    const TDF_Label label =
        shapes->AddShape(with_edge_curve_segments(part.solids(s)), Standard_False);
    TDataStd_Name::Set(label,
                       TCollection_ExtendedString(body_name(info, s).c_str(), Standard_True));
    if (const auto c = display_color(info)) {
      // Display colours are sRGB. OCCT 7.6 keeps colours linear and its STEP
      // and IGES writers encode them as sRGB, so saying sRGB here puts our very
      // numbers in the file, which is how FreeCAD (and OCCT's viewer) read them.
      const Quantity_Color color(c->r, c->g, c->b, Quantity_TOC_sRGB);
      colors->SetColor(label, color, XCAFDoc_ColorGen);
      colors->SetColor(label, color, XCAFDoc_ColorSurf);
    }
    if (info.material) {
      // A molding material's density is not something a painting knows. The
      // STEP writer omits the density representation when it is 0, and a
      // made-up figure would end up in mass properties, so 0 it is.
      const std::string description = "shot material " + std::to_string(int{info.material->id});
      materials->SetMaterial(label, new TCollection_HAsciiString(info.material->name.c_str()),
                             new TCollection_HAsciiString(description.c_str()), 0.0,
                             new TCollection_HAsciiString("density"),
                             new TCollection_HAsciiString("POSITIVE_RATIO_MEASURE"));
    }
  }
}

void write_step(const std::filesystem::path& target, const std::filesystem::path& temporary,
                const Handle(TDocStd_Document) & doc) {
  STEPCAFControl_Controller::Init();  // registers the statics set below
  // The writer's model takes the schema when the writer is made.
  const ScopedStatic schema("write.step.schema", "AP214IS");
  STEPCAFControl_Writer writer;
  writer.SetNameMode(Standard_True);
  writer.SetColorMode(Standard_True);
  writer.SetMaterialMode(Standard_True);
  if (!writer.Transfer(doc, STEPControl_AsIs)) {
    throw IoError(target.string() + ": OpenCASCADE could not translate the bodies to STEP");
  }
  if (writer.Write(temporary.c_str()) != IFSelect_RetDone) {
    throw IoError(target.string() + ": cannot write STEP file");
  }
}

void write_iges(const std::filesystem::path& target, const std::filesystem::path& temporary,
                const Handle(TDocStd_Document) & doc) {
  IGESControl_Controller::Init();
  // Mode 1 writes solids as B-rep solid entities (186); the default, faces
  // only, would come back as loose faces rather than bodies.
  const ScopedStatic brep_mode("write.iges.brep.mode", "1");
  IGESCAFControl_Writer writer;
  writer.SetNameMode(Standard_True);
  writer.SetColorMode(Standard_True);
  if (!writer.Transfer(doc)) {
    throw IoError(target.string() + ": OpenCASCADE could not translate the bodies to IGES");
  }
  if (!writer.Write(temporary.c_str())) throw IoError(target.string() + ": cannot write IGES file");
}

}  // namespace

void write_bodies_cad(const std::filesystem::path& path, const BrepPart& bodies,
                      const BodiesCadOptions& options) {
  const BrepPart::Impl& part = bodies.impl();
  if (part.solids.Extent() == 0) {
    throw InvalidInputError(path.string() + ": the part holds no solid to write (" +
                            std::to_string(part.faces.Extent()) + " faces)");
  }
  require_valid_colors(path, part);
  write_file_atomically(path, [&](const std::filesystem::path& temporary) {
    const occt::MutedConsole muted;
    try {
      const XcafDocument doc;
      fill_document(doc.get(), part);
      if (options.format == BodiesCadFormat::kStep) {
        write_step(path, temporary, doc.get());
      } else {
        write_iges(path, temporary, doc.get());
      }
    } catch (const Standard_Failure& failure) {
      throw IoError(path.string() + ": OpenCASCADE: " + failure.GetMessageString());
    }
  });
}

}  // namespace shotpaint
