#include "shotpaint/geometry/painted_3mf.h"

#include <zip.h>

#include <Eigen/Core>
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <pugixml.hpp>
#include <string>

#include "shotpaint/geometry/atomic_file.h"
#include "shotpaint/geometry/errors.h"

namespace shotpaint {
namespace {

namespace fs = std::filesystem;

constexpr const char* kModelEntry = "3D/3dmodel.model";
constexpr const char* kCoreNamespace = "http://schemas.microsoft.com/3dmanufacturing/core/2015/02";
constexpr const char* kSlic3rNamespace = "http://schemas.slic3r.org/3mf/2017/06";
constexpr const char* kModelRelType = "http://schemas.microsoft.com/3dmanufacturing/2013/01/3dmodel";
constexpr int kMaxComponentDepth = 16;

const char* const kContentTypes =
    "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    "<Types xmlns=\"http://schemas.openxmlformats.org/package/2006/content-types\">\n"
    " <Default Extension=\"rels\" "
    "ContentType=\"application/vnd.openxmlformats-package.relationships+xml\"/>\n"
    " <Default Extension=\"model\" "
    "ContentType=\"application/vnd.ms-package.3dmanufacturing-3dmodel+xml\"/>\n"
    "</Types>\n";

const char* const kRelationships =
    "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    "<Relationships xmlns=\"http://schemas.openxmlformats.org/package/2006/relationships\">\n"
    " <Relationship Target=\"/3D/3dmodel.model\" Id=\"rel0\" "
    "Type=\"http://schemas.microsoft.com/3dmanufacturing/2013/01/3dmodel\"/>\n"
    "</Relationships>\n";

// ---- Writing ---------------------------------------------------------------

// Shortest text that reads back to the same double, independent of the locale.
std::string format_double(double x) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

std::string display_color(const std::array<std::uint8_t, 3>& rgb) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "#%02X%02X%02XFF", rgb[0], rgb[1], rgb[2]);
  return buf;
}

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
  pugi::xml_node model = doc.append_child("model");
  model.append_attribute("unit") = "millimeter";
  model.append_attribute("xml:lang") = "en-US";
  model.append_attribute("xmlns") = kCoreNamespace;
  model.append_attribute("xmlns:slic3rpe") = kSlic3rNamespace;
  pugi::xml_node version = model.append_child("metadata");
  version.append_attribute("name") = "slic3rpe:MmPaintingVersion";
  version.text() = "1";

  pugi::xml_node resources = model.append_child("resources");
  pugi::xml_node group = resources.append_child("basematerials");
  group.append_attribute("id") = "1";
  for (const MaterialInfo& info : materials.all()) {
    pugi::xml_node base = group.append_child("base");
    base.append_attribute("name") = info.name.c_str();
    base.append_attribute("displaycolor") = display_color(info.rgb).c_str();
  }
  pugi::xml_node object = resources.append_child("object");
  object.append_attribute("id") = "2";
  object.append_attribute("type") = "model";
  object.append_attribute("pid") = "1";
  object.append_attribute("pindex") = std::to_string(overall).c_str();
  pugi::xml_node mesh = object.append_child("mesh");
  pugi::xml_node vertices = mesh.append_child("vertices");
  for (VertexId v = 0; v < forest.base_vertex_count(); ++v) {
    const Vec3& p = forest.position(v);
    pugi::xml_node vertex = vertices.append_child("vertex");
    vertex.append_attribute("x") = format_double(p.x()).c_str();
    vertex.append_attribute("y") = format_double(p.y()).c_str();
    vertex.append_attribute("z") = format_double(p.z()).c_str();
  }
  // Vertex order is kept as is: the trees are relative to it.
  pugi::xml_node triangles = mesh.append_child("triangles");
  for (NodeId root = 0; root < forest.base_triangle_count(); ++root) {
    const ForestNode& n = forest.node(root);
    pugi::xml_node tri = triangles.append_child("triangle");
    tri.append_attribute("v1") = n.v[0];
    tri.append_attribute("v2") = n.v[1];
    tri.append_attribute("v3") = n.v[2];
    tri.append_attribute("pid") = "1";
    tri.append_attribute("p1") = static_cast<unsigned>(dominant[root]);
    const std::string paint = mmu_segmentation_of(forest, root);
    if (!paint.empty()) tri.append_attribute("slic3rpe:mmu_segmentation") = paint.c_str();
  }
  model.append_child("build").append_child("item").append_attribute("objectid") = "2";

  struct StringWriter : pugi::xml_writer {
    std::string text;
    void write(const void* data, std::size_t size) override {
      text.append(static_cast<const char*>(data), size);
    }
  } writer;
  doc.save(writer, " ", pugi::format_indent | pugi::format_no_declaration);
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n" + writer.text;
}

