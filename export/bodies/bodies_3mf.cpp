#include "bodies_3mf.h"

#include <zip.h>

#include <Eigen/Core>
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <pugixml.hpp>
#include <string>
#include <string_view>
#include <utility>

#include "shotpaint/geometry/atomic_file.h"
#include "shotpaint/geometry/errors.h"

namespace shotpaint {
namespace {

namespace fs = std::filesystem;

constexpr const char* kModelEntry = "3D/3dmodel.model";
constexpr const char* kCoreNamespace = "http://schemas.microsoft.com/3dmanufacturing/core/2015/02";
constexpr const char* kModelRelType =
    "http://schemas.microsoft.com/3dmanufacturing/2013/01/3dmodel";
constexpr const char* kMaterialsGroupId = "1";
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

// Shortest text that reads back to the same double, whatever the locale.
std::string format_double(double x) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

std::string display_color(const std::array<std::uint8_t, 3>& rgb) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "#%02X%02X%02X", rgb[0], rgb[1], rgb[2]);
  return buf;
}

std::string model_xml(const std::vector<MeshBody>& bodies, const std::vector<MaterialInfo>& group) {
  pugi::xml_document doc;
  pugi::xml_node model = doc.append_child("model");
  model.append_attribute("unit") = "millimeter";
  model.append_attribute("xml:lang") = "en-US";
  model.append_attribute("xmlns") = kCoreNamespace;
  pugi::xml_node application = model.append_child("metadata");
  application.append_attribute("name") = "Application";
  application.text() = "Shotpaint";

  pugi::xml_node resources = model.append_child("resources");
  pugi::xml_node materials = resources.append_child("basematerials");
  materials.append_attribute("id") = kMaterialsGroupId;
  for (const MaterialInfo& info : group) {
    pugi::xml_node base = materials.append_child("base");
    base.append_attribute("name") = info.name.c_str();
    base.append_attribute("displaycolor") = display_color(info.rgb).c_str();
  }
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
    for (const Vec3& p : body.mesh.positions) {
      pugi::xml_node vertex = vertices.append_child("vertex");
      vertex.append_attribute("x") = format_double(p.x()).c_str();
      vertex.append_attribute("y") = format_double(p.y()).c_str();
      vertex.append_attribute("z") = format_double(p.z()).c_str();
    }
    pugi::xml_node triangles = mesh.append_child("triangles");
    for (const Tri& t : body.mesh.triangles) {
      pugi::xml_node tri = triangles.append_child("triangle");
      tri.append_attribute("v1") = t[0];
      tri.append_attribute("v2") = t[1];
      tri.append_attribute("v3") = t[2];
    }
    build.append_child("item").append_attribute("objectid") = id.c_str();
  }
  struct StringWriter : pugi::xml_writer {
    std::string text;
    void write(const void* data, std::size_t size) override {
      text.append(static_cast<const char*>(data), size);
    }
  } writer;
  doc.save(writer, " ", pugi::format_indent | pugi::format_no_declaration);
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n" + writer.text;
}

std::string libzip_message(int code) {
  zip_error_t error;
  zip_error_init_with_code(&error, code);
  std::string message = zip_error_strerror(&error);
  zip_error_fini(&error);
  return message;
}

