#include "shotpaint/export/formats/bodies_3mf.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <map>
#include <pugixml.hpp>
#include <string>
#include <utility>

#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/io/zip_package.h"

namespace shotpaint {
namespace {

namespace fs = std::filesystem;

constexpr const char* kMaterialsGroupId = "1";
constexpr int kMaxComponentDepth = 16;

// ---- Checks before writing -------------------------------------------------

std::string label(const MeshBody& body, std::size_t index) {
  return "body " + std::to_string(index) + " \"" + body.name + "\"";
}

std::string edge_text(std::uint32_t a, std::uint32_t b) {
  return std::to_string(a) + "->" + std::to_string(b);
}

// A slicer repairs (or rejects) open and flipped meshes in ways nobody
// checks, so every body must already be a closed, outward-facing surface:
// each directed edge used exactly once and its reverse exactly once.
void check_closed_and_outward(const MeshBody& body, std::size_t index) {
  const TriangleMesh& mesh = body.mesh;
  const std::string who = label(body, index);
  if (mesh.triangles.empty()) throw InvalidInputError(who + " has no triangles");
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    if (!mesh.positions[v].allFinite()) {
      throw InvalidInputError(who + ": vertex " + std::to_string(v) + " is not finite");
    }
  }
  std::vector<std::uint64_t> edges;
  edges.reserve(3 * mesh.triangles.size());
  const auto key = [](std::uint32_t a, std::uint32_t b) { return (std::uint64_t{a} << 32) | b; };
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Tri& tri = mesh.triangles[t];
    for (int k = 0; k < 3; ++k) {
      if (tri[k] >= mesh.positions.size()) {
        throw InvalidInputError(who + ": triangle " + std::to_string(t) + " refers to vertex " +
                                std::to_string(tri[k]) + " of " +
                                std::to_string(mesh.positions.size()));
      }
      if (tri[k] == tri[(k + 1) % 3]) {
        throw InvalidInputError(who + ": triangle " + std::to_string(t) + " uses vertex " +
                                std::to_string(tri[k]) + " twice");
      }
      edges.push_back(key(tri[k], tri[(k + 1) % 3]));
    }
  }
  std::sort(edges.begin(), edges.end());
  for (std::size_t e = 0; e < edges.size(); ++e) {
    const auto a = static_cast<std::uint32_t>(edges[e] >> 32);
    const auto b = static_cast<std::uint32_t>(edges[e]);
    if (e + 1 < edges.size() && edges[e + 1] == edges[e]) {
      throw InvalidInputError(who + ": edge " + edge_text(a, b) +
                              " is used twice in the same direction (non-manifold or "
                              "inconsistently oriented)");
    }
    if (!std::binary_search(edges.begin(), edges.end(), key(b, a))) {
      throw InvalidInputError(who + ": edge " + edge_text(a, b) +
                              " has no opposite triangle: the mesh is not closed (open border or "
                              "unwelded duplicate vertices)");
    }
  }
  // Relative to one vertex, so that a body far from the origin keeps its digits.
  const Vec3 origin = mesh.positions[mesh.triangles.front()[0]];
  double six_volume = 0.0;
  for (const Tri& tri : mesh.triangles) {
    const Vec3 a = mesh.positions[tri[0]] - origin;
    const Vec3 b = mesh.positions[tri[1]] - origin;
    const Vec3 c = mesh.positions[tri[2]] - origin;
    six_volume += a.dot(b.cross(c));
  }
  if (!(six_volume > 0.0)) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.6g", six_volume / 6.0);
    throw InvalidInputError(who + ": signed volume " + buf +
                            " is not positive: the triangles face inward or enclose nothing");
  }
}

// One base material per distinct id, in id order, so the group reads the
// same whatever order the bodies come in.
std::vector<MaterialInfo> material_group(const std::vector<MeshBody>& bodies) {
  std::map<Material, std::pair<MaterialInfo, std::size_t>> by_id;
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    const MaterialInfo& m = bodies[i].material;
    const auto [it, fresh] = by_id.try_emplace(m.id, m, i);
    const MaterialInfo& seen = it->second.first;
    if (!fresh && (seen.name != m.name || seen.rgb != m.rgb)) {
      throw InvalidInputError(
          label(bodies[i], i) + " and " + label(bodies[it->second.second], it->second.second) +
          " give material " + std::to_string(m.id) + " different names or colours");
    }
  }
  std::vector<MaterialInfo> group;
  for (const auto& [id, entry] : by_id) group.push_back(entry.first);
  return group;
}

// ---- Writing ---------------------------------------------------------------

