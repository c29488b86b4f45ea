#include "material_lists.h"

#include "shotpaint/geometry/errors.h"

namespace py = pybind11;

namespace shotpaint::python {

MaterialTable materials_from(const py::list& entries) {
  MaterialTable table;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const std::string where = "materials: entry " + std::to_string(i);
    if (!py::isinstance<py::dict>(entries[i])) throw InvalidInputError(where + " is not a dict");
    const py::dict d = entries[i].cast<py::dict>();
    if (!d.contains("id") || !py::isinstance<py::int_>(d["id"])) {
      throw InvalidInputError(where + " has no integer \"id\"");
    }
    const long id = d["id"].cast<long>();
    if (id < 0 || id >= kMaterialCount) {
      throw InvalidInputError(where + ": id " + std::to_string(id) + " is outside 0..15");
    }
    MaterialInfo info = table.at(static_cast<Material>(id));
    if (d.contains("name")) {
      if (!py::isinstance<py::str>(d["name"]))
        throw InvalidInputError(where + ": \"name\" is not a string");
      info.name = d["name"].cast<std::string>();
    }
    if (d.contains("color")) {
      if (!py::isinstance<py::str>(d["color"]))
        throw InvalidInputError(where + ": \"color\" is not a string");
      try {
        info.rgb = parse_hex_color(d["color"].cast<std::string>());
      } catch (const InvalidInputError& e) {
        throw InvalidInputError(where + ": " + e.what());
      }
    }
    table.set(info);
  }
  return table;
}

py::list to_list(const MaterialTable& table) {
  py::list out;
  for (const MaterialInfo& m : table.all()) {
    py::dict d;
    d["id"] = int(m.id);
    d["name"] = m.name;
    d["color"] = format_hex_color(m.rgb);
    out.append(d);
  }
  return out;
}

}  // namespace shotpaint::python
