#include "shotpaint/geometry/io/materials_file.h"

#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "json_errors.h"
#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/io/atomic_file.h"

namespace shotpaint {

namespace {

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

void write_materials_json(const std::filesystem::path& path, const MaterialTable& materials,
                          Material last) {
  if (last >= kMaterialCount) {
    throw InvalidInputError("materials: the last id " + std::to_string(int{last}) +
                            " is outside 0.." + std::to_string(kMaterialCount - 1));
  }
  nlohmann::json list = nlohmann::json::array();
  for (Material m = 0; m <= last; ++m) {
    const MaterialInfo& info = materials.at(m);
    list.push_back({{"id", info.id}, {"name", info.name}, {"color", format_hex_color(info.rgb)}});
  }
  write_bytes_atomically(path, list.dump(2) + "\n");
}

}  // namespace shotpaint
