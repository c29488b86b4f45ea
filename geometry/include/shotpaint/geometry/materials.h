// The paint materials: id 0 is the base material (painting with it erases),
// ids 1..15 are paints (kMaterialCount, types.h). Each has a name and a
// display colour. Materials files (JSON) are read and written by io/materials_file.h.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "shotpaint/geometry/types.h"

namespace shotpaint {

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

}  // namespace shotpaint
