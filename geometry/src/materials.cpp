#include "shotpaint/geometry/materials.h"

#include <cstdio>

#include "shotpaint/geometry/errors.h"

namespace shotpaint {

namespace {

// Chosen by hand so that every pair (base grey included) is at least ~80 apart
// in RGB, which keeps neighbouring paints distinguishable on screen.
constexpr std::array<const char*, kMaterialCount> kDefaultColors = {
    "#808080", "#d62728", "#1f5fd0", "#2ca02c", "#ffd800", "#7a1fc0", "#17c3d6", "#ff7000",
    "#f06ebe", "#7b4a26", "#a8c21a", "#0b1f66", "#00e08a", "#ffffff", "#000000", "#8cb8ff"};

int hex_digit_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

void check_id(Material id) {
  if (id >= kMaterialCount) {
    throw InvalidInputError("material id " + std::to_string(id) + " is outside 0.." +
                            std::to_string(kMaterialCount - 1));
  }
}

}  // namespace

std::array<std::uint8_t, 3> parse_hex_color(const std::string& text) {
  const auto fail = [&text]() {
    return InvalidInputError("colour \"" + text + "\" is not of the form #rrggbb");
  };
  if (text.size() != 7 || text[0] != '#') throw fail();
  std::array<std::uint8_t, 3> rgb{};
  for (int channel = 0; channel < 3; ++channel) {
    const int high = hex_digit_value(text[1 + 2 * channel]);
    const int low = hex_digit_value(text[2 + 2 * channel]);
    if (high < 0 || low < 0) throw fail();
    rgb[channel] = static_cast<std::uint8_t>(high * 16 + low);
  }
  return rgb;
}

std::string format_hex_color(const std::array<std::uint8_t, 3>& rgb) {
  char buffer[8];
  std::snprintf(buffer, sizeof buffer, "#%02x%02x%02x", rgb[0], rgb[1], rgb[2]);
  return buffer;
}

MaterialTable::MaterialTable() {
  for (int id = 0; id < kMaterialCount; ++id) {
    MaterialInfo& info = table_[id];
    info.id = static_cast<Material>(id);
    info.name = id == 0 ? "Base" : "Paint " + std::to_string(id);
    info.rgb = parse_hex_color(kDefaultColors[id]);
  }
}

const MaterialInfo& MaterialTable::at(Material id) const {
  check_id(id);
  return table_[id];
}

void MaterialTable::set(const MaterialInfo& info) {
  check_id(info.id);
  table_[info.id] = info;
}

}  // namespace shotpaint
