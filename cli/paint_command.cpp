#include <filesystem>
#include <iostream>

#include "cli_support.h"
#include "commands.h"
#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/io/colored_obj.h"
#include "shotpaint/geometry/io/colored_ply.h"
#include "shotpaint/geometry/io/materials_file.h"
#include "shotpaint/geometry/io/painted_3mf.h"
#include "shotpaint/geometry/paint/leaf_mesh.h"
#include "shotpaint/geometry/preprocess.h"

namespace shotpaint::cli {
namespace {

namespace fs = std::filesystem;

struct PaintArgs {
  std::string input, strokes, output, ply, obj, materials;
  BrushOptions brush;
  bool preprocess = false;
  bool json = false;
};

void run_paint(const PaintArgs& a) {
  // Read and check everything before painting or writing anything.
  std::vector<Stroke> strokes = read_strokes_jsonl(a.strokes);
  // Say so before painting, not after: the 3MF cannot carry the last material.
  for (const Stroke& stroke : strokes) {
    for (const StrokeSample& s : stroke.samples) {
      if (s.material >= kMaterialsIn3mf) {
        throw InvalidInputError(a.strokes + ": line " + std::to_string(s.line) + ": material " +
                                std::to_string(int{s.material}) +
                                " cannot be saved in a 3MF (PrusaSlicer's painting carries "
                                "materials 0.." +
                                std::to_string(kMaterialsIn3mf - 1) + ")");
      }
    }
  }
  LoadedPart part;
  if (a.preprocess) {
    // Preprocessing changes the base mesh, so it applies to unpainted input.
    LoadedPart raw = load_part(a.input, a.brush);
    TriangleMesh base = raw.mesh->base();
    const PreprocessReport r = preprocess_mesh(base);
    std::cerr << "preprocess: " << r.edges_flipped << " edges flipped, " << r.edges_collapsed
              << " collapsed, min angle " << r.min_angle_before_deg << " -> "
              << r.min_angle_after_deg << " deg, surface moved at most " << r.max_surface_deviation
              << "\n";
    part.mesh = std::make_unique<PaintedMesh>(std::move(base), a.brush);
    part.materials = raw.materials;
  } else {
    part = load_part(a.input, a.brush);
  }
  if (!a.materials.empty()) part.materials = read_materials_json(a.materials);
  const std::size_t before = part.mesh->forest().leaf_count();
  const SessionStats stats = paint_session(*part.mesh, strokes, a.strokes);
  write_painted_3mf(a.output, part.mesh->forest(), part.materials);
  nlohmann::json outputs = {a.output};
  if (!a.ply.empty() || !a.obj.empty()) {
    const LeafMesh leaves = extract_leaf_mesh(part.mesh->forest());
    if (!a.ply.empty()) write_colored_ply(a.ply, leaves, part.materials), outputs.push_back(a.ply);
    if (!a.obj.empty()) {
      write_colored_obj(a.obj, leaves, part.materials);
      outputs.push_back(a.obj);
      outputs.push_back(fs::path(a.obj).replace_extension(".mtl").string());
    }
  }
  nlohmann::json report = describe(*part.mesh, part.materials);
  report["strokes"] = stats.strokes;
  report["samples"] = stats.samples;
  report["samples_in_contact"] = stats.samples_in_contact;
  report["triangles_before"] = before;
  report["outputs"] = outputs;
  if (a.json) {
    std::cout << report.dump(2) << "\n";
    return;
  }
  std::cout << "Painted " << a.input << ": " << stats.strokes << " strokes, " << stats.samples
            << " samples (" << stats.samples_in_contact << " touching the surface)\n";
  print_summary(std::cout, report);
  std::cout << "  wrote";
  for (std::size_t k = 0; k < outputs.size(); ++k) {
    std::cout << (k == 0                    ? " "
                  : k + 1 == outputs.size() ? " and "
                                            : ", ")
              << outputs[k].get<std::string>();
  }
  std::cout << "\n";
}

}  // namespace

void add_paint_command(CLI::App& app) {
  auto args = std::make_shared<PaintArgs>();
  CLI::App* cmd = app.add_subcommand("paint", "Paint a mesh with a recorded stroke session");
  cmd->add_option("input", args->input,
                  "Mesh to paint: STL, OBJ, PLY, OFF or 3MF (3MF keeps its painting)")
      ->required();
  cmd->add_option("--strokes", args->strokes, "Stroke session, JSON Lines (one sample per line)")
      ->required();
  cmd->add_option("-o,--output", args->output, "Painted model to write (.3mf)")->required();
  cmd->add_option("--ply", args->ply, "Also write the painted triangles as PLY with face colours");
  cmd->add_option("--obj", args->obj,
                  "Also write the painted triangles as OBJ, one group per material, with their "
                  "colours in a .mtl beside it");
  cmd->add_option("--materials", args->materials, "Material names and colours, JSON list");
  cmd->add_option("--r-inf-factor", args->brush.influence_factor,
                  "Influence sphere radius as a multiple of the brush radius")
      ->capture_default_str();
  cmd->add_option("--edge-factor", args->brush.edge_factor,
                  "Longest edge after subdivision, as a fraction of the brush radius")
      ->capture_default_str();
  cmd->add_option("--contact-factor", args->brush.contact_factor,
                  "A sample touches the surface within this fraction of its radius")
      ->capture_default_str();
  cmd->add_flag("--preprocess", args->preprocess,
                "Flip and collapse edges of long thin triangles first (surface kept within 1e-4 of "
                "its size)");
  cmd->add_flag("--json", args->json, "Print the summary as JSON");
  cmd->callback([args] { run_paint(*args); });
}

}  // namespace shotpaint::cli
