// ZIP packages of XML parts, as 3MF files are (an OPC package), and the 3MF
// conventions that the painted-3MF (painted_3mf.h) and the bodies-3MF
// (export/formats) readers and writers share: writing and reading named parts,
// XML names compared without their namespace prefix, the common elements of a
// model part, numbers, transforms and units.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <pugixml.hpp>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "shotpaint/geometry/materials.h"
#include "shotpaint/geometry/triangle_mesh.h"

struct zip;  // libzip's archive handle (zip_t)

namespace shotpaint {

// ---- ZIP ---------------------------------------------------------------------

// One part of a package: its name inside the ZIP and its bytes.
struct ZipPart {
  std::string name;
  std::string data;
};

// Writes `parts` as a new ZIP at `path` (replacing a file there), names marked
// UTF-8. Not atomic by itself: call it inside write_file_atomically. Throws
// IoError naming `path` (and the part) when creating, adding or writing fails.
void write_zip(const std::filesystem::path& path, const std::vector<ZipPart>& parts);

// A ZIP archive open for reading. Part names are matched case-insensitively,
// as OPC part names are.
class ZipReader {
 public:
  // Throws IoError when `path` is missing, not a regular file or cannot be
  // opened, ParseError(path, "byte 0", ...) when it is not a ZIP archive.
  explicit ZipReader(const std::filesystem::path& path);
  ~ZipReader();
  ZipReader(const ZipReader&) = delete;
  ZipReader& operator=(const ZipReader&) = delete;

  bool has(const std::string& name) const;
  // The bytes of part `name`. Throws ParseError(path, name, ...) when it is
  // missing or cannot be decompressed (a damaged archive).
  std::string read(const std::string& name) const;

 private:
  std::string file_;
  ::zip* zip_ = nullptr;
};

// ---- XML parts ---------------------------------------------------------------

// Parses `text`, the part `entry` of `file`, into `doc`. Throws
// ParseError(file, "<entry> line L (byte B)", "malformed XML: ...").
void parse_xml_part(const std::string& text, const std::string& file, const std::string& entry,
                    pugi::xml_document* doc);

// `doc` as text: an XML declaration, then the elements indented by one space.
std::string xml_text(const pugi::xml_document& doc);

// Element and attribute names are compared without their namespace prefix:
// writers choose their own prefixes. is_element: `node` is an element named
// `local_name`; child_element: its first such child (null if none);
// attribute_named: the first such attribute, never an xmlns declaration.
bool is_element(const pugi::xml_node& node, const char* local_name);
pugi::xml_node child_element(const pugi::xml_node& node, const char* local_name);
pugi::xml_attribute attribute_named(const pugi::xml_node& node, const char* local_name);

// ---- 3MF ---------------------------------------------------------------------

// Where the model part usually is, the relationship type naming it, and the
// namespace of the core elements in it.
inline constexpr const char* k3mfModelPart = "3D/3dmodel.model";
inline constexpr const char* k3mfModelRelationship =
    "http://schemas.microsoft.com/3dmanufacturing/2013/01/3dmodel";
inline constexpr const char* k3mfCoreNamespace =
    "http://schemas.microsoft.com/3dmanufacturing/core/2015/02";

// Writes a 3MF package atomically: the content types, the relationship naming
// the model part, and `model_xml` as 3D/3dmodel.model. Throws IoError.
void write_3mf_package(const std::filesystem::path& path, const std::string& model_xml);

// Appends the root of a model part to `doc`: <model unit="millimeter"
// xml:lang="en-US" xmlns="core namespace">. Returns it.
pugi::xml_node append_3mf_model(pugi::xml_document& doc);

// Appends <basematerials id="`id`"> to `resources` with one <base name
// displaycolor> per material, in order; colours as "#RRGGBB", or "#RRGGBBFF"
// when `with_alpha`. Returns the group.
pugi::xml_node append_3mf_base_materials(pugi::xml_node resources, const char* id,
                                         std::span<const MaterialInfo> materials, bool with_alpha);

// Appends <vertex x y z> to `vertices`, each coordinate the shortest decimal
// that reads back to the same double, whatever the locale.
void append_3mf_vertex(pugi::xml_node vertices, const Vec3& p);

// Appends <triangle v1 v2 v3> to `triangles`; returns it for more attributes.
pugi::xml_node append_3mf_triangle(pugi::xml_node triangles, const Tri& corners);

// The model part that the package's _rels/.rels names (without a leading
// '/'), or k3mfModelPart when there is no such relationship or it is not XML.
std::string model_part_of(const ZipReader& package);

// A decimal number (surrounding white space and a leading '+' allowed; inf
// and nan parse, check std::isfinite) or an unsigned index; false when `text`
// is anything else.
bool parse_3mf_number(std::string_view text, double* out);
bool parse_3mf_index(std::string_view text, std::uint64_t* out);

// A placement p -> a p + t.
struct Placement {
  Eigen::Matrix3d a = Eigen::Matrix3d::Identity();
  Vec3 t = Vec3::Zero();
  // This placement followed by `outer`.
  Placement then(const Placement& outer) const { return {outer.a * a, outer.a * t + outer.t}; }
};

// A "transform" attribute: twelve finite numbers, a 4x3 matrix applied to row
// vectors; the identity when `transform` is null. Throws ParseError(file,
// where, ...) quoting the attribute when it is not exactly twelve numbers.
Placement parse_3mf_transform(const pugi::xml_attribute& transform, const std::string& file,
                              const std::string& where);

// Millimetres per model unit ("" is millimetres). Throws ParseError(file,
// where, "unknown unit ...") for a unit 3MF does not define.
double millimetres_per_unit(const std::string& unit, const std::string& file,
                            const std::string& where);

}  // namespace shotpaint
