// shotpaint split: paint (or load a painting of) a CAD part, turn the
// boundaries into smooth curves, split the part into one body per shot and
// write the bodies as STEP/IGES, 3MF and STL, with a report of the checks.
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_support.h"
#include "commands.h"
#include "shotpaint/export/cad/bodies_step.h"
#include "shotpaint/export/cad/body_meshes.h"
#include "shotpaint/export/cad/split_painted_part.h"
#include "shotpaint/export/formats/bodies_3mf.h"
#include "shotpaint/export/formats/bodies_stl.h"
#include "shotpaint/export/mesh_split/split_painted_mesh.h"
#include "shotpaint/export/split/split_options.h"
#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/io/materials_file.h"
#include "shotpaint/geometry/io/stroke_file.h"
#include "split_output.h"
#include "staged_outputs.h"

namespace shotpaint::cli {
namespace {

struct SplitArgs {
  std::string input, paint, strokes, output, three_mf, stl_dir, report, materials;
  std::string mode = "skin", thickness = "1.5", direction, deflection, surface = "auto";
};

Vec3 parse_direction(const std::string& text) {
  Vec3 d = Vec3::Zero();
  std::size_t at = 0;
  for (int k = 0; k < 3; ++k) {
    const std::size_t comma = k < 2 ? text.find(',', at) : text.size();
    if (comma == std::string::npos) {
      throw InvalidInputError("--direction: \"" + text + "\" is not three numbers x,y,z");
    }
    d[k] = parse_number("--direction", text.substr(at, comma - at));
    at = comma + 1;
  }
  return user_direction(d, "--direction");
}

bool is_cad(const fs::path& p) {
  const std::string ext = lower_extension(p);
  return ext == ".step" || ext == ".stp" || ext == ".iges" || ext == ".igs" || ext == ".brep" ||
         ext == ".brp";
}

BodiesCadFormat cad_format(const fs::path& p) {
  const std::string ext = lower_extension(p);
  if (ext == ".step" || ext == ".stp") return BodiesCadFormat::kStep;
  if (ext == ".iges" || ext == ".igs") return BodiesCadFormat::kIges;
  throw InvalidInputError("-o " + p.string() +
                          ": the bodies are written as .step/.stp or .iges/.igs");
}

// Both routes: paint the loaded part with the strokes (if given) and take
// the material names.
MaterialTable paint_loaded(const SplitArgs& a, LoadedPart& painted) {
  if (!a.strokes.empty()) paint_session(*painted.mesh, read_strokes_jsonl(a.strokes), a.strokes);
  return a.materials.empty() ? painted.materials : read_materials_json(a.materials);
}

// A scanned mesh: the same painting and curves, then the regions are
// repainted to the curves and split with CGAL. The bodies are meshes, so the
// output is a 3MF (a STEP of meshes is not written yet).
void run_mesh_split(const SplitArgs& a, SplitOptions options) {
  if (lower_extension(a.output) != ".3mf") {
    throw InvalidInputError("-o " + a.output +
                            ": a mesh's bodies are written as .3mf (STEP is for "
                            "CAD parts)");
  }
  if (!a.three_mf.empty()) throw InvalidInputError("--3mf: -o already writes the 3MF for a mesh");
  StagedOutputs outputs;
  MeshSplitResult result;
  nlohmann::json steps = nlohmann::json::array();
  StepClock clock(steps, "split");
  outputs.add("-o", a.output, [&](const fs::path& p) { write_bodies_3mf(p, result.bodies); });
  if (!a.report.empty()) {
    // Written last, so the time of writing the rest is in it.
    add_report(outputs, a.report, [&] {
      clock.begin("writing the report");
      return report_json(result.report, {}, steps);
    });
  }
  outputs.check_not(a.input);
  if (!a.paint.empty()) outputs.check_not(a.paint);
  auto begin = [&](const std::string& name) { clock.begin(name); };
  begin("reading and painting the mesh");
  LoadedPart painted = load_part(a.paint.empty() ? a.input : a.paint, BrushOptions{});
  const MaterialTable materials = paint_loaded(a, painted);
  options.on_step = begin;
  result = split_painted_mesh(*painted.mesh, materials, options).split;
  begin("writing");
  outputs.commit();
  if (!a.stl_dir.empty()) write_bodies_stl(a.stl_dir, result.bodies);
  begin("");
  std::cout << "split " << a.input << " (" << a.mode << ", mesh): " << result.bodies.size()
            << " bodies\n";
  print_bodies(std::cout, result.report, {}, "free of self-intersections");
}

void run_split(const SplitArgs& a) {
  // Everything that can be checked before the work is checked first.
  if (a.paint.empty() == a.strokes.empty()) {
    throw InvalidInputError(
        "split: give the painting either as --paint PAINTED.3mf or as --strokes STROKES.jsonl");
  }
  SplitOptions options;
  options.mode = parse_split_mode(a.mode, "--mode");
  options.surface = parse_cut_surface(a.surface, "--surface");
  options.thickness = parse_number("--thickness", a.thickness);
  check_thickness(options.thickness, "--thickness");
  if (!a.direction.empty()) options.direction = parse_direction(a.direction);
  TessellationOptions tessellation;
  if (!a.deflection.empty())
    tessellation.linear_deflection = parse_number("--deflection", a.deflection);
  if (!is_cad(a.input)) {
    run_mesh_split(a, options);
    return;
  }
  const BodiesCadFormat format = cad_format(a.output);

  StagedOutputs outputs;
  BrepSplitResult result;
  nlohmann::json steps = nlohmann::json::array();
  StepClock clock(steps, "split");
  std::vector<MeshBody> meshes;
  outputs.add("-o", a.output, [&](const fs::path& p) {
    BodiesCadOptions o;
    o.format = format;
    write_bodies_cad(p, result.bodies, o);
  });
  if (!a.three_mf.empty()) {
    outputs.add("--3mf", a.three_mf, [&](const fs::path& p) { write_bodies_3mf(p, meshes); });
  }
  if (!a.report.empty()) {
    // Written last, so the time of writing the rest is in it.
    add_report(outputs, a.report, [&] {
      clock.begin("writing the report");
      return report_json(result.report, result.skin_thickness, steps);
    });
  }
  outputs.check_not(a.input);
  if (!a.paint.empty()) outputs.check_not(a.paint);
  auto begin = [&](const std::string& name) { clock.begin(name); };

  begin("reading the part");
  const BrepPart part = read_brep_part(a.input);
  require_valid_solids(part, a.input);
  begin("tessellating");
  const TessellatedPart mesh = tessellate(part, tessellation);
  begin("painting");
  LoadedPart painted;
  if (!a.paint.empty()) {
    painted = load_part(a.paint, BrushOptions{});
    require_painting_on_part(*painted.mesh, mesh, "--paint " + a.paint, a.input);
  } else {
    painted.mesh = std::make_unique<PaintedMesh>(mesh.mesh);
  }
  const MaterialTable materials = paint_loaded(a, painted);
  options.on_step = begin;
  result = std::move(split_painted_part(part, mesh, *painted.mesh, materials, options).split);
  if (!a.three_mf.empty() || !a.stl_dir.empty()) {
    begin("meshing the bodies");
    meshes = body_meshes(result.bodies, tessellation);
  }
  begin("writing");
  outputs.commit();
  if (!a.stl_dir.empty()) write_bodies_stl(a.stl_dir, meshes);
  begin("");

  std::cout << "split " << a.input << " (" << a.mode << "): " << result.report.bodies.size()
            << " bodies\n";
  print_bodies(std::cout, result.report, result.skin_thickness, "valid");
}

}  // namespace

void add_split_command(CLI::App& app) {
  auto args = std::make_shared<SplitArgs>();
  CLI::App* cmd = app.add_subcommand(
      "split", "Split a painted CAD part into one body per shot, for multi-shot molding");
  cmd->add_option("input", args->input,
                  "The part: CAD (.step, .stp, .iges, .igs, .brep) or a closed mesh (.stl, .obj, "
                  ".off, .ply, .3mf)")
      ->required();
  cmd->add_option("--paint", args->paint,
                  "Its painting, as a 3MF painted on the part (e.g. by 'shotpaint paint')");
  cmd->add_option("--strokes", args->strokes, "Or a stroke session (.jsonl) to paint it with");
  cmd->add_option("--mode", args->mode,
                  "skin: a skin under each painted region (overmold); cut: cut through along "
                  "each boundary")
      ->capture_default_str();
  cmd->add_option("--thickness", args->thickness, "Skin thickness, model units")
      ->capture_default_str();
  cmd->add_option("--direction", args->direction,
                  "Cut mode: sweep direction x,y,z (default: each region's mean normal)");
  cmd->add_option("--surface", args->surface,
                  "Cut mode: sweep (each boundary swept along the direction), span (a plane or "
                  "smooth patch across each loop of the borders: an end cut off, a band's "
                  "slice; on a mesh, a faired patch across each region's one border loop), auto (the "
                  "sweep where it can cut, else the span)")
      ->capture_default_str();
  cmd->add_option(
         "-o,--output", args->output,
         "The bodies: STEP (.step/.stp) or IGES (.iges/.igs) for a CAD part, 3MF for a mesh")
      ->required();
  cmd->add_option("--3mf", args->three_mf, "Also write the bodies as a 3MF, one object per body");
  cmd->add_option("--stl-dir", args->stl_dir, "Also write one STL per body into this folder");
  cmd->add_option("--report", args->report,
                  "Write the checks as JSON: bodies (name, material, volume, valid, closed), "
                  "volume_sum_error, overlap_volume, step timings");
  cmd->add_option("--materials", args->materials, "Material names and colours (JSON list)");
  cmd->add_option("--deflection", args->deflection,
                  "Tessellation deflection, model units (default 0.1% of the part's size)");
  cmd->callback([args] { run_split(*args); });
}

}  // namespace shotpaint::cli
