#include "shotpaint/geometry/io/zip_package.h"

#include <zip.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>

#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/io/atomic_file.h"

namespace shotpaint {
namespace {

namespace fs = std::filesystem;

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

std::string libzip_message(int code) {
  zip_error_t error;
  zip_error_init_with_code(&error, code);
  std::string message = zip_error_strerror(&error);
  zip_error_fini(&error);
  return message;
}

const char* local_name(const char* name) {
  const char* colon = std::strrchr(name, ':');
  return colon ? colon + 1 : name;
}

std::string shortest_decimal(double x) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

std::string_view trimmed(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

}  // namespace

// ---- ZIP ---------------------------------------------------------------------

void write_zip(const fs::path& path, const std::vector<ZipPart>& parts) {
  int code = 0;
  zip_t* zip = zip_open(path.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &code);
  if (!zip) throw IoError(path.string() + ": cannot create: " + libzip_message(code));
  for (const ZipPart& part : parts) {
    // libzip reads the buffer only in zip_close, while `parts` is still alive.
    zip_source_t* source = zip_source_buffer(zip, part.data.data(), part.data.size(), 0);
    if (!source ||
        zip_file_add(zip, part.name.c_str(), source, ZIP_FL_OVERWRITE | ZIP_FL_ENC_UTF_8) < 0) {
      const std::string message = zip_strerror(zip);
      if (source) zip_source_free(source);
      zip_discard(zip);
      throw IoError(path.string() + ": cannot add " + part.name + ": " + message);
    }
  }
  if (zip_close(zip) < 0) {
    const std::string message = zip_strerror(zip);
    zip_discard(zip);
    throw IoError(path.string() + ": cannot write: " + message);
  }
}

ZipReader::ZipReader(const fs::path& path) : file_(path.string()) {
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

ZipReader::~ZipReader() { zip_discard(zip_); }

bool ZipReader::has(const std::string& name) const {
  return zip_name_locate(zip_, name.c_str(), ZIP_FL_NOCASE) >= 0;
}

std::string ZipReader::read(const std::string& name) const {
  zip_stat_t st;
  zip_stat_init(&st);
  zip_file_t* file = nullptr;
  if (zip_stat(zip_, name.c_str(), ZIP_FL_NOCASE, &st) == 0) {
    file = zip_fopen(zip_, name.c_str(), ZIP_FL_NOCASE);
  }
  if (!file) throw ParseError(file_, name, std::string("cannot read: ") + zip_strerror(zip_));
  std::string data;
  if (st.valid & ZIP_STAT_SIZE) data.reserve(st.size);
  char buf[1 << 16];
  zip_int64_t got = 0;
  while ((got = zip_fread(file, buf, sizeof buf)) > 0)
    data.append(buf, static_cast<std::size_t>(got));
  const std::string message = got < 0 ? zip_file_strerror(file) : "";
  zip_fclose(file);
  if (got < 0) throw ParseError(file_, name, "cannot decompress: " + message);
  return data;
}

// ---- XML parts ---------------------------------------------------------------

void parse_xml_part(const std::string& text, const std::string& file, const std::string& entry,
                    pugi::xml_document* doc) {
  const pugi::xml_parse_result parsed = doc->load_buffer(text.data(), text.size());
  if (parsed) return;
  const auto offset =
      std::min(static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, parsed.offset)), text.size());
  const auto line =
      1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(offset), '\n');
  throw ParseError(
      file, entry + " line " + std::to_string(line) + " (byte " + std::to_string(offset) + ")",
      std::string("malformed XML: ") + parsed.description());
}

std::string xml_text(const pugi::xml_document& doc) {
  struct StringWriter : pugi::xml_writer {
    std::string text;
    void write(const void* data, std::size_t size) override {
      text.append(static_cast<const char*>(data), size);
    }
  } writer;
  doc.save(writer, " ", pugi::format_indent | pugi::format_no_declaration);
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n" + writer.text;
}

bool is_element(const pugi::xml_node& node, const char* name) {
  return node.type() == pugi::node_element && std::strcmp(local_name(node.name()), name) == 0;
}

pugi::xml_node child_element(const pugi::xml_node& node, const char* name) {
  for (pugi::xml_node c : node.children()) {
    if (is_element(c, name)) return c;
  }
  return {};
}

pugi::xml_attribute attribute_named(const pugi::xml_node& node, const char* name) {
  for (pugi::xml_attribute a : node.attributes()) {
    if (std::strcmp(local_name(a.name()), name) == 0 && std::strncmp(a.name(), "xmlns", 5) != 0) {
      return a;
    }
  }
  return {};
}

// ---- 3MF ---------------------------------------------------------------------

void write_3mf_package(const fs::path& path, const std::string& model_xml) {
  const std::vector<ZipPart> parts = {{"[Content_Types].xml", kContentTypes},
                                      {"_rels/.rels", kRelationships},
                                      {k3mfModelPart, model_xml}};
  write_file_atomically(path, [&](const fs::path& temporary) { write_zip(temporary, parts); });
}

