// The paint materials: id 0 is the base material (painting with it erases),
// ids 1..15 are paints. Each has a name and a display colour. Sixteen is what
// PrusaSlicer's painting encoding carries.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "shotpaint/geometry/subdivision_forest.h"

namespace shotpaint {

inline constexpr int kMaterialCount = 16;

struct MaterialInfo {
  Material id = 0;
  std::string name;
  std::array<std::uint8_t, 3> rgb{};
};

// "#rrggbb" <-> rgb; parse throws InvalidInputError on anything else.
std::array<std::uint8_t, 3> parse_hex_color(const std::string& text);
std::string format_hex_color(const std::array<std::uint8_t, 3>& rgb);

class MaterialTable {
 public:
  // Sixteen defaults: "Base" grey and fifteen distinct paint colours.
  MaterialTable();
  const MaterialInfo& at(Material id) const;  // throws InvalidInputError when id >= 16
  void set(const MaterialInfo& info);         // throws InvalidInputError when id >= 16
  const std::array<MaterialInfo, kMaterialCount>& all() const { return table_; }

 private:
  std::array<MaterialInfo, kMaterialCount> table_;
};

// Reads a JSON list of {"id": 1, "name": "TPE grip", "color": "#2060c0"} over
// the defaults. Throws ParseError (with the list index) or IoError.
MaterialTable read_materials_json(const std::filesystem::path& path);

}  // namespace shotpaint