std::string model_xml(const std::vector<MeshBody>& bodies, const std::vector<MaterialInfo>& group) {
  pugi::xml_document doc;
  pugi::xml_node model = append_3mf_model(doc);
  pugi::xml_node application = model.append_child("metadata");
  application.append_attribute("name") = "Application";
  application.text() = "Shotpaint";

  pugi::xml_node resources = model.append_child("resources");
  append_3mf_base_materials(resources, kMaterialsGroupId, group, false);
  pugi::xml_node build = model.append_child("build");
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    const MeshBody& body = bodies[i];
    const std::string id = std::to_string(i + 2);  // 1 is the materials group
    const auto pindex =
        std::find_if(group.begin(), group.end(),
                     [&](const MaterialInfo& m) { return m.id == body.material.id; }) -
        group.begin();
    pugi::xml_node object = resources.append_child("object");
    object.append_attribute("id") = id.c_str();
    object.append_attribute("type") = "model";
    object.append_attribute("name") = body.name.c_str();
    object.append_attribute("pid") = kMaterialsGroupId;
    object.append_attribute("pindex") = static_cast<long long>(pindex);
    pugi::xml_node mesh = object.append_child("mesh");
    pugi::xml_node vertices = mesh.append_child("vertices");
    for (const Vec3& p : body.mesh.positions) append_3mf_vertex(vertices, p);
    pugi::xml_node triangles = mesh.append_child("triangles");
    for (const Tri& t : body.mesh.triangles) append_3mf_triangle(triangles, t);
    build.append_child("item").append_attribute("objectid") = id.c_str();
  }
  return xml_text(doc);
}

// ---- Reading ---------------------------------------------------------------

class BodiesReader {
 public:
  explicit BodiesReader(const fs::path& path) : file_(path.string()), package_(path) {}

  std::vector<MeshBody> run() {
    entry_ = model_part_of(package_);
    if (!package_.has(entry_)) throw ParseError(file_, entry_, "the package has no 3D model part");
    parse_xml_part(package_.read(entry_), file_, entry_, &doc_);
    const pugi::xml_node model = child_element(doc_, "model");
    if (!model) throw ParseError(file_, entry_, "no <model> element");
    scale_ = millimetres_per_unit(model.attribute("unit").value(), file_, entry_);
    for (pugi::xml_node r : child_element(model, "resources").children()) {
      if (r.type() == pugi::node_element) resources_[r.attribute("id").value()] = r;
    }
    std::vector<MeshBody> bodies;
    std::size_t item_index = 0;
    for (pugi::xml_node item : child_element(model, "build").children()) {
      if (!is_element(item, "item")) continue;
      const std::string where = entry_ + ", build item " + std::to_string(item_index++);
      const std::string id = required(item, "objectid", where);
      const pugi::xml_node object = object_by_id(id, where);
      MeshBody body;
      body.name = object.attribute("name").value();
      body.material = material_of(object, entry_ + ", object " + id);
      add_geometry(object, id, transform_of(item, where), 0, &body.mesh);
      if (body.mesh.triangles.empty())
        throw ParseError(file_, entry_ + ", object " + id, "the object has no triangles");
      bodies.push_back(std::move(body));
    }
    if (bodies.empty()) throw ParseError(file_, entry_, "the model has no <build> items");
    return bodies;
  }

 private:
  std::string required(const pugi::xml_node& node, const char* name, const std::string& where) {
    const pugi::xml_attribute a = node.attribute(name);
    if (!a)
      throw ParseError(file_, where,
                       std::string("<") + node.name() + "> lacks the attribute " + name);
    return a.value();
  }

  pugi::xml_node object_by_id(const std::string& id, const std::string& where) {
    const auto it = resources_.find(id);
    if (it == resources_.end() || !is_element(it->second, "object")) {
      throw ParseError(file_, where, "no <object> with id " + id);
    }
    return it->second;
  }

  Placement transform_of(const pugi::xml_node& node, const std::string& where) {
    return parse_3mf_transform(node.attribute("transform"), file_, where);
  }

  MaterialInfo material_of(const pugi::xml_node& object, const std::string& where) {
    MaterialInfo info;  // the base material 0 when the object names none
    const pugi::xml_attribute pid = object.attribute("pid");
    if (!pid) return info;
    const auto it = resources_.find(pid.value());
    if (it == resources_.end())
      throw ParseError(file_, where, std::string("pid ") + pid.value() + " names no resource");
    if (!is_element(it->second, "basematerials"))
      return info;  // a colour group or texture: no named material
    std::uint64_t pindex = 0;
    const pugi::xml_attribute pindex_text = object.attribute("pindex");
    if (pindex_text && !parse_3mf_index(pindex_text.value(), &pindex)) {
      throw ParseError(file_, where,
                       std::string("pindex \"") + pindex_text.value() + "\" is not an index");
    }
    std::vector<pugi::xml_node> bases;
    for (pugi::xml_node b : it->second.children()) {
      if (is_element(b, "base")) bases.push_back(b);
    }
    if (pindex >= bases.size() || pindex + 1 > 0xFF) {
      throw ParseError(file_, where,
                       "pindex " + std::to_string(pindex) + " is out of range (basematerials " +
                           pid.value() + " has " + std::to_string(bases.size()) + " entries)");
    }
    info.id = static_cast<Material>(pindex + 1);
    info.name = bases[pindex].attribute("name").value();
    info.rgb =
        parse_color(bases[pindex].attribute("displaycolor").value(),
                    entry_ + ", basematerials " + pid.value() + " base " + std::to_string(pindex));
    return info;
  }