pugi::xml_node append_3mf_model(pugi::xml_document& doc) {
  pugi::xml_node model = doc.append_child("model");
  model.append_attribute("unit") = "millimeter";
  model.append_attribute("xml:lang") = "en-US";
  model.append_attribute("xmlns") = k3mfCoreNamespace;
  return model;
}

pugi::xml_node append_3mf_base_materials(pugi::xml_node resources, const char* id,
                                         std::span<const MaterialInfo> materials, bool with_alpha) {
  pugi::xml_node group = resources.append_child("basematerials");
  group.append_attribute("id") = id;
  for (const MaterialInfo& info : materials) {
    char color[16];
    std::snprintf(color, sizeof color, with_alpha ? "#%02X%02X%02XFF" : "#%02X%02X%02X",
                  info.rgb[0], info.rgb[1], info.rgb[2]);
    pugi::xml_node base = group.append_child("base");
    base.append_attribute("name") = info.name.c_str();
    base.append_attribute("displaycolor") = color;
  }
  return group;
}

void append_3mf_vertex(pugi::xml_node vertices, const Vec3& p) {
  pugi::xml_node vertex = vertices.append_child("vertex");
  vertex.append_attribute("x") = shortest_decimal(p.x()).c_str();
  vertex.append_attribute("y") = shortest_decimal(p.y()).c_str();
  vertex.append_attribute("z") = shortest_decimal(p.z()).c_str();
}

pugi::xml_node append_3mf_triangle(pugi::xml_node triangles, const Tri& corners) {
  pugi::xml_node triangle = triangles.append_child("triangle");
  triangle.append_attribute("v1") = corners[0];
  triangle.append_attribute("v2") = corners[1];
  triangle.append_attribute("v3") = corners[2];
  return triangle;
}

std::string model_part_of(const ZipReader& package) {
  if (!package.has("_rels/.rels")) return k3mfModelPart;
  pugi::xml_document rels;
  const std::string text = package.read("_rels/.rels");
  // A broken relationships part is not fatal: the model usually is where we look next.
  if (!rels.load_buffer(text.data(), text.size())) return k3mfModelPart;
  for (pugi::xml_node r : child_element(rels, "Relationships").children()) {
    if (!is_element(r, "Relationship") ||
        std::string(attribute_named(r, "Type").value()) != k3mfModelRelationship) {
      continue;
    }
    std::string target = attribute_named(r, "Target").value();
    if (!target.empty() && target.front() == '/') target.erase(0, 1);
    if (!target.empty()) return target;
  }
  return k3mfModelPart;
}

bool parse_3mf_number(std::string_view s, double* out) {
  s = trimmed(s);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  const auto r = std::from_chars(s.data(), s.data() + s.size(), *out);
  return !s.empty() && r.ec == std::errc() && r.ptr == s.data() + s.size();
}

bool parse_3mf_index(std::string_view s, std::uint64_t* out) {
  s = trimmed(s);
  const auto r = std::from_chars(s.data(), s.data() + s.size(), *out);
  return !s.empty() && r.ec == std::errc() && r.ptr == s.data() + s.size();
}

Placement parse_3mf_transform(const pugi::xml_attribute& transform, const std::string& file,
                              const std::string& where) {
  Placement x;
  if (!transform) return x;
  double m[12];
  std::string_view rest = transform.value();
  for (double& value : m) {
    rest = trimmed(rest);
    const std::size_t stop = std::min(rest.find_first_of(" \t\r\n"), rest.size());
    if (!parse_3mf_number(rest.substr(0, stop), &value) || !std::isfinite(value)) {
      throw ParseError(file, where,
                       std::string("transform \"") + transform.value() + "\" is not 12 numbers");
    }
    rest.remove_prefix(stop);
  }
  if (!trimmed(rest).empty()) {
    throw ParseError(
        file, where,
        std::string("transform \"") + transform.value() + "\" has more than 12 numbers");
  }
  // Row vector times M: x' = x m00 + y m10 + z m20 + m30, and so on.
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) x.a(r, c) = m[3 * c + r];
    x.t[r] = m[9 + r];
  }
  return x;
}

double millimetres_per_unit(const std::string& unit, const std::string& file,
                            const std::string& where) {
  static const std::map<std::string, double> kMillimetres = {
      {"", 1.0},      {"millimeter", 1.0}, {"micron", 0.001}, {"centimeter", 10.0},
      {"inch", 25.4}, {"foot", 304.8},     {"meter", 1000.0}};
  const auto it = kMillimetres.find(unit);
  if (it == kMillimetres.end()) throw ParseError(file, where, "unknown unit \"" + unit + "\"");
  return it->second;
}

}  // namespace shotpaint