void write_package(const fs::path& path,
                   const std::vector<std::pair<std::string, std::string>>& parts) {
  int code = 0;
  zip_t* zip = zip_open(path.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &code);
  if (!zip) throw IoError(path.string() + ": cannot create: " + libzip_message(code));
  for (const auto& [name, data] : parts) {
    zip_source_t* source = zip_source_buffer(zip, data.data(), data.size(), 0);
    if (!source ||
        zip_file_add(zip, name.c_str(), source, ZIP_FL_OVERWRITE | ZIP_FL_ENC_UTF_8) < 0) {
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

// The ZIP package, open for reading; entries are looked up case-insensitively
// as OPC part names are.
class Package {
 public:
  explicit Package(const fs::path& path) : file_(path.string()) {
    std::error_code ec;
    if (!fs::exists(path, ec)) throw IoError(file_ + ": cannot open: no such file");
    if (!fs::is_regular_file(path, ec)) throw IoError(file_ + ": cannot open: not a regular file");
    int code = 0;
    zip_ = zip_open(path.c_str(), ZIP_RDONLY, &code);
    if (zip_) return;
    if (code == ZIP_ER_NOZIP || code == ZIP_ER_INCONS) {
      throw ParseError(file_, "byte 0",
                       "not a ZIP archive (a 3MF file is a ZIP package): " + libzip_message(code));
    }
    throw IoError(file_ + ": cannot open: " + libzip_message(code));
  }
  ~Package() { zip_discard(zip_); }
  Package(const Package&) = delete;
  Package& operator=(const Package&) = delete;

  bool has(const std::string& entry) const {
    return zip_name_locate(zip_, entry.c_str(), ZIP_FL_NOCASE) >= 0;
  }

  std::string read(const std::string& entry) const {
    zip_file_t* part = zip_fopen(zip_, entry.c_str(), ZIP_FL_NOCASE);
    if (!part)
      throw ParseError(file_, entry, std::string("cannot open the entry: ") + zip_strerror(zip_));
    std::string data;
    char buf[1 << 16];
    zip_int64_t got = 0;
    while ((got = zip_fread(part, buf, sizeof buf)) > 0)
      data.append(buf, static_cast<std::size_t>(got));
    const std::string message = got < 0 ? zip_file_strerror(part) : "";
    zip_fclose(part);
    if (got < 0) throw ParseError(file_, entry, "cannot decompress: " + message);
    return data;
  }

 private:
  std::string file_;
  zip_t* zip_ = nullptr;
};

// Names are compared without their namespace prefix: writers choose their own.
bool is(const pugi::xml_node& node, const char* name) {
  if (node.type() != pugi::node_element) return false;
  const char* colon = std::strrchr(node.name(), ':');
  return std::strcmp(colon ? colon + 1 : node.name(), name) == 0;
}
pugi::xml_node child(const pugi::xml_node& node, const char* name) {
  for (pugi::xml_node c : node.children()) {
    if (is(c, name)) return c;
  }
  return {};
}

std::string_view trimmed(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

bool parse_double(std::string_view s, double* out) {
  s = trimmed(s);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  const auto r = std::from_chars(s.data(), s.data() + s.size(), *out);
  return !s.empty() && r.ec == std::errc() && r.ptr == s.data() + s.size() && std::isfinite(*out);
}

bool parse_unsigned(std::string_view s, std::uint64_t* out) {
  s = trimmed(s);
  const auto r = std::from_chars(s.data(), s.data() + s.size(), *out);
  return !s.empty() && r.ec == std::errc() && r.ptr == s.data() + s.size();
}

// p -> a p + t; 3MF writes it as twelve numbers, a 4x3 matrix for row vectors.
struct Affine {
  Eigen::Matrix3d a = Eigen::Matrix3d::Identity();
  Vec3 t = Vec3::Zero();
  Affine then(const Affine& outer) const { return {outer.a * a, outer.a * t + outer.t}; }
};

class BodiesReader {
 public:
  explicit BodiesReader(const fs::path& path) : file_(path.string()), package_(path) {}

  std::vector<MeshBody> run() {
    entry_ = root_entry();
    if (!package_.has(entry_)) throw ParseError(file_, entry_, "the package has no 3D model part");
    const std::string text = package_.read(entry_);
    const pugi::xml_parse_result parsed = doc_.load_buffer(text.data(), text.size());
    if (!parsed) {
      const auto offset = std::min(
          static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, parsed.offset)), text.size());
      const auto line =
          1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(offset), '\n');
      throw ParseError(
          file_,
          entry_ + " line " + std::to_string(line) + " (byte " + std::to_string(offset) + ")",
          std::string("malformed XML: ") + parsed.description());
    }
    const pugi::xml_node model = child(doc_, "model");
    if (!model) throw ParseError(file_, entry_, "no <model> element");
    scale_ = unit_scale(model);
    for (pugi::xml_node r : child(model, "resources").children()) {
      if (r.type() == pugi::node_element) resources_[r.attribute("id").value()] = r;
    }
    std::vector<MeshBody> bodies;
    std::size_t item_index = 0;
    for (pugi::xml_node item : child(model, "build").children()) {
      if (!is(item, "item")) continue;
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
  // The model part named by the package relationships, or the usual one.
  std::string root_entry() {
    if (!package_.has("_rels/.rels")) return kModelEntry;
    pugi::xml_document rels;
    const std::string text = package_.read("_rels/.rels");
    if (!rels.load_buffer(text.data(), text.size())) return kModelEntry;
    for (pugi::xml_node r : child(rels, "Relationships").children()) {
      if (!is(r, "Relationship") || std::string(r.attribute("Type").value()) != kModelRelType)
        continue;
      std::string target = r.attribute("Target").value();
      if (!target.empty() && target.front() == '/') target.erase(0, 1);
      if (!target.empty()) return target;
    }
    return kModelEntry;
  }

  std::string required(const pugi::xml_node& node, const char* name, const std::string& where) {
    const pugi::xml_attribute a = node.attribute(name);
    if (!a)
      throw ParseError(file_, where,
                       std::string("<") + node.name() + "> lacks the attribute " + name);
    return a.value();
  }

  pugi::xml_node object_by_id(const std::string& id, const std::string& where) {
    const auto it = resources_.find(id);
    if (it == resources_.end() || !is(it->second, "object")) {
      throw ParseError(file_, where, "no <object> with id " + id);
    }
    return it->second;
  }

  double unit_scale(const pugi::xml_node& model) {
    static const std::map<std::string, double> kMillimetres = {
        {"", 1.0},      {"millimeter", 1.0}, {"micron", 0.001}, {"centimeter", 10.0},
        {"inch", 25.4}, {"foot", 304.8},     {"meter", 1000.0}};
    const std::string unit = model.attribute("unit").value();
    const auto it = kMillimetres.find(unit);
    if (it == kMillimetres.end()) throw ParseError(file_, entry_, "unknown unit \"" + unit + "\"");
    return it->second;
  }

  Affine transform_of(const pugi::xml_node& node, const std::string& where) {
    Affine x;
    const pugi::xml_attribute a = node.attribute("transform");
    if (!a) return x;
    double m[12];
    std::string_view rest = a.value();
    for (double& value : m) {
      rest = trimmed(rest);
      const std::size_t stop = std::min(rest.find_first_of(" \t\r\n"), rest.size());
      if (!parse_double(rest.substr(0, stop), &value)) {
        throw ParseError(file_, where,
                         std::string("transform \"") + a.value() + "\" is not 12 numbers");
      }
      rest.remove_prefix(stop);
    }
    if (!trimmed(rest).empty()) {
      throw ParseError(file_, where,
                       std::string("transform \"") + a.value() + "\" has more than 12 numbers");
    }
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) x.a(r, c) = m[3 * c + r];
      x.t[r] = m[9 + r];
    }
    return x;
  }

  MaterialInfo material_of(const pugi::xml_node& object, const std::string& where) {
    MaterialInfo info;  // the base material 0 when the object names none
    const pugi::xml_attribute pid = object.attribute("pid");
    if (!pid) return info;
    const auto it = resources_.find(pid.value());
    if (it == resources_.end())
      throw ParseError(file_, where, std::string("pid ") + pid.value() + " names no resource");
    if (!is(it->second, "basematerials"))
      return info;  // a colour group or texture: no named material
    std::uint64_t pindex = 0;
    const pugi::xml_attribute pindex_text = object.attribute("pindex");
    if (pindex_text && !parse_unsigned(pindex_text.value(), &pindex)) {
      throw ParseError(file_, where,
                       std::string("pindex \"") + pindex_text.value() + "\" is not an index");
    }
    std::vector<pugi::xml_node> bases;
    for (pugi::xml_node b : it->second.children()) {
      if (is(b, "base")) bases.push_back(b);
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
  void add_geometry(const pugi::xml_node& object, const std::string& id, const Affine& x, int depth,
                    TriangleMesh* out) {
    const std::string where = entry_ + ", object " + id;
    if (depth > kMaxComponentDepth) {
      throw ParseError(file_, where,
                       "components nest deeper than " + std::to_string(kMaxComponentDepth) +
                           " levels (a cycle?)");
    }
    if (const pugi::xml_node mesh = child(object, "mesh")) {
      add_mesh(mesh, where, x, out);
      return;
    }
    const pugi::xml_node components = child(object, "components");
    if (!components)
      throw ParseError(file_, where, "the object has neither <mesh> nor <components>");
    for (pugi::xml_node c : components.children()) {
      if (!is(c, "component")) continue;
      const std::string part_id = required(c, "objectid", where + " <component>");
      add_geometry(object_by_id(part_id, where), part_id, transform_of(c, where).then(x), depth + 1,
                   out);
    }
  }

  void add_mesh(const pugi::xml_node& mesh, const std::string& where, const Affine& x,
                TriangleMesh* out) {
    const std::size_t first = out->positions.size();
    std::size_t count = 0;
    for (pugi::xml_node v : child(mesh, "vertices").children()) {
      if (!is(v, "vertex")) continue;
      Vec3 q;
      for (int k = 0; k < 3; ++k) {
        const char* name = k == 0 ? "x" : k == 1 ? "y" : "z";
        const pugi::xml_attribute a = v.attribute(name);
        if (!a || !parse_double(a.value(), &q[k])) {
          throw ParseError(file_, where + ", vertex " + std::to_string(count),
                           std::string("coordinate ") + name + " = \"" + a.value() +
                               "\" is missing or not a finite number");
        }
      }
      out->positions.push_back(scale_ * (x.a * q + x.t));
      ++count;
    }
    std::size_t index = 0;
    for (pugi::xml_node t : child(mesh, "triangles").children()) {
      if (!is(t, "triangle")) continue;
      const std::string at = where + ", triangle " + std::to_string(index++);
      Tri tri;
      for (int k = 0; k < 3; ++k) {
        const char* name = k == 0 ? "v1" : k == 1 ? "v2" : "v3";
        std::uint64_t i = 0;
        if (!parse_unsigned(t.attribute(name).value(), &i)) {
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
  Package package_;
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
  const std::vector<std::pair<std::string, std::string>> parts = {
      {"[Content_Types].xml", kContentTypes},
      {"_rels/.rels", kRelationships},
      {kModelEntry, model_xml(bodies, group)}};
  write_file_atomically(path, [&](const fs::path& temporary) { write_package(temporary, parts); });
}

std::vector<MeshBody> read_bodies_3mf(const fs::path& path) { return BodiesReader(path).run(); }

}  // namespace shotpaint