  // "#RRGGBB" or "#RRGGBBAA" in either case; alpha is dropped.
  std::array<std::uint8_t, 3> parse_color(const std::string& text, const std::string& where) {
    std::uint32_t value = 0;
    const bool shaped = (text.size() == 7 || text.size() == 9) && text[0] == '#' &&
                        std::all_of(text.begin() + 1, text.end(), [](char c) {
                          return std::isxdigit(static_cast<unsigned char>(c));
                        });
    if (!shaped)
      throw ParseError(file_, where, "displaycolor \"" + text + "\" is not #RRGGBB or #RRGGBBAA");
    std::from_chars(text.data() + 1, text.data() + text.size(), value, 16);
    if (text.size() == 9) value >>= 8;
    return {static_cast<std::uint8_t>(value >> 16), static_cast<std::uint8_t>(value >> 8),
            static_cast<std::uint8_t>(value)};
  }

  // A mesh object's triangles, or a components object's parts, transformed.
  void add_geometry(const pugi::xml_node& object, const std::string& id, const Placement& x,
                    int depth, TriangleMesh* out) {
    const std::string where = entry_ + ", object " + id;
    if (depth > kMaxComponentDepth) {
      throw ParseError(file_, where,
                       "components nest deeper than " + std::to_string(kMaxComponentDepth) +
                           " levels (a cycle?)");
    }
    if (const pugi::xml_node mesh = child_element(object, "mesh")) {
      add_mesh(mesh, where, x, out);
      return;
    }
    const pugi::xml_node components = child_element(object, "components");
    if (!components)
      throw ParseError(file_, where, "the object has neither <mesh> nor <components>");
    for (pugi::xml_node c : components.children()) {
      if (!is_element(c, "component")) continue;
      const std::string part_id = required(c, "objectid", where + " <component>");
      add_geometry(object_by_id(part_id, where), part_id, transform_of(c, where).then(x), depth + 1,
                   out);
    }
  }

  void add_mesh(const pugi::xml_node& mesh, const std::string& where, const Placement& x,
                TriangleMesh* out) {
    const std::size_t first = out->positions.size();
    std::size_t count = 0;
    for (pugi::xml_node v : child_element(mesh, "vertices").children()) {
      if (!is_element(v, "vertex")) continue;
      Vec3 q;
      for (int k = 0; k < 3; ++k) {
        const char* name = k == 0 ? "x" : k == 1 ? "y" : "z";
        const pugi::xml_attribute a = v.attribute(name);
        if (!a || !parse_3mf_number(a.value(), &q[k]) || !std::isfinite(q[k])) {
          throw ParseError(file_, where + ", vertex " + std::to_string(count),
                           std::string("coordinate ") + name + " = \"" + a.value() +
                               "\" is missing or not a finite number");
        }
      }
      out->positions.push_back(scale_ * (x.a * q + x.t));
      ++count;
    }
    std::size_t index = 0;
    for (pugi::xml_node t : child_element(mesh, "triangles").children()) {
      if (!is_element(t, "triangle")) continue;
      const std::string at = where + ", triangle " + std::to_string(index++);
      Tri tri;
      for (int k = 0; k < 3; ++k) {
        const char* name = k == 0 ? "v1" : k == 1 ? "v2" : "v3";
        std::uint64_t i = 0;
        if (!parse_3mf_index(t.attribute(name).value(), &i)) {
          throw ParseError(file_, at, std::string(name) + " is missing or not an index");
        }
        if (i >= count) {
          throw ParseError(file_, at,
                           std::string(name) + " = " + std::to_string(i) +
                               " is out of range (the object has " + std::to_string(count) +
                               " vertices)");
        }
        tri[k] = static_cast<std::uint32_t>(first + i);
      }
      out->triangles.push_back(tri);
    }
  }

  std::string file_;
  ZipReader package_;
  std::string entry_;
  pugi::xml_document doc_;
  std::map<std::string, pugi::xml_node> resources_;
  double scale_ = 1.0;
};

}  // namespace

void write_bodies_3mf(const fs::path& path, const std::vector<MeshBody>& bodies) {
  if (bodies.empty()) throw InvalidInputError(path.string() + ": no bodies to write");
  for (std::size_t i = 0; i < bodies.size(); ++i) check_closed_and_outward(bodies[i], i);
  const std::vector<MaterialInfo> group = material_group(bodies);
  write_3mf_package(path, model_xml(bodies, group));
}

std::vector<MeshBody> read_bodies_3mf(const fs::path& path) { return BodiesReader(path).run(); }

}  // namespace shotpaint
