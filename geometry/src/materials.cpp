#include "shotpaint/geometry/materials.h"

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "shotpaint/geometry/errors.h"

namespace shotpaint {

namespace {

// Chosen by hand so that every pair (base grey included) is at least ~80 apart
// in RGB, which keeps neighbouring paints distinguishable on screen.
constexpr std::array<const char*, kMaterialCount> kDefaultColors = {
    "#808080", "#d62728", "#1f5fd0", "#2ca02c", "#ffd800", "#7a1fc0", "#17c3d6", "#ff7000",
    "#f06ebe", "#7b4a26", "#a8c21a", "#0b1f66", "#00e08a", "#ffffff", "#000000", "#8cb8ff"};

// nlohmann's message starts with an exception tag and its own "line 1,
// column N" position; keep only the description after it.
std::string json_error_detail(const nlohmann::json::parse_error& error) {
  const std::string message = error.what();
  const std::size_t colon = message.find(": ", message.find("parse error"));
  return colon == std::string::npos ? message : message.substr(colon + 2);
}

// nlohmann reports a literal that overflows a double (1e999) without a
// position, but quotes the literal; its first occurrence gives the byte
// (counted from 1, as nlohmann counts).
std::string overflow_position(const nlohmann::json::out_of_range& error,
                              const std::string& content) {
  const std::string message = error.what();
  const std::size_t open = message.find('\'');
  const std::size_t close = message.rfind('\'');
  if (open == std::string::npos || close <= open) return "byte ?";
  const std::size_t at = content.find(message.substr(open + 1, close - open - 1));
  return at == std::string::npos ? "byte ?" : "byte " + std::to_string(at + 1);
}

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

MaterialInfo parse_entry(const nlohmann::json& entry, const std::string& file,
                         const std::string& where) {
  if (!entry.is_object())
    throw ParseError(file, where, "expected an object {\"id\", \"name\", \"color\"}");
  for (const auto& item : entry.items()) {
    const std::string& key = item.key();
    if (key != "id" && key != "name" && key != "color") {
      throw ParseError(file, where, "unknown field \"" + key + "\" (expected id, name, color)");
    }
  }
  for (const char* key : {"id", "name", "color"}) {
    if (!entry.contains(key))
      throw ParseError(file, where, std::string("missing field \"") + key + "\"");
  }

  const nlohmann::json& id = entry["id"];
  if (!id.is_number_integer()) throw ParseError(file, where, "\"id\" must be an integer");
  // nlohmann stores non-negative integers as unsigned, so a signed one is negative.
  const bool negative = !id.is_number_unsigned() && id.get<std::int64_t>() < 0;
  if (negative || id.get<std::uint64_t>() >= static_cast<std::uint64_t>(kMaterialCount)) {
    throw ParseError(file, where,
                     "unknown material id " + id.dump() + " (ids are 0.." +
                         std::to_string(kMaterialCount - 1) + ")");
  }

  const nlohmann::json& name = entry["name"];
  if (!name.is_string()) throw ParseError(file, where, "\"name\" must be a string");
  if (name.get<std::string>().empty()) throw ParseError(file, where, "\"name\" is empty");

  const nlohmann::json& color = entry["color"];
  if (!color.is_string()) throw ParseError(file, where, "\"color\" must be a string \"#rrggbb\"");

  MaterialInfo info;
  info.id = static_cast<Material>(id.get<std::uint64_t>());
  info.name = name.get<std::string>();
  try {
    info.rgb = parse_hex_color(color.get<std::string>());
  } catch (const InvalidInputError& error) {
    throw ParseError(file, where, error.what());
  }
  return info;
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

MaterialTable read_materials_json(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::ifstream stream(path, std::ios::binary);
  if (!stream) throw IoError(file + ": cannot open for reading");
  std::ostringstream content;
  content << stream.rdbuf();
  if (stream.bad()) throw IoError(file + ": read failed");

  nlohmann::json document;
  try {
    document = nlohmann::json::parse(content.str());
  } catch (const nlohmann::json::parse_error& error) {
    throw ParseError(file, "byte " + std::to_string(error.byte),
                     "malformed JSON: " + json_error_detail(error));
  } catch (const nlohmann::json::out_of_range& error) {
    throw ParseError(file, overflow_position(error, content.str()), "number out of range");
  }
  if (!document.is_array()) {
    const std::size_t start = content.str().find_first_not_of(" \t\r\n");
    throw ParseError(file, "byte " + std::to_string(start + 1),
                     "expected a JSON list of materials");
  }

  MaterialTable table;
  std::set<Material> seen;
  for (std::size_t index = 0; index < document.size(); ++index) {
    const std::string where = "entry " + std::to_string(index);
    const MaterialInfo info = parse_entry(document[index], file, where);
    if (!seen.insert(info.id).second) {
      throw ParseError(file, where, "duplicate material id " + std::to_string(info.id));
    }
    table.set(info);
  }
  return table;
}

}  // namespace shotpaint
