// Reading CAD parts. STEP and IGES go through XCAF so the names and colours a
// CAD system wrote survive; BRep files carry geometry only.
#include "shotpaint/export/cad/brep_part.h"

#include <BRepBndLib.hxx>
#include <BRepCheck_Analyzer.hxx>
#include <BRepGProp.hxx>
#include <BRepTools.hxx>
#include <BRep_Builder.hxx>
#include <BRep_Tool.hxx>
#include <Bnd_Box.hxx>
#include <GProp_GProps.hxx>
#include <IGESCAFControl_Reader.hxx>
#include <Quantity_Color.hxx>
#include <STEPCAFControl_Reader.hxx>
#include <Standard_Failure.hxx>
#include <TCollection_AsciiString.hxx>
#include <TDF_Label.hxx>
#include <TDF_LabelSequence.hxx>
#include <TDataStd_Name.hxx>
#include <TDocStd_Document.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Compound.hxx>
#include <TopoDS_Iterator.hxx>
#include <XCAFApp_Application.hxx>
#include <XCAFDoc_ColorTool.hxx>
#include <XCAFDoc_DocumentTool.hxx>
#include <XCAFDoc_ShapeTool.hxx>
#include <cctype>
#include <fstream>
#include <string>

#include "occt_console.h"
#include "occt_part.h"
#include "shotpaint/geometry/errors.h"

