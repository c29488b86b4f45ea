// `shotpaint trim`: the semi-automatic trim (mesh-painting paper, Fig. 9c) on
// a saved painting. A stretch of a region's boundary, marked by two points on
// it, is moved onto a line drawn on the surface (given as JSON); the painting
// is written back as 3MF.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "cli_support.h"
#include "commands.h"
#include "shotpaint/geometry/boundary/boundary_trim.h"
#include "shotpaint/geometry/boundary/trim_resolution.h"
#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/io/painted_3mf.h"

namespace shotpaint::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct TrimArgs {
  std::string input, line, output;
  // Numbers are taken as text and parsed here, as in `boundary`: CLI11's own
  // conversion errors take two lines, and it lets "nan" through.
  std::string region, edge_length;
  bool region_given = false, edge_length_given = false;  // an empty value is still given
  bool summary = false;
};

struct LineFile {
  Vec3 from = Vec3::Zero();
  Vec3 to = Vec3::Zero();
  std::vector<Vec3> line;
  std::optional<Material> region;
};

constexpr const char* kLineShape =
    "{\"from\": [x, y, z], \"to\": [x, y, z], \"line\": [[x, y, z], ...], \"region\": 1}";

// Material ids are 0..kMaterialCount-1; the kernel checks the rest.
Material parse_material(const std::string& option, const std::string& text) {
  int value = -1;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || r.ec != std::errc() || r.ptr != text.data() + text.size() || value < 0 ||
      value >= kMaterialCount) {
    throw InvalidInputError(option + ": \"" + text + "\" is not a material id (0.." +
                            std::to_string(kMaterialCount - 1) + ")");
  }
  return static_cast<Material>(value);
}

