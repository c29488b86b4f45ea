#include "shotpaint/geometry/io/stroke_file.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "json_errors.h"
#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/io/atomic_file.h"
#include "shotpaint/geometry/materials.h"

namespace shotpaint {

namespace {

using nlohmann::json;

// One line's context, so every check can name the file and line it failed on.
struct LineContext {
  const std::string& file;
  std::size_t line;

  [[noreturn]] void fail(const std::string& what) const {
    throw ParseError(file, "line " + std::to_string(line), what);
  }
};

bool is_blank(const std::string& text) {
  return text.find_first_not_of(" \t\r\n") == std::string::npos;
}

// JSON has no NaN or infinity, and nlohmann rejects literals that overflow a
// double (1e999) while parsing, so every number that gets here is finite.
double number(const json& value, const char* key, const LineContext& context) {
  if (!value.is_number()) context.fail(std::string("\"") + key + "\" must be a number");
  return value.get<double>();
}

Vec3 vector3(const json& value, const char* key, const LineContext& context) {
  if (!value.is_array() || value.size() != 3) {
    context.fail(std::string("\"") + key + "\" must be a list of 3 numbers");
  }
  return Vec3(number(value[0], key, context), number(value[1], key, context),
              number(value[2], key, context));
}

long stroke_id(const json& value, const LineContext& context) {
  if (!value.is_number_integer()) context.fail("\"stroke\" must be an integer");
  if (value.is_number_unsigned() &&
      value.get<std::uint64_t>() > static_cast<std::uint64_t>(std::numeric_limits<long>::max())) {
    context.fail("\"stroke\" is too large");
  }
  return value.get<long>();
}

Material material_id(const json& value, const LineContext& context) {
  if (!value.is_number_integer()) context.fail("\"m\" must be an integer material id");
  const bool negative = !value.is_number_unsigned() && value.get<std::int64_t>() < 0;
  if (negative || value.get<std::uint64_t>() >= static_cast<std::uint64_t>(kMaterialCount)) {
    context.fail("unknown material " + value.dump() + " (materials are 0.." +
                 std::to_string(kMaterialCount - 1) + ")");
  }
  return static_cast<Material>(value.get<std::uint64_t>());
}

struct ParsedLine {
  long stroke = 0;
  StrokeSample sample;
  bool has_time = false;  // false: the caller supplies the sample's index as its time
};

ParsedLine parse_line(const std::string& text, const LineContext& context) {
  json object;
  try {
    object = json::parse(text);
  } catch (const json::parse_error& error) {
    context.fail("malformed JSON at column " + std::to_string(error.byte) + ": " +
                 json_error_detail(error));
  } catch (const json::out_of_range& error) {
    // Thrown for a literal that overflows a double, such as 1e999.
    const std::string message = error.what();
    const std::size_t quote = message.find('\'');
    context.fail("number out of range" +
                 (quote == std::string::npos ? std::string() : ": " + message.substr(quote)));
  }
  if (!object.is_object()) context.fail("expected a JSON object");
  for (const auto& item : object.items()) {
    const std::string& key = item.key();
    if (key != "stroke" && key != "t" && key != "p" && key != "r" && key != "m" && key != "n" &&
        key != "f" && key != "b") {
      context.fail("unknown field \"" + key + "\" (expected stroke, t, p, r, m, n, f, b)");
    }
  }
  for (const char* key : {"stroke", "p", "r", "m"}) {
    if (!object.contains(key)) context.fail(std::string("missing field \"") + key + "\"");
  }

  ParsedLine parsed;
  StrokeSample& sample = parsed.sample;
  parsed.stroke = stroke_id(object["stroke"], context);
  parsed.has_time = object.contains("t");
  if (parsed.has_time) sample.t = number(object["t"], "t", context);
  sample.position = vector3(object["p"], "p", context);
  sample.radius = number(object["r"], "r", context);
  if (sample.radius <= 0.0) context.fail("radius \"r\" must be > 0, got " + object["r"].dump());
  sample.material = material_id(object["m"], context);
  if (object.contains("n")) {
    const Vec3 direction = vector3(object["n"], "n", context);
    // Scaling by the largest component first keeps the norm from overflowing
    // (1e300) or underflowing to zero (1e-320) before the division.
    const double largest = direction.cwiseAbs().maxCoeff();
    if (largest == 0.0) context.fail("force direction \"n\" must not be zero");
    sample.force_direction = (direction / largest).normalized();
  }
  // A haptic session's record of the tick each sample came from: checked,
  // not used for painting.
  if (object.contains("f")) vector3(object["f"], "f", context);
  if (object.contains("b") &&
      !(object["b"].is_number_unsigned() && object["b"].get<std::uint64_t>() <= 0xFFFFFFFFu)) {
    context.fail("buttons \"b\" must be a whole number 0..4294967295, got " + object["b"].dump());
  }
  return parsed;
}

void check_writable(const Stroke& stroke, const StrokeSample& sample) {
  const std::string where = "stroke " + std::to_string(stroke.id) + ": ";
  const bool finite = std::isfinite(sample.t) && sample.position.allFinite() &&
                      std::isfinite(sample.radius) &&
                      (!sample.force_direction || sample.force_direction->allFinite());
  if (!finite) throw InvalidInputError(where + "sample has a non-finite value");
  if (sample.radius <= 0.0) throw InvalidInputError(where + "sample radius must be > 0");
  if (sample.material >= kMaterialCount) {
    throw InvalidInputError(where + "material " + std::to_string(sample.material) +
                            " is outside 0.." + std::to_string(kMaterialCount - 1));
  }
  if (sample.force_direction && sample.force_direction->norm() == 0.0) {
    throw InvalidInputError(where + "force direction is zero");
  }
}

}  // namespace

std::vector<Stroke> read_strokes_jsonl(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::ifstream stream(path, std::ios::binary);
  if (!stream) throw IoError(file + ": cannot open for reading");

  std::vector<Stroke> strokes;
  std::map<long, std::size_t> ended_on_line;  // stroke id -> its last line, once another began
  std::size_t current_last_line = 0;
  std::string text;
  for (std::size_t line = 1; std::getline(stream, text); ++line) {
    if (is_blank(text)) continue;
    const LineContext context{file, line};
    ParsedLine parsed = parse_line(text, context);
    const long id = parsed.stroke;

    if (strokes.empty() || strokes.back().id != id) {
      if (const auto earlier = ended_on_line.find(id); earlier != ended_on_line.end()) {
        context.fail("stroke " + std::to_string(id) +
                     " reappears after another stroke (it ended on line " +
                     std::to_string(earlier->second) + ")");
      }
      if (!strokes.empty()) ended_on_line[strokes.back().id] = current_last_line;
      strokes.push_back(Stroke{id, {}});
    }
    Stroke& stroke = strokes.back();
    StrokeSample& sample = parsed.sample;
    if (!parsed.has_time) sample.t = static_cast<double>(stroke.samples.size());
    if (!stroke.samples.empty() && sample.t < stroke.samples.back().t) {
      context.fail("time \"t\" decreases within stroke " + std::to_string(id) + " (from " +
                   std::to_string(stroke.samples.back().t) + " to " + std::to_string(sample.t) +
                   ")");
    }
    sample.line = line;
    stroke.samples.push_back(sample);
    current_last_line = line;
  }
  if (stream.bad()) throw IoError(file + ": read failed");
  return strokes;
}

void write_strokes_jsonl(const std::filesystem::path& path, const std::vector<Stroke>& strokes) {
  std::set<long> seen;
  for (const Stroke& stroke : strokes) {
    if (stroke.samples.empty()) continue;
    if (!seen.insert(stroke.id).second) {
      throw InvalidInputError("stroke id " + std::to_string(stroke.id) +
                              " is used twice; ids must be unique within a session");
    }
    for (std::size_t i = 0; i < stroke.samples.size(); ++i) {
      check_writable(stroke, stroke.samples[i]);
      if (i > 0 && stroke.samples[i].t < stroke.samples[i - 1].t) {
        throw InvalidInputError("stroke " + std::to_string(stroke.id) + ": time decreases");
      }
    }
  }

  write_file_atomically(path, [&](const std::filesystem::path& temporary) {
    std::ofstream out(temporary, std::ios::binary);
    if (!out) throw IoError(temporary.string() + ": cannot open for writing");
    for (const Stroke& stroke : strokes) {
      for (const StrokeSample& sample : stroke.samples) {
        // ordered_json keeps the documented field order; nlohmann prints
        // doubles in shortest round-trip form, so reading back is exact.
        nlohmann::ordered_json line;
        line["stroke"] = stroke.id;
        line["t"] = sample.t;
        line["p"] = {sample.position.x(), sample.position.y(), sample.position.z()};
        line["r"] = sample.radius;
        line["m"] = static_cast<int>(sample.material);
        if (sample.force_direction) {
          const Vec3& n = *sample.force_direction;
          line["n"] = {n.x(), n.y(), n.z()};
        }
        out << line.dump() << '\n';
      }
    }
    out.flush();
    if (!out) throw IoError(path.string() + ": write failed");
  });
}

}  // namespace shotpaint
