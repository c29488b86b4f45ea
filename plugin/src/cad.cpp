// CAD parts for Python: B-rep parts read from files or handed over as BRep
// text (FreeCAD's Part shapes), their tessellation for painting, the split
// into molding bodies, and writing those bodies as STEP/IGES, 3MF and STL.
// OpenCASCADE stays behind the brep headers; this file never sees it.
#include <pybind11/functional.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "arrays.h"
#include "bindings.h"
#include "material_lists.h"
#include "shotpaint/export/cad/bodies_step.h"
#include "shotpaint/export/cad/body_meshes.h"
#include "shotpaint/export/cad/brep_text.h"
#include "shotpaint/export/cad/split_painted_part.h"
#include "shotpaint/export/formats/bodies_3mf.h"
#include "shotpaint/export/formats/bodies_stl.h"
#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/paint/painted_mesh.h"
#include "split_reports.h"

namespace py = pybind11;

namespace shotpaint::python {
namespace {

// A step callback that may be called with the GIL released: it takes the GIL
// for the Python call. It holds a pointer, not a reference count, because it
// is copied where the GIL is not held; the caller's argument outlives it. An
// exception the callback raises (the user cancelled) stops the split.
std::function<void(const std::string&)> step_callback(const py::object& on_step) {
  if (on_step.is_none()) return {};
  const py::object* callback = &on_step;
  return [callback](const std::string& name) {
    py::gil_scoped_acquire locked;
    (*callback)(name);
  };
}

BrepSplitResult split_cad(const BrepPart& part, const TessellatedPart& tess, PaintedMesh& painting,
                          const py::list& materials, const std::string& mode, double thickness,
                          const std::vector<double>& direction, const std::string& surface,
                          const py::object& on_step) {
  SplitOptions o = split_options_of(mode, thickness, direction, surface);
  o.on_step = step_callback(on_step);
  const MaterialTable table = materials_from(materials);
  py::gil_scoped_release unlocked;
  return std::move(split_painted_part(part, tess, painting, table, o).split);
}

py::list bodies_of(const BrepPart& bodies) {
  py::list out;
  for (std::size_t i = 0; i < bodies.bodies().size(); ++i) {
    const BrepBodyInfo& info = bodies.bodies()[i];
    py::dict d;
    d["name"] = info.name;
    d["material_id"] = info.material ? int(info.material->id) : 0;
    d["material"] = info.material ? info.material->name : std::string();
    d["color"] = info.material ? format_hex_color(info.material->rgb) : std::string();
    d["brep"] = brep_text_of_solid(bodies, i);
    out.append(d);
  }
  return out;
}

TessellationOptions tessellation_of(double linear_deflection) {
  TessellationOptions t;
  t.linear_deflection = linear_deflection;
  return t;
}

}  // namespace

void bind_cad(py::module_& m) {
  py::class_<BrepPart>(m, "CadPart")
      .def_static("read",
                  [](const std::filesystem::path& path) {
                    py::gil_scoped_release unlocked;
                    return read_brep_part(path);
                  })
      .def_static("from_brep_text",
                  [](const std::string& text) {
                    py::gil_scoped_release unlocked;
                    return part_from_brep_text(text);
                  })
      .def("brep_text", [](const BrepPart& p) { return brep_text_of(p); })
      .def_property_readonly("solid_count", &BrepPart::solid_count)
      .def_property_readonly("face_count", &BrepPart::face_count)
      .def_property_readonly("volume", &BrepPart::volume)
      .def_property_readonly("bounds",
                             [](const BrepPart& p) {
                               const Box3 b = p.bounds();
                               return py::make_tuple(to_array(std::vector<Vec3>{b.min}),
                                                     to_array(std::vector<Vec3>{b.max}));
                             })
      .def(
          "check",
          [](const BrepPart& p, const std::string& what) { require_valid_solids(p, what); },
          py::arg("what"));

  py::class_<TessellatedPart>(m, "Tessellation")
      .def_property_readonly("points",
                             [](const TessellatedPart& t) { return to_array(t.mesh.positions); })
      .def_property_readonly("triangles",
                             [](const TessellatedPart& t) { return to_array(t.mesh.triangles); })
      .def_property_readonly("face_of",
                             [](const TessellatedPart& t) { return to_array(t.face_of); })
      .def_readonly("linear_deflection", &TessellatedPart::linear_deflection);
  m.def(
      "tessellate",
      [](const BrepPart& part, double linear_deflection) {
        py::gil_scoped_release unlocked;
        return tessellate(part, tessellation_of(linear_deflection));
      },
      py::arg("part"), py::arg("linear_deflection"));

  py::class_<BrepSplitResult>(m, "CadSplit")
      .def("bodies", [](const BrepSplitResult& r) { return bodies_of(r.bodies); })
      .def("report",
           [](const BrepSplitResult& r) {
             py::dict d = to_dict(r.report);
             py::list skins;
             for (const SkinThickness& s : r.skin_thickness) {
               py::dict t;
               t["material"] = s.material;
               t["samples"] = s.samples;
               t["min"] = s.min;
               t["median"] = s.median;
               t["max"] = s.max;
               skins.append(t);
             }
             d["skin_thickness"] = skins;
             return d;
           })
      .def(
          "write_cad",
          [](const BrepSplitResult& r, const std::filesystem::path& path,
             const std::string& format) {
            BodiesCadOptions o;
            if (format == "step") {
              o.format = BodiesCadFormat::kStep;
            } else if (format == "iges") {
              o.format = BodiesCadFormat::kIges;
            } else {
              throw InvalidInputError("format: \"" + format + "\" is neither step nor iges");
            }
            py::gil_scoped_release unlocked;
            write_bodies_cad(path, r.bodies, o);
          },
          py::arg("path"), py::arg("format"))
      .def(
          "write_meshes",
          [](const BrepSplitResult& r, const std::filesystem::path& three_mf,
             const std::filesystem::path& stl_folder, double linear_deflection) {
            py::gil_scoped_release unlocked;
            const std::vector<MeshBody> meshes =
                body_meshes(r.bodies, tessellation_of(linear_deflection));
            if (!three_mf.empty()) write_bodies_3mf(three_mf, meshes);
            if (!stl_folder.empty()) write_bodies_stl(stl_folder, meshes);
          },
          py::arg("three_mf"), py::arg("stl_folder"), py::arg("linear_deflection"));

  m.def("split_cad", &split_cad, py::arg("part"), py::arg("tessellation"), py::arg("painting"),
        py::arg("materials"), py::arg("mode"), py::arg("thickness"), py::arg("direction"),
        py::arg("surface"), py::arg("on_step"));
}

}  // namespace shotpaint::python