void write_zip(const fs::path& path, const std::vector<std::pair<std::string, std::string>>& entries) {
  int code = 0;
  zip_t* zip = zip_open(path.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &code);
  if (!zip) {
    zip_error_t error;
    zip_error_init_with_code(&error, code);
    const std::string message = zip_error_strerror(&error);
    zip_error_fini(&error);
    throw IoError(path.string() + ": cannot create: " + message);
  }
  for (const auto& [name, data] : entries) {
    zip_source_t* source = zip_source_buffer(zip, data.data(), data.size(), 0);
    if (!source || zip_file_add(zip, name.c_str(), source, ZIP_FL_OVERWRITE | ZIP_FL_ENC_UTF_8) < 0) {
      const std::string message = zip_strerror(zip);
      if (source) zip_source_free(source);
      zip_discard(zip);
      throw IoError(path.string() + ": cannot add " + name + ": " + message);
    }
  }
  if (zip_close(zip) < 0) {
    const std::string message = zip_strerror(zip);
    zip_discard(zip);
    throw IoError(path.string() + ": cannot write: " + message);
  }
}

// ---- Reading ---------------------------------------------------------------

class ZipArchive {
 public:
  explicit ZipArchive(const fs::path& path) : path_(path) {
    std::error_code ec;
    if (!fs::exists(path, ec)) throw IoError(path.string() + ": cannot open: no such file");
    if (!fs::is_regular_file(path, ec)) throw IoError(path.string() + ": cannot open: not a file");
    int code = 0;
    zip_ = zip_open(path.c_str(), ZIP_RDONLY, &code);
    if (zip_) return;
    zip_error_t error;
    zip_error_init_with_code(&error, code);
    const std::string message = zip_error_strerror(&error);
    zip_error_fini(&error);
    if (code == ZIP_ER_NOZIP || code == ZIP_ER_INCONS) {
      throw ParseError(path.string(), "byte 0",
                       "not a ZIP archive (a 3MF file is a ZIP package): " + message);
    }
    throw IoError(path.string() + ": cannot open: " + message);
  }
  ~ZipArchive() { zip_discard(zip_); }
  ZipArchive(const ZipArchive&) = delete;
  ZipArchive& operator=(const ZipArchive&) = delete;

  bool has(const std::string& name) const {
    return zip_name_locate(zip_, name.c_str(), ZIP_FL_NOCASE) >= 0;
  }

  std::string read(const std::string& name) const {
    zip_stat_t st;
    zip_stat_init(&st);
    zip_file_t* file = nullptr;
    if (zip_stat(zip_, name.c_str(), ZIP_FL_NOCASE, &st) == 0) {
      file = zip_fopen(zip_, name.c_str(), ZIP_FL_NOCASE);
    }
    if (!file) throw ParseError(path_.string(), name, std::string("cannot read: ") + zip_strerror(zip_));
    std::string data;
    if (st.valid & ZIP_STAT_SIZE) data.reserve(st.size);
    char buf[1 << 16];
    zip_int64_t got = 0;
    while ((got = zip_fread(file, buf, sizeof buf)) > 0) data.append(buf, static_cast<std::size_t>(got));
    const std::string message = got < 0 ? zip_file_strerror(file) : "";
    zip_fclose(file);
    if (got < 0) throw ParseError(path_.string(), name, "cannot decompress: " + message);
    return data;
  }