// "line L, column C" of a byte offset (counted from 0), as an editor shows it.
std::string line_and_column(const std::string& content, std::size_t offset) {
  offset = std::min(offset, content.size());
  const std::size_t line = 1 + std::count(content.begin(), content.begin() + offset, '\n');
  const std::size_t start = content.rfind('\n', offset == 0 ? 0 : offset - 1);
  const std::size_t column =
      start == std::string::npos || offset == 0 ? offset + 1 : offset - start;
  return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

// nlohmann's message repeats a tag and its own position before the
// description; the position is given separately.
std::string after_position(const std::string& message) {
  const std::size_t at = message.find(": ", message.find("parse error"));
  return at == std::string::npos ? message : message.substr(at + 2);
}

json parse_json_file(const std::string& file) {
  std::error_code ec;
  if (fs::is_directory(file, ec)) throw IoError(file + ": is a folder, not a line file");
  std::ifstream stream(file, std::ios::binary);
  if (!stream) throw IoError(file + ": cannot open for reading");
  std::ostringstream buffer;
  buffer << stream.rdbuf();
  if (stream.bad()) throw IoError(file + ": read failed");
  const std::string content = buffer.str();
  try {
    return json::parse(content);
  } catch (const json::parse_error& e) {
    // nlohmann counts bytes from 1 and points one past an unexpected end.
    const std::size_t byte = e.byte == 0 ? 0 : e.byte - 1;
    throw ParseError(file, line_and_column(content, byte),
                     "not valid JSON: " + after_position(e.what()));
  } catch (const json::out_of_range& e) {
    // A literal too large for a double (1e999): nlohmann quotes it but gives
    // no position, so look for it.
    const std::string message = e.what();
    const std::size_t open = message.find('\''), close = message.rfind('\'');
    std::string where = "somewhere", literal = "a number";
    if (open != std::string::npos && close > open) {
      literal = message.substr(open + 1, close - open - 1);
      const std::size_t at = content.find(literal);
      if (at != std::string::npos) where = line_and_column(content, at);
    }
    throw ParseError(file, where, literal + " is too large: coordinates must be finite numbers");
  }
}

std::string kind_of(const json& value) {
  if (value.is_array()) return "a list of " + std::to_string(value.size());
  if (value.is_number()) return "a number";
  if (value.is_string()) return "a string";
  if (value.is_object()) return "an object";
  if (value.is_boolean()) return "a boolean";
  return "null";
}

Vec3 parse_point(const json& value, const std::string& file, const std::string& where) {
  if (!value.is_array() || value.size() != 3) {
    throw ParseError(file, where, "expected a point [x, y, z], got " + kind_of(value));
  }
  Vec3 p;
  for (int k = 0; k < 3; ++k) {
    const char* axis = k == 0 ? "x" : k == 1 ? "y" : "z";
    if (!value[k].is_number()) {
      throw ParseError(file, where,
                       std::string(axis) + " is " + kind_of(value[k]) + ", not a number");
    }
    p[k] = value[k].get<double>();
    // JSON has no NaN or infinity; this catches what a double cannot hold.
    if (!std::isfinite(p[k])) throw ParseError(file, where, std::string(axis) + " is not finite");
  }
  return p;
}

LineFile read_line_file(const std::string& file) {
  const json document = parse_json_file(file);
  if (!document.is_object()) {
    throw ParseError(
        file, "top level",
        "expected an object " + std::string(kLineShape) + ", got " + kind_of(document));
  }
  for (const auto& item : document.items()) {
    if (item.key() != "from" && item.key() != "to" && item.key() != "line" &&
        item.key() != "region") {
      throw ParseError(file, "\"" + item.key() + "\"",
                       "unknown field (expected from, to, line and optionally region)");
    }
  }
  for (const char* key : {"from", "to", "line"}) {
    if (!document.contains(key)) {
      throw ParseError(file, "top level",
                       std::string("missing field \"") + key + "\"; expected " + kLineShape);
    }
  }
  LineFile out;
  out.from = parse_point(document["from"], file, "\"from\"");
  out.to = parse_point(document["to"], file, "\"to\"");
  const json& line = document["line"];
  if (!line.is_array()) {
    throw ParseError(file, "\"line\"",
                     "expected a list of points [[x, y, z], ...], got " + kind_of(line));
  }
  if (line.empty()) throw ParseError(file, "\"line\"", "has no points (at least 1 is needed)");
  for (std::size_t i = 0; i < line.size(); ++i) {
    out.line.push_back(parse_point(line[i], file, "\"line\" point " + std::to_string(i)));
  }
  if (document.contains("region")) {
    const json& region = document["region"];
    if (!region.is_number_integer() || region.get<long long>() < 0 ||
        region.get<long long>() >= kMaterialCount) {
      throw ParseError(file, "\"region\"",
                       "expected a material id 0.." + std::to_string(kMaterialCount - 1) +
                           ", got " + (region.is_number() ? region.dump() : kind_of(region)));
    }
    out.region = static_cast<Material>(region.get<int>());
  }
  return out;
}

// Checked before the part is read, so a typo in -o costs nothing; the writer
// itself is atomic, so a failure later leaves no file and replaces none.
void check_output(const std::string& output) {
  if (output.empty()) throw InvalidInputError("-o: the file name is empty");
  const fs::path target(output);
  const fs::path folder = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) {
    throw IoError(output + ": folder " + folder.string() + " does not exist");
  }
  if (fs::is_directory(target, ec)) throw IoError(output + ": is a folder");
}

