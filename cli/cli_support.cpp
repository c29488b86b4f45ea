#include "cli_support.h"

#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <string>

#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/io/atomic_file.h"
#include "shotpaint/geometry/io/mesh_io.h"
#include "shotpaint/geometry/io/mmu_segmentation.h"
#include "shotpaint/geometry/io/painted_3mf.h"
#include "shotpaint/geometry/mesh_report.h"
#include "shotpaint/geometry/paint/leaf_mesh.h"

namespace shotpaint::cli {
std::string lower_extension(const std::filesystem::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
}

void write_text_file(const std::filesystem::path& path, const std::string& text) {
  write_bytes_atomically(path, text);
}

LoadedPart load_part(const std::filesystem::path& path, const BrushOptions& options) {
  LoadedPart part;
  if (lower_extension(path) == ".3mf") {
    Painted3mf file = read_painted_3mf(path);
    part.materials = file.materials;
    part.mesh = std::make_unique<PaintedMesh>(std::move(file.base), options);
    part.resampled_trees = apply_paint_trees(part.mesh->forest_for_loading(), file.trees);
  } else {
    part.mesh = std::make_unique<PaintedMesh>(read_mesh(path), options);
  }
  return part;
}

SessionStats paint_session(PaintedMesh& mesh, const std::vector<Stroke>& strokes,
                           const std::string& source) {
  SessionStats stats;
  const bool tty = ::isatty(STDERR_FILENO);
  for (std::size_t i = 0; i < strokes.size(); ++i) {
    mesh.begin_stroke();
    for (const StrokeSample& s : strokes[i].samples) {
      try {
        stats.samples_in_contact += mesh.add_sample(s).contact;
      } catch (const InvalidInputError& e) {
        throw InvalidInputError(source + ": line " + std::to_string(s.line) + ": " + e.what());
      }
      ++stats.samples;
    }
    mesh.end_stroke();
    mesh.settle();
    ++stats.strokes;
    if (tty) {
      std::fprintf(stderr, "\rpainting: stroke %zu of %zu (%zu triangles)", i + 1, strokes.size(),
                   mesh.forest().leaf_count());
    }
  }
  if (tty && !strokes.empty()) std::fprintf(stderr, "\n");
  return stats;
}

nlohmann::json describe(const PaintedMesh& mesh, const MaterialTable& materials) {
  const LeafMesh leaves = extract_leaf_mesh(mesh.forest());
  const MeshReport report = analyze_mesh(leaves.mesh);
  std::array<std::size_t, kMaterialCount> counts{};
  for (Material m : leaves.materials) ++counts[m];
  const auto areas = mesh.material_areas();
  nlohmann::json j;
  j["base_triangles"] = mesh.base().triangles.size();
  j["triangles"] = report.triangles;
  j["vertices"] = report.vertices;
  j["closed"] = report.closed;
  j["t_junctions"] = report.t_junctions;
  j["boundary_edges"] = report.boundary_edges;
  j["non_manifold_edges"] = report.non_manifold_edges;
  j["components"] = report.components;
  j["degenerate_faces"] = report.degenerate_faces;
  j["area"] = report.area;
  j["bounding_box"] = {{report.bounds.min.x(), report.bounds.min.y(), report.bounds.min.z()},
                       {report.bounds.max.x(), report.bounds.max.y(), report.bounds.max.z()}};
  j["materials"] = nlohmann::json::array();
  for (const MaterialInfo& info : materials.all()) {
    if (counts[info.id] == 0 && info.id != 0) continue;
    j["materials"].push_back({{"id", info.id},
                              {"name", info.name},
                              {"color", format_hex_color(info.rgb)},
                              {"triangles", counts[info.id]},
                              {"area", areas[info.id]}});
  }
  return j;
}

void print_summary(std::ostream& out, const nlohmann::json& r) {
  out << "  triangles: " << r["base_triangles"].get<std::size_t>() << " original, "
      << r["triangles"].get<std::size_t>() << " after painting ("
      << r["vertices"].get<std::size_t>() << " vertices)\n";
  out << "  mesh: " << (r["closed"].get<bool>() ? "closed" : "open") << ", "
      << r["components"].get<std::size_t>() << " component(s), "
      << r["boundary_edges"].get<std::size_t>() << " boundary edges, "
      << r["non_manifold_edges"].get<std::size_t>() << " non-manifold edges, "
      << r["t_junctions"].get<std::size_t>() << " T-junctions, "
      << r["degenerate_faces"].get<std::size_t>() << " degenerate faces\n";
  const double total = r["area"].get<double>();
  out << "  painted area per material (mesh units squared):\n";
  for (const auto& m : r["materials"]) {
    const double a = m["area"].get<double>();
    out << "    " << std::setw(2) << m["id"].get<int>() << "  " << std::left << std::setw(18)
        << m["name"].get<std::string>() << std::right << " " << m["color"].get<std::string>()
        << "  " << std::setw(12) << std::fixed << std::setprecision(4) << a << "  ("
        << std::setprecision(2) << (total > 0 ? 100.0 * a / total : 0.0) << "%)  "
        << m["triangles"].get<std::size_t>() << " triangles\n";
    out.unsetf(std::ios::floatfield);
  }
}

double parse_number(const std::string& option, const std::string& text) {
  double value = 0.0;
  const char* first = text.data();
  const char* last = first + text.size();
  if (first != last && *first == '+') ++first;
  const auto r = std::from_chars(first, last, value);
  if (text.empty() || r.ec != std::errc() || r.ptr != last) {
    throw InvalidInputError(option + ": \"" + text + "\" is not a number");
  }
  return value;
}

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", value);
  return text;
}

}  // namespace shotpaint::cli
