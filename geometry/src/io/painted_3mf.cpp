#include "shotpaint/geometry/io/painted_3mf.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <map>
#include <memory>
#include <pugixml.hpp>
#include <string>

#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/io/zip_package.h"

namespace shotpaint {
namespace {

namespace fs = std::filesystem;

constexpr const char* kSlic3rNamespace = "http://schemas.slic3r.org/3mf/2017/06";
constexpr int kMaxComponentDepth = 16;

// ---- Writing ---------------------------------------------------------------

// The material covering the largest area of each base triangle.
std::vector<Material> dominant_materials(const SubdivisionForest& forest, Material* overall) {
  std::vector<Material> out(forest.base_triangle_count());
  std::array<double, kMaterialCount> total{};
  for (NodeId root = 0; root < forest.base_triangle_count(); ++root) {
    std::array<double, kMaterialCount> area{};
    forest.for_each_leaf(root, [&](NodeId leaf) {
      const Material m = forest.node(leaf).material;
      if (m >= kMaterialCount) {
        throw InvalidInputError("leaf " + std::to_string(leaf) + " has material " +
                                std::to_string(m) + "; a 3MF carries materials 0..15 only");
      }
      area[m] += forest.area(leaf);
    });
    out[root] = static_cast<Material>(std::max_element(area.begin(), area.end()) - area.begin());
    for (int m = 0; m < kMaterialCount; ++m) total[m] += area[m];
  }
  *overall = static_cast<Material>(std::max_element(total.begin(), total.end()) - total.begin());
  return out;
}

std::string model_xml(const SubdivisionForest& forest, const MaterialTable& materials) {
  Material overall = 0;
  const std::vector<Material> dominant = dominant_materials(forest, &overall);

  pugi::xml_document doc;
  pugi::xml_node model = append_3mf_model(doc);
  model.append_attribute("xmlns:slic3rpe") = kSlic3rNamespace;
  pugi::xml_node version = model.append_child("metadata");
  version.append_attribute("name") = "slic3rpe:MmPaintingVersion";
  version.text() = "1";

  pugi::xml_node resources = model.append_child("resources");
  append_3mf_base_materials(resources, "1", materials.all(), true);
  pugi::xml_node object = resources.append_child("object");
  object.append_attribute("id") = "2";
  object.append_attribute("type") = "model";
  object.append_attribute("pid") = "1";
  object.append_attribute("pindex") = std::to_string(overall).c_str();
  pugi::xml_node mesh = object.append_child("mesh");
  pugi::xml_node vertices = mesh.append_child("vertices");
  for (VertexId v = 0; v < forest.base_vertex_count(); ++v) {
    append_3mf_vertex(vertices, forest.position(v));
  }
  // Vertex order is kept as is: the trees are relative to it.
  pugi::xml_node triangles = mesh.append_child("triangles");
  for (NodeId root = 0; root < forest.base_triangle_count(); ++root) {
    pugi::xml_node tri = append_3mf_triangle(triangles, forest.node(root).v);
    tri.append_attribute("pid") = "1";
    tri.append_attribute("p1") = static_cast<unsigned>(dominant[root]);
    const std::string paint = mmu_segmentation_of(forest, root);
    if (!paint.empty()) tri.append_attribute("slic3rpe:mmu_segmentation") = paint.c_str();
  }
  model.append_child("build").append_child("item").append_attribute("objectid") = "2";
  return xml_text(doc);
}

// ---- Reading ---------------------------------------------------------------

// One XML part of the package, with its objects by id.
struct ModelPart {
  std::string entry;
  pugi::xml_document doc;
  pugi::xml_node model;
  std::map<std::string, pugi::xml_node> objects;
  std::string paint_attribute;  // qualified name of slic3rpe:mmu_segmentation here
};

class Reader {
 public:
  Reader(const fs::path& path, bool want_paint)
      : path_(path), zip_(path), want_paint_(want_paint) {}