void run_trim(const TrimArgs& a) {
  // Everything that can be checked without the part is checked first.
  TrimOptions options;
  if (a.edge_length_given) {
    options.max_edge_length = parse_number("--edge-length", a.edge_length);
    if (!(options.max_edge_length > 0.0) || !std::isfinite(options.max_edge_length)) {
      throw InvalidInputError("--edge-length must be a positive length, got " + a.edge_length);
    }
  }
  std::optional<Material> region_option;
  if (a.region_given) region_option = parse_material("--region", a.region);
  const LineFile line = read_line_file(a.line);
  check_output(a.output);

  LoadedPart part = load_part(a.input, BrushOptions{});
  TrimRequest request;
  request.from = line.from;
  request.to = line.to;
  request.line = line.line;
  request.region = region_option ? *region_option : line.region.value_or(1);
  const int region = request.region;
  const std::string where = region_option ? " (--region)"
                            : line.region ? " (\"region\" in " + a.line + ")"
                                          : "";

  // The trimmed stretch comes out as fine as the rest of the boundary, and
  // from/to may stray from it by the two leaves (snap_factor) that the
  // staircase itself strays from the brush's edge. Without a boundary there
  // is nothing to trim, whatever --edge-length says.
  try {
    const double resolution = trim_edge_length(part.mesh->forest(), request.region,
                                               "material " + std::to_string(region) + where);
    if (!a.edge_length_given) options.max_edge_length = resolution;
  } catch (const InvalidInputError& e) {
    throw InvalidInputError(a.input + ": " + e.what());
  }

  const auto areas_before = part.mesh->material_areas();
  const std::size_t leaves_before = part.mesh->forest().leaf_count();
  TrimResult result;
  try {
    part.mesh->edit_as_step([&](SubdivisionForest& forest) {
      result = trim_boundary(forest, part.mesh->surface(), request, options);
    });
  } catch (const InvalidInputError& e) {
    // What the kernel refuses is the request: the points and line of the line file.
    throw InvalidInputError(a.line + ": " + e.what());
  } catch (const TopologyError& e) {
    throw TopologyError(a.input + ": " + e.what());
  }
  write_painted_3mf(a.output, part.mesh->forest(), part.materials);

  const auto areas_after = part.mesh->material_areas();
  const long long net_leaves = static_cast<long long>(part.mesh->forest().leaf_count()) -
                               static_cast<long long>(leaves_before);
  std::cout << "Trimmed " << a.input << ": material " << region << " against " << int{result.other}
            << ": trimmed " << result.trimmed << " leaves, extended " << result.extended
            << ", stretch " << number(result.stretch_length) << " replaced, " << result.leaves_added
            << " leaves added by refinement (net " << (net_leaves >= 0 ? "+" : "") << net_leaves
            << " after merging back; d' " << number(options.max_edge_length)
            << (a.edge_length_given ? "" : ", the median boundary leaf") << "); area of material "
            << region << " " << number(areas_before[request.region]) << " -> "
            << number(areas_after[request.region]) << "; wrote " << a.output << "\n";
  if (a.summary) print_summary(std::cout, describe(*part.mesh, part.materials));
}

}  // namespace

void add_trim_command(CLI::App& app) {
  auto args = std::make_shared<TrimArgs>();
  CLI::App* cmd = app.add_subcommand(
      "trim",
      "Move a stretch of a painted region's boundary onto a line drawn on the surface "
      "(trims the region where the line runs inside it, extends it where it runs outside)");
  cmd->add_option("input", args->input, "Painted model (.3mf), as written by 'shotpaint paint'")
      ->required();
  cmd->add_option("--line", args->line,
                  std::string("The stretch and its new course, JSON: ") + kLineShape +
                      "; from and to lie on the boundary (within 2 d'), the line on the surface "
                      "from one to the other; region is optional")
      ->required()
      ->type_name("LINE.json");
  cmd->add_option("-o,--output", args->output,
                  "Trimmed painting to write (.3mf); may be the input itself")
      ->required();
  CLI::Option* region =
      cmd->add_option("--region", args->region,
                      "Material whose boundary is moved (overrides \"region\" in the line file; "
                      "default 1)")
          ->type_name("ID");
  CLI::Option* edge_length =
      cmd->add_option("--edge-length", args->edge_length,
                      "d': longest leaf edge along the new stretch, in model units (default: the "
                      "painting's own resolution, the median longest edge of the region's "
                      "leaves along its boundary)")
          ->type_name("LENGTH");
  cmd->add_flag("--summary", args->summary,
                "Also print triangles and painted area per material after the trim");
  cmd->callback([args, region, edge_length] {
    args->region_given = region->count() > 0;
    args->edge_length_given = edge_length->count() > 0;
    run_trim(*args);
  });
}

}  // namespace shotpaint::cli