 private:
  fs::path path_;
  zip_t* zip_ = nullptr;
};

// Element and attribute names are compared without their namespace prefix.
const char* local_name(const char* name) {
  const char* colon = std::strrchr(name, ':');
  return colon ? colon + 1 : name;
}
bool is(const pugi::xml_node& node, const char* name) {
  return node.type() == pugi::node_element && std::strcmp(local_name(node.name()), name) == 0;
}
pugi::xml_node child(const pugi::xml_node& node, const char* name) {
  for (pugi::xml_node c : node.children()) {
    if (is(c, name)) return c;
  }
  return {};
}
pugi::xml_attribute attribute(const pugi::xml_node& node, const char* name) {
  for (pugi::xml_attribute a : node.attributes()) {
    if (std::strcmp(local_name(a.name()), name) == 0 && std::strncmp(a.name(), "xmlns", 5) != 0) {
      return a;
    }
  }
  return {};
}

std::string_view trimmed(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

bool parse_number(std::string_view s, double* out) {
  s = trimmed(s);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  const auto r = std::from_chars(s.data(), s.data() + s.size(), *out);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

bool parse_index(std::string_view s, std::uint64_t* out) {
  s = trimmed(s);
  const auto r = std::from_chars(s.data(), s.data() + s.size(), *out);
  return r.ec == std::errc() && r.ptr == s.data() + s.size() && !s.empty();
}

// An affine map p -> a p + t (3MF writes it as a 4x3 matrix applied to row vectors).
struct Transform {
  Eigen::Matrix3d a = Eigen::Matrix3d::Identity();
  Vec3 t = Vec3::Zero();
  Transform then(const Transform& outer) const { return {outer.a * a, outer.a * t + outer.t}; }
};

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
  Reader(const fs::path& path, bool want_paint) : path_(path), zip_(path), want_paint_(want_paint) {}

  Painted3mf run() {
    const ModelPart& root = part(root_entry());
    scale_ = unit_scale(root);
    const pugi::xml_node build = child(root.model, "build");
    bool any_item = false;
    for (pugi::xml_node item : build.children()) {
      if (!is(item, "item")) continue;
      any_item = true;
      const ModelPart& owner = referenced_part(root, item);
      add_object(owner, required(root, item, "objectid", "<build> <item>"),
                 transform_of(root, item), 0);
    }
    if (!any_item) throw ParseError(path_.string(), root.entry, "the model has no <build> items");
    if (out_.base.triangles.empty()) throw ParseError(path_.string(), root.entry, "the model has no triangles");
    if (want_paint_) read_materials(root);
    return std::move(out_);
  }

 private:
  std::string root_entry() {
    if (zip_.has("_rels/.rels")) {
      pugi::xml_document rels;
      const std::string text = zip_.read("_rels/.rels");
      if (rels.load_buffer(text.data(), text.size())) {
        for (pugi::xml_node r : child(rels, "Relationships").children()) {
          if (!is(r, "Relationship") || std::string(attribute(r, "Type").value()) != kModelRelType) continue;
          std::string target = attribute(r, "Target").value();
          if (!target.empty() && target.front() == '/') target.erase(0, 1);
          if (!target.empty()) return target;
        }
      }
    }
    return kModelEntry;
  }

  const ModelPart& part(const std::string& entry) {
    auto it = parts_.find(entry);
    if (it != parts_.end()) return *it->second;
    if (!zip_.has(entry)) {
      throw ParseError(path_.string(), entry, "the package has no such 3D model part");
    }
    auto p = std::make_unique<ModelPart>();
    p->entry = entry;
    const std::string text = zip_.read(entry);
    const pugi::xml_parse_result r = p->doc.load_buffer(text.data(), text.size());
    if (!r) {
      const auto offset = static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, r.offset));
      const auto line = 1 + std::count(text.begin(), text.begin() + std::min(offset, text.size()), '\n');
      throw ParseError(path_.string(),
                       entry + " line " + std::to_string(line) + " (byte " + std::to_string(offset) + ")",
                       std::string("malformed XML: ") + r.description());
    }
    p->model = child(p->doc, "model");
    if (!p->model) throw ParseError(path_.string(), entry, "no <model> element");
    p->paint_attribute = "slic3rpe:mmu_segmentation";
    for (pugi::xml_attribute a : p->model.attributes()) {
      if (std::strncmp(a.name(), "xmlns:", 6) == 0 && std::string(a.value()) == kSlic3rNamespace) {
        p->paint_attribute = std::string(a.name() + 6) + ":mmu_segmentation";
      }
    }
    for (pugi::xml_node o : child(p->model, "resources").children()) {
      if (is(o, "object")) p->objects[attribute(o, "id").value()] = o;
    }
    return *parts_.emplace(entry, std::move(p)).first->second;
  }

  // The production extension's p:path names another part for a component or item.
  const ModelPart& referenced_part(const ModelPart& from, const pugi::xml_node& node) {
    std::string target = attribute(node, "path").value();
    if (target.empty()) return from;
    if (target.front() == '/') target.erase(0, 1);
    return part(target);
  }

  std::string required(const ModelPart& p, const pugi::xml_node& node, const char* name,
                       const std::string& what) {
    const pugi::xml_attribute a = attribute(node, name);
    if (!a) throw ParseError(path_.string(), p.entry, what + " lacks the attribute " + name);
    return a.value();
  }

  Transform transform_of(const ModelPart& p, const pugi::xml_node& node) {
    Transform x;
    const pugi::xml_attribute a = attribute(node, "transform");
    if (!a) return x;
    double m[12];
    std::string_view rest = a.value();
    for (int k = 0; k < 12; ++k) {
      rest = trimmed(rest);
      const std::size_t stop = std::min(rest.find_first_of(" \t\r\n"), rest.size());
      if (!parse_number(rest.substr(0, stop), &m[k]) || !std::isfinite(m[k])) {
        throw ParseError(path_.string(), p.entry,
                         std::string("transform \"") + a.value() + "\" is not 12 numbers");
      }
      rest.remove_prefix(stop);
    }
    if (!trimmed(rest).empty()) {
      throw ParseError(path_.string(), p.entry,
                       std::string("transform \"") + a.value() + "\" has more than 12 numbers");
    }
    // Row vector times M: x' = x m00 + y m10 + z m20 + m30, and so on.
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) x.a(r, c) = m[3 * c + r];
      x.t[r] = m[9 + r];
    }
    return x;
  }

  double unit_scale(const ModelPart& p) {
    const std::string unit = attribute(p.model, "unit").value();
    static const std::map<std::string, double> kScale = {
        {"", 1.0},         {"millimeter", 1.0}, {"micron", 0.001}, {"centimeter", 10.0},
        {"inch", 25.4},    {"foot", 304.8},     {"meter", 1000.0}};
    const auto it = kScale.find(unit);
    if (it == kScale.end()) throw ParseError(path_.string(), p.entry, "unknown unit \"" + unit + "\"");
    return it->second;
  }

  void add_object(const ModelPart& p, const std::string& id, const Transform& x, int depth) {
    const std::string where = p.entry + ", object " + id;
    if (depth > kMaxComponentDepth) {
      throw ParseError(path_.string(), where, "components nest deeper than 16 levels (a cycle?)");
    }
    const auto it = p.objects.find(id);
    if (it == p.objects.end()) throw ParseError(path_.string(), p.entry, "no object with id " + id);
    const pugi::xml_node object = it->second;
    if (const pugi::xml_node mesh = child(object, "mesh")) {
      add_mesh(p, mesh, where, x);
      if (want_paint_ && materials_group_.empty()) materials_group_ = attribute(object, "pid").value();
    }
    for (pugi::xml_node c : child(object, "components").children()) {
      if (!is(c, "component")) continue;
      add_object(referenced_part(p, c), required(p, c, "objectid", where + " <component>"),
                 transform_of(p, c).then(x), depth + 1);
    }
  }

  void add_mesh(const ModelPart& p, const pugi::xml_node& mesh, const std::string& where,
                const Transform& x) {
    const std::size_t first = out_.base.positions.size();
    std::size_t count = 0;
    for (pugi::xml_node v : child(mesh, "vertices").children()) {
      if (!is(v, "vertex")) continue;
      Vec3 q;
      for (int k = 0; k < 3; ++k) {
        const char* name = k == 0 ? "x" : k == 1 ? "y" : "z";
        const pugi::xml_attribute a = attribute(v, name);
        if (!a || !parse_number(a.value(), &q[k])) {
          throw ParseError(path_.string(), where + ", vertex " + std::to_string(count),
                           std::string("coordinate ") + name + " is missing or not a number");
        }
        if (!std::isfinite(q[k])) {
          throw ParseError(path_.string(), where + ", vertex " + std::to_string(count),
                           std::string("coordinate ") + name + " = " + a.value() + " is not finite");
        }
      }
      out_.base.positions.push_back(scale_ * (x.a * q + x.t));
      ++count;
    }
    std::size_t index = 0;
    for (pugi::xml_node t : child(mesh, "triangles").children()) {
      if (!is(t, "triangle")) continue;
      const std::string at = where + ", triangle " + std::to_string(index);
      Tri tri;
      for (int k = 0; k < 3; ++k) {
        const char* name = k == 0 ? "v1" : k == 1 ? "v2" : "v3";
        std::uint64_t i = 0;
        if (!parse_index(attribute(t, name).value(), &i)) {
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
      throw ParseError(path_.string(), at, std::string(a.name()) + ": " + full.substr(std::min(skip, full.size())));
    }
  }

  void read_materials(const ModelPart& p) {
    pugi::xml_node chosen;
    for (pugi::xml_node g : child(p.model, "resources").children()) {
      if (!is(g, "basematerials")) continue;
      if (!chosen) chosen = g;
      if (!materials_group_.empty() && materials_group_ == attribute(g, "id").value()) chosen = g;
    }
    Material index = 0;
    for (pugi::xml_node b : chosen.children()) {
      if (!is(b, "base")) continue;
      if (index >= kMaterialCount) break;
      MaterialInfo info;
      info.id = index;
      info.name = attribute(b, "name").value();
      info.rgb = parse_color(p, attribute(b, "displaycolor").value(), index);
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
  ZipArchive zip_;
  bool want_paint_;
  double scale_ = 1.0;
  std::map<std::string, std::unique_ptr<ModelPart>> parts_;
  std::string materials_group_;
  Painted3mf out_;
};

}  // namespace

void write_painted_3mf(const fs::path& path, const SubdivisionForest& forest,
                       const MaterialTable& materials) {
  const std::vector<std::pair<std::string, std::string>> entries = {
      {"[Content_Types].xml", kContentTypes},
      {"_rels/.rels", kRelationships},
      {kModelEntry, model_xml(forest, materials)}};
  write_file_atomically(path, [&](const fs::path& temporary) { write_zip(temporary, entries); });
}

Painted3mf read_painted_3mf(const fs::path& path) { return Reader(path, true).run(); }

TriangleMesh read_3mf_mesh(const fs::path& path) { return Reader(path, false).run().base; }

}  // namespace shotpaint
