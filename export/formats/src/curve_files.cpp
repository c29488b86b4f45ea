#include "shotpaint/export/formats/curve_files.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/io/atomic_file.h"

namespace shotpaint {
namespace {

// NaN and infinity have no JSON or OBJ spelling; refuse them before anything
// is written rather than emit a file a reader rejects.
void require_finite_points(const std::vector<ExportCurve>& curves,
                           const std::filesystem::path& path) {
  for (std::size_t c = 0; c < curves.size(); ++c) {
    const auto& points = curves[c].points;
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (!points[i].allFinite()) {
        throw InvalidInputError(path.string() + ": curve " + std::to_string(c) + " point " +
                                std::to_string(i) + " is not finite");
      }
    }
  }
}

// Shortest text that reads back to the same double.
void append_number(std::string& out, double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  out.append(buffer, result.ptr);
}

std::string obj_object_name(std::size_t index, const ExportCurve& curve) {
  return "curve" + std::to_string(index) + "_m" + std::to_string(int{curve.left}) + "_m" +
         std::to_string(int{curve.right});
}

void write_text(const std::filesystem::path& temporary, const std::filesystem::path& target,
                const std::string& text) {
  std::ofstream out(temporary, std::ios::binary);
  if (!out) throw IoError(target.string() + ": cannot open for writing");
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  out.close();
  if (!out) throw IoError(target.string() + ": write failed");
}

}  // namespace

double curve_length(const ExportCurve& curve) {
  const auto& p = curve.points;
  double length = 0.0;
  for (std::size_t i = 1; i < p.size(); ++i) length += (p[i] - p[i - 1]).norm();
  if (curve.closed && p.size() >= 2) length += (p.front() - p.back()).norm();
  return length;
}

void write_curves_json(const std::filesystem::path& path, const std::vector<ExportCurve>& curves) {
  require_finite_points(curves, path);
  nlohmann::json list = nlohmann::json::array();
  for (const auto& curve : curves) {
    nlohmann::json points = nlohmann::json::array();
    for (const auto& p : curve.points) points.push_back({p.x(), p.y(), p.z()});
    list.push_back({{"points", std::move(points)},
                    {"closed", curve.closed},
                    {"materials", {int{curve.left}, int{curve.right}}},
                    {"length", curve_length(curve)},
                    {"max_surface_distance", curve.max_surface_distance},
                    {"max_raw_distance", curve.max_raw_distance}});
  }
  // nlohmann prints doubles with round-trip precision, so nothing is lost.
  const std::string text = nlohmann::json{{"curves", std::move(list)}}.dump(1) + "\n";
  write_file_atomically(
      path, [&](const std::filesystem::path& temporary) { write_text(temporary, path, text); });
}

void write_curves_obj(const std::filesystem::path& path, const std::vector<ExportCurve>& curves) {
  require_finite_points(curves, path);
  for (std::size_t c = 0; c < curves.size(); ++c) {
    // An OBJ "l" record needs two vertices.
    if (curves[c].points.size() < 2) {
      throw InvalidInputError(path.string() + ": curve " + std::to_string(c) + " has " +
                              std::to_string(curves[c].points.size()) +
                              " points; a polyline needs at least 2");
    }
  }
  std::string text = "# Shotpaint boundary curves: " + std::to_string(curves.size()) + "\n";
  std::size_t first_vertex = 1;  // OBJ indices are 1-based and global to the file
  for (std::size_t c = 0; c < curves.size(); ++c) {
    const auto& curve = curves[c];
    text += "o " + obj_object_name(c, curve) + "\n";
    for (const auto& p : curve.points) {
      text += "v ";
      append_number(text, p.x());
      text += ' ';
      append_number(text, p.y());
      text += ' ';
      append_number(text, p.z());
      text += '\n';
    }
    text += 'l';
    for (std::size_t i = 0; i < curve.points.size(); ++i)
      text += ' ' + std::to_string(first_vertex + i);
    if (curve.closed) text += ' ' + std::to_string(first_vertex);
    text += '\n';
    first_vertex += curve.points.size();
  }
  write_file_atomically(
      path, [&](const std::filesystem::path& temporary) { write_text(temporary, path, text); });
}

}  // namespace shotpaint