  Painted3mf run() {
    const ModelPart& root = part(model_part_of(zip_));
    scale_ = millimetres_per_unit(attribute_named(root.model, "unit").value(), path_.string(),
                                  root.entry);
    const pugi::xml_node build = child_element(root.model, "build");
    bool any_item = false;
    for (pugi::xml_node item : build.children()) {
      if (!is_element(item, "item")) continue;
      any_item = true;
      const ModelPart& owner = referenced_part(root, item);
      add_object(owner, required(root, item, "objectid", "<build> <item>"),
                 transform_of(root, item), 0);
    }
    if (!any_item) throw ParseError(path_.string(), root.entry, "the model has no <build> items");
    if (out_.base.triangles.empty())
      throw ParseError(path_.string(), root.entry, "the model has no triangles");
    if (want_paint_) read_materials(root);
    return std::move(out_);
  }

 private:
  const ModelPart& part(const std::string& entry) {
    auto it = parts_.find(entry);
    if (it != parts_.end()) return *it->second;
    if (!zip_.has(entry)) {
      throw ParseError(path_.string(), entry, "the package has no such 3D model part");
    }
    auto p = std::make_unique<ModelPart>();
    p->entry = entry;
    parse_xml_part(zip_.read(entry), path_.string(), entry, &p->doc);
    p->model = child_element(p->doc, "model");
    if (!p->model) throw ParseError(path_.string(), entry, "no <model> element");
    p->paint_attribute = "slic3rpe:mmu_segmentation";
    for (pugi::xml_attribute a : p->model.attributes()) {
      if (std::strncmp(a.name(), "xmlns:", 6) == 0 && std::string(a.value()) == kSlic3rNamespace) {
        p->paint_attribute = std::string(a.name() + 6) + ":mmu_segmentation";
      }
    }
    for (pugi::xml_node o : child_element(p->model, "resources").children()) {
      if (is_element(o, "object")) p->objects[attribute_named(o, "id").value()] = o;
    }
    return *parts_.emplace(entry, std::move(p)).first->second;
  }

  // The production extension's p:path names another part for a component or item.
  const ModelPart& referenced_part(const ModelPart& from, const pugi::xml_node& node) {
    std::string target = attribute_named(node, "path").value();
    if (target.empty()) return from;
    if (target.front() == '/') target.erase(0, 1);
    return part(target);
  }

  std::string required(const ModelPart& p, const pugi::xml_node& node, const char* name,
                       const std::string& what) {
    const pugi::xml_attribute a = attribute_named(node, name);
    if (!a) throw ParseError(path_.string(), p.entry, what + " lacks the attribute " + name);
    return a.value();
  }

  Placement transform_of(const ModelPart& p, const pugi::xml_node& node) {
    return parse_3mf_transform(attribute_named(node, "transform"), path_.string(), p.entry);
  }

  void add_object(const ModelPart& p, const std::string& id, const Placement& x, int depth) {
    const std::string where = p.entry + ", object " + id;
    if (depth > kMaxComponentDepth) {
      throw ParseError(path_.string(), where, "components nest deeper than 16 levels (a cycle?)");
    }
    const auto it = p.objects.find(id);
    if (it == p.objects.end()) throw ParseError(path_.string(), p.entry, "no object with id " + id);
    const pugi::xml_node object = it->second;
    if (const pugi::xml_node mesh = child_element(object, "mesh")) {
      add_mesh(p, mesh, where, x);
      if (want_paint_ && materials_group_.empty())
        materials_group_ = attribute_named(object, "pid").value();
    }
    for (pugi::xml_node c : child_element(object, "components").children()) {
      if (!is_element(c, "component")) continue;
      add_object(referenced_part(p, c), required(p, c, "objectid", where + " <component>"),
                 transform_of(p, c).then(x), depth + 1);
    }
  }