namespace shotpaint {

void BrepPart::Impl::index() {
  faces.Clear();
  solids.Clear();
  TopExp::MapShapes(shape, TopAbs_FACE, faces);
  TopExp::MapShapes(shape, TopAbs_SOLID, solids);
  bodies.resize(static_cast<std::size_t>(solids.Extent()));
  face_colors.resize(static_cast<std::size_t>(faces.Extent()));
}

BrepPart make_part(const TopoDS_Shape& shape) {
  auto impl = std::make_unique<BrepPart::Impl>();
  impl->shape = shape;
  impl->index();
  return BrepPart(std::move(impl));
}

BrepPart make_bodies(const std::vector<TopoDS_Shape>& solids, std::vector<BrepBodyInfo> info) {
  if (solids.size() != info.size()) {
    throw InvalidInputError("make_bodies: " + std::to_string(solids.size()) + " solids but " +
                            std::to_string(info.size()) + " body descriptions");
  }
  BRep_Builder builder;
  TopoDS_Compound all;
  builder.MakeCompound(all);
  for (const TopoDS_Shape& s : solids) builder.Add(all, s);
  auto impl = std::make_unique<BrepPart::Impl>();
  impl->shape = all;
  impl->index();
  if (static_cast<std::size_t>(impl->solids.Extent()) != solids.size()) {
    throw InvalidInputError("make_bodies: every body must be one solid (" +
                            std::to_string(solids.size()) + " bodies hold " +
                            std::to_string(impl->solids.Extent()) + " solids)");
  }
  impl->bodies = std::move(info);
  return BrepPart(std::move(impl));
}

BrepPart::BrepPart() : impl_(std::make_unique<Impl>()) {}
BrepPart::BrepPart(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
BrepPart::BrepPart(BrepPart&&) noexcept = default;
BrepPart& BrepPart::operator=(BrepPart&&) noexcept = default;
BrepPart::~BrepPart() = default;

std::size_t BrepPart::solid_count() const {
  return static_cast<std::size_t>(impl_->solids.Extent());
}
std::size_t BrepPart::face_count() const { return static_cast<std::size_t>(impl_->faces.Extent()); }
const std::vector<BrepBodyInfo>& BrepPart::bodies() const { return impl_->bodies; }

std::optional<Rgb> BrepPart::face_color(std::size_t face) const {
  if (face >= impl_->face_colors.size()) {
    throw InvalidInputError("face " + std::to_string(face) + " of a part with " +
                            std::to_string(impl_->face_colors.size()) + " faces");
  }
  if (impl_->face_colors[face]) return impl_->face_colors[face];
  const TopoDS_Shape& f = impl_->faces(static_cast<int>(face) + 1);
  for (int s = 1; s <= impl_->solids.Extent(); ++s) {
    for (TopExp_Explorer e(impl_->solids(s), TopAbs_FACE); e.More(); e.Next()) {
      if (e.Current().IsSame(f)) return impl_->bodies[static_cast<std::size_t>(s - 1)].color;
    }
  }
  return std::nullopt;
}

double BrepPart::volume() const {
  GProp_GProps props;
  for (int s = 1; s <= impl_->solids.Extent(); ++s) {
    GProp_GProps one;
    BRepGProp::VolumeProperties(impl_->solids(s), one);
    props.Add(one);
  }
  return props.Mass();
}

Box3 BrepPart::bounds() const {
  if (impl_->bounds) return *impl_->bounds;
  // From the geometry alone: BRepBndLib::Add uses a triangulation when the
  // faces carry one, so the box (and every tolerance taken from it) would
  // change once the part had been meshed (the screw's diagonal went from
  // 103 to 51). The optimal box takes milliseconds on a B-spline face, so it
  // is kept.
  Bnd_Box box;
  BRepBndLib::AddOptimal(impl_->shape, box, /*useTriangulation=*/false,
                         /*useShapeTolerance=*/false);
  Box3 out;
  if (!box.IsVoid()) {
    double x0, y0, z0, x1, y1, z1;
    box.Get(x0, y0, z0, x1, y1, z1);
    out.extend(Vec3(x0, y0, z0));
    out.extend(Vec3(x1, y1, z1));
  }
  impl_->bounds = out;
  return out;
}

namespace {

std::optional<Rgb> color_of(const Handle(XCAFDoc_ColorTool) & tool, const TopoDS_Shape& s) {
  Quantity_Color c;
  if (tool->GetColor(s, XCAFDoc_ColorSurf, c) || tool->GetColor(s, XCAFDoc_ColorGen, c)) {
    // OCCT 7.6 keeps colours linear and reads the file's values as sRGB;
    // display colours (ours, FreeCAD's) are the sRGB values.
    double r = 0.0, g = 0.0, b = 0.0;
    c.Values(r, g, b, Quantity_TOC_sRGB);
    return Rgb{r, g, b};
  }
  return std::nullopt;
}

std::string name_of(const Handle(XCAFDoc_ShapeTool) & tool, const TopoDS_Shape& s) {
  TDF_Label label;
  if (!tool->Search(s, label)) return {};
  Handle(TDataStd_Name) name;
  if (!label.FindAttribute(TDataStd_Name::GetID(), name)) return {};
  return TCollection_AsciiString(name->Get()).ToCString();
}

// The XCAF document of a STEP or IGES file, its free shapes in one compound
// (or the single shape), with names and colours copied onto the part.
template <class Reader>
BrepPart read_with_xcaf(const std::filesystem::path& file, const char* format) {
  Handle(XCAFApp_Application) app = XCAFApp_Application::GetApplication();
  Handle(TDocStd_Document) doc;
  app->NewDocument("MDTV-XCAF", doc);
  struct Closer {
    Handle(XCAFApp_Application) app;
    Handle(TDocStd_Document) doc;
    ~Closer() { app->Close(doc); }
  } closer{app, doc};

  Reader reader;
  reader.SetNameMode(true);
  reader.SetColorMode(true);
  if (reader.ReadFile(file.c_str()) != IFSelect_RetDone) {
    throw ParseError(file.string(), "file", std::string("not a readable ") + format + " file");
  }
  if (!reader.Transfer(doc)) {
    throw ParseError(file.string(), "file",
                     std::string("the ") + format + " translator could not build any shape");
  }
  const Handle(XCAFDoc_ShapeTool) shapes = XCAFDoc_DocumentTool::ShapeTool(doc->Main());
  const Handle(XCAFDoc_ColorTool) colors = XCAFDoc_DocumentTool::ColorTool(doc->Main());
  TDF_LabelSequence free;
  shapes->GetFreeShapes(free);
  BRep_Builder builder;
  TopoDS_Compound all;
  builder.MakeCompound(all);
  int count = 0;
  for (int i = 1; i <= free.Length(); ++i) {
    const TopoDS_Shape s = XCAFDoc_ShapeTool::GetShape(free.Value(i));
    if (s.IsNull()) continue;
    builder.Add(all, s);
    ++count;
  }
  if (count == 0)
    throw ParseError(file.string(), "file", std::string("the ") + format + " file holds no shape");

  auto impl = std::make_unique<BrepPart::Impl>();
  impl->shape = count == 1 ? TopoDS_Iterator(all).Value() : TopoDS_Shape(all);
  impl->index();
  for (int s = 1; s <= impl->solids.Extent(); ++s) {
    BrepBodyInfo& body = impl->bodies[static_cast<std::size_t>(s - 1)];
    body.name = name_of(shapes, impl->solids(s));
    body.color = color_of(colors, impl->solids(s));
  }
  for (int f = 1; f <= impl->faces.Extent(); ++f) {
    impl->face_colors[static_cast<std::size_t>(f - 1)] = color_of(colors, impl->faces(f));
  }
  return BrepPart(std::move(impl));
}

BrepPart read_brep_file(const std::filesystem::path& file) {
  TopoDS_Shape shape;
  BRep_Builder builder;
  if (!BRepTools::Read(shape, file.c_str(), builder) || shape.IsNull()) {
    throw ParseError(file.string(), "file", "not a readable BRep file");
  }
  return make_part(shape);
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

BrepPart read_brep_part(const std::filesystem::path& file) {
  const std::string ext = lower(file.extension().string());
  if (ext != ".step" && ext != ".stp" && ext != ".iges" && ext != ".igs" && ext != ".brep" &&
      ext != ".brp") {
    throw InvalidInputError(file.string() +
                            ": not a CAD file this reads (.step, .stp, .iges, .igs, .brep, .brp)");
  }
  if (!std::ifstream(file).good()) throw IoError(file.string() + ": cannot open the file");
  const occt::MutedConsole quiet;
  try {
    if (ext == ".step" || ext == ".stp") return read_with_xcaf<STEPCAFControl_Reader>(file, "STEP");
    if (ext == ".iges" || ext == ".igs") return read_with_xcaf<IGESCAFControl_Reader>(file, "IGES");
    return read_brep_file(file);
  } catch (const Standard_Failure& e) {
    throw ParseError(file.string(), "file",
                     std::string("the translator failed: ") + e.GetMessageString());
  }
}

void require_valid_solids(const BrepPart& part, const std::string& what) {
  const BrepPart::Impl& p = part.impl();
  if (p.solids.Extent() == 0) {
    TopTools_IndexedMapOfShape shells;
    TopExp::MapShapes(p.shape, TopAbs_SHELL, shells);
    throw InvalidInputError(what + " holds no solid (" + std::to_string(p.faces.Extent()) +
                            " faces in " + std::to_string(shells.Extent()) +
                            " shells): a split needs a closed solid");
  }
  for (int s = 1; s <= p.solids.Extent(); ++s) {
    const TopoDS_Shape& solid = p.solids(s);
    const std::string which = what + ": solid " + std::to_string(s) +
                              (p.bodies[static_cast<std::size_t>(s - 1)].name.empty()
                                   ? std::string()
                                   : " (" + p.bodies[static_cast<std::size_t>(s - 1)].name + ")");
    for (TopExp_Explorer e(solid, TopAbs_SHELL); e.More(); e.Next()) {
      if (!BRep_Tool::IsClosed(e.Current())) {
        throw InvalidInputError(which + " is not closed: its shell has free edges (gaps)");
      }
    }
    if (!BRepCheck_Analyzer(solid).IsValid()) {
      throw InvalidInputError(which + " is not a valid solid (BRepCheck_Analyzer)");
    }
    GProp_GProps props;
    BRepGProp::VolumeProperties(solid, props);
    if (!(props.Mass() > 0.0)) {
      throw InvalidInputError(which + " encloses no volume (inside out or flat)");
    }
  }
}

}  // namespace shotpaint