  void add_mesh(const ModelPart& p, const pugi::xml_node& mesh, const std::string& where,
                const Placement& x) {
    const std::size_t first = out_.base.positions.size();
    std::size_t count = 0;
    for (pugi::xml_node v : child_element(mesh, "vertices").children()) {
      if (!is_element(v, "vertex")) continue;
      Vec3 q;
      for (int k = 0; k < 3; ++k) {
        const char* name = k == 0 ? "x" : k == 1 ? "y" : "z";
        const pugi::xml_attribute a = attribute_named(v, name);
        if (!a || !parse_3mf_number(a.value(), &q[k])) {
          throw ParseError(path_.string(), where + ", vertex " + std::to_string(count),
                           std::string("coordinate ") + name + " is missing or not a number");
        }
        if (!std::isfinite(q[k])) {
          throw ParseError(
              path_.string(), where + ", vertex " + std::to_string(count),
              std::string("coordinate ") + name + " = " + a.value() + " is not finite");
        }
      }
      out_.base.positions.push_back(scale_ * (x.a * q + x.t));
      ++count;
    }
    std::size_t index = 0;
    for (pugi::xml_node t : child_element(mesh, "triangles").children()) {
      if (!is_element(t, "triangle")) continue;
      const std::string at = where + ", triangle " + std::to_string(index);
      Tri tri;
      for (int k = 0; k < 3; ++k) {
        const char* name = k == 0 ? "v1" : k == 1 ? "v2" : "v3";
        std::uint64_t i = 0;
        if (!parse_3mf_index(attribute_named(t, name).value(), &i)) {
          throw ParseError(path_.string(), at, std::string(name) + " is missing or not an index");
        }
        if (i >= count) {
          throw ParseError(path_.string(), at,
                           std::string(name) + " = " + std::to_string(i) +
                               " is out of range (the object has " + std::to_string(count) +
                               " vertices)");
        }
        tri[k] = static_cast<std::uint32_t>(first + i);
      }
      out_.base.triangles.push_back(tri);
      if (want_paint_) out_.trees.push_back(tree_of(p, t, at, index));
      ++index;
    }
  }

  PaintTree tree_of(const ModelPart& p, const pugi::xml_node& t, const std::string& at,
                    std::size_t index) {
    pugi::xml_attribute a = t.attribute(p.paint_attribute.c_str());
    if (!a) a = t.attribute("paint_color");  // Bambu Studio and OrcaSlicer
    if (!a) return {};
    try {
      return decode_paint_tree(a.value(), index);
    } catch (const ParseError& e) {
      // Re-anchor the codec's message to this file and element.
      const std::string full = e.what();
      const std::size_t skip = e.file().size() + 2 + e.where().size() + 2;
      throw ParseError(path_.string(), at,
                       std::string(a.name()) + ": " + full.substr(std::min(skip, full.size())));
    }
  }

  void read_materials(const ModelPart& p) {
    pugi::xml_node chosen;
    for (pugi::xml_node g : child_element(p.model, "resources").children()) {
      if (!is_element(g, "basematerials")) continue;
      if (!chosen) chosen = g;
      if (!materials_group_.empty() && materials_group_ == attribute_named(g, "id").value())
        chosen = g;
    }
    Material index = 0;
    for (pugi::xml_node b : chosen.children()) {
      if (!is_element(b, "base")) continue;
      if (index >= kMaterialCount) break;
      MaterialInfo info;
      info.id = index;
      info.name = attribute_named(b, "name").value();
      info.rgb = parse_color(p, attribute_named(b, "displaycolor").value(), index);
      out_.materials.set(info);
      ++index;
    }
  }

  // "#RRGGBB" or "#RRGGBBAA", either case; alpha is dropped.
  std::array<std::uint8_t, 3> parse_color(const ModelPart& p, const std::string& text, int index) {
    unsigned value = 0;
    const bool shape = text.size() == 7 || text.size() == 9;
    const auto r = std::from_chars(text.data() + 1, text.data() + text.size(), value, 16);
    if (!shape || text[0] != '#' || r.ec != std::errc() || r.ptr != text.data() + text.size()) {
      throw ParseError(path_.string(), p.entry + ", basematerials base " + std::to_string(index),
                       "displaycolor \"" + text + "\" is not #RRGGBB or #RRGGBBAA");
    }
    if (text.size() == 9) value >>= 8;
    return {static_cast<std::uint8_t>(value >> 16), static_cast<std::uint8_t>(value >> 8),
            static_cast<std::uint8_t>(value)};
  }

  fs::path path_;
  ZipReader zip_;
  bool want_paint_;
  double scale_ = 1.0;
  std::map<std::string, std::unique_ptr<ModelPart>> parts_;
  std::string materials_group_;
  Painted3mf out_;
};

}  // namespace

void write_painted_3mf(const fs::path& path, const SubdivisionForest& forest,
                       const MaterialTable& materials) {
  write_3mf_package(path, model_xml(forest, materials));
}

Painted3mf read_painted_3mf(const fs::path& path) { return Reader(path, true).run(); }

TriangleMesh read_3mf_mesh(const fs::path& path) { return Reader(path, false).run().base; }

}  // namespace shotpaint
