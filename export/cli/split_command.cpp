// shotpaint split: paint (or load a painting of) a CAD part, turn the
// boundaries into smooth curves, split the part into one body per shot and
// write the bodies as STEP/IGES, 3MF and STL, with a report of the checks.
#include <chrono>
#include <cmath>
#include <functional>
#include <memory>
#include <filesystem>
#include <iostream>
#include <string>

#include <nlohmann/json.hpp>

#include "bodies_3mf.h"
#include "bodies_stl.h"
#include "bodies_step.h"
#include "body_meshes.h"
#include "brep_split.h"
#include "cli_support.h"
#include "commands.h"
#include "mesh_split.h"
#include "shotpaint/geometry/curve_repaint.h"
#include "shotpaint/geometry/boundary_curves.h"
#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/leaf_mesh.h"
#include "split_steps.h"
#include "staged_outputs.h"

namespace shotpaint::cli {
namespace {

struct SplitArgs {
  std::string input, paint, strokes, output, three_mf, stl_dir, report, materials;
  std::string mode = "skin", thickness = "1.5", direction, deflection;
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
  if (!d.allFinite() || !(d.norm() > 0.0)) {
    throw InvalidInputError("--direction: \"" + text + "\" is not a direction");
  }
  return d.normalized();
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
  throw InvalidInputError("-o " + p.string() + ": the bodies are written as .step/.stp or .iges/.igs");
}

// Both routes: paint the loaded part with the strokes (if given), take the
// material names, filter, trace and smooth.
struct Painting {
  MaterialTable materials;
  TracedPainting traced;
};
Painting paint_and_trace(const SplitArgs& a, LoadedPart& painted, StepClock& clock) {
  if (!a.strokes.empty()) paint_session(*painted.mesh, read_strokes_jsonl(a.strokes), a.strokes);
  Painting out;
  out.materials = a.materials.empty() ? painted.materials : read_materials_json(a.materials);
  out.traced = filter_and_trace(*painted.mesh, clock);
  return out;
}

// A scanned mesh: the same painting and curves, then the regions are
// repainted to the curves and split with CGAL. The bodies are meshes, so the
// output is a 3MF (a STEP of meshes is not written yet).
void run_mesh_split(const SplitArgs& a, const BrepSplitOptions& brep_options) {
  if (lower_extension(a.output) != ".3mf") {
    throw InvalidInputError("-o " + a.output + ": a mesh's bodies are written as .3mf (STEP is for "
                            "CAD parts)");
  }
  if (!a.three_mf.empty()) throw InvalidInputError("--3mf: -o already writes the 3MF for a mesh");
  MeshSplitOptions options;
  options.mode = brep_options.mode;
  options.thickness = brep_options.thickness;
  options.direction = brep_options.direction;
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
  const Painting painting = paint_and_trace(a, painted, clock);
  const TracedPainting& traced = painting.traced;
  begin("repainting to the curves");
  const LeafMesh repainted = repaint_to_curves(traced.leaves, traced.curves).mesh;
  begin("splitting with CGAL");
  result = split_mesh(repainted, traced.curves, painting.materials, options);
  begin("writing");
  outputs.commit();
  if (!a.stl_dir.empty()) write_bodies_stl(a.stl_dir, result.bodies);
  begin("");
  std::cout << "split " << a.input << " (" << a.mode << ", mesh): " << result.bodies.size()
            << " bodies\n";
  print_bodies(std::cout, result.report, {}, "free of self-intersections");
}

// A painting loaded from a file must have been made on this part's
// tessellation (e.g. a 3MF from `shotpaint paint` on it): its bounding box
// must be the part's, to the tessellation's deflection.
void require_same_part(const TriangleMesh& painted, const TessellatedPart& part,
                       const std::string& paint_path, const std::string& part_path) {
  const Box3 a = bounding_box(painted), b = bounding_box(part.mesh);
  const double tolerance = 2.0 * part.linear_deflection + 1e-6 * b.diagonal();
  if (!((a.min - b.min).cwiseAbs().maxCoeff() <= tolerance &&
        (a.max - b.max).cwiseAbs().maxCoeff() <= tolerance)) {
    throw InvalidInputError("--paint " + paint_path + ": the painting lies elsewhere than " +
                            part_path + " (its bounding box differs by more than " +
                            number(tolerance) + "); paint a tessellation of this part");
  }
}

void run_split(const SplitArgs& a) {
  // Everything that can be checked before the work is checked first.
  if (a.paint.empty() == a.strokes.empty()) {
    throw InvalidInputError("split: give the painting either as --paint PAINTED.3mf or as --strokes STROKES.jsonl");
  }
  BrepSplitOptions options;
  if (a.mode == "skin") {
    options.mode = SplitMode::kSkin;
  } else if (a.mode == "cut") {
    options.mode = SplitMode::kCut;
  } else {
    throw InvalidInputError("--mode: \"" + a.mode + "\" is neither skin nor cut");
  }
  options.thickness = parse_number("--thickness", a.thickness);
  if (!(options.thickness > 0.0) || !std::isfinite(options.thickness)) {
    throw InvalidInputError("--thickness: must be a positive number, got " + a.thickness);
  }
  if (!a.direction.empty()) options.direction = parse_direction(a.direction);
  TessellationOptions tessellation;
  if (!a.deflection.empty()) tessellation.linear_deflection = parse_number("--deflection", a.deflection);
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
    require_same_part(painted.mesh->base(), mesh, a.paint, a.input);
  } else {
    painted.mesh = std::make_unique<PaintedMesh>(mesh.mesh);
  }
  const Painting painting = paint_and_trace(a, painted, clock);
  options.on_step = [&](const std::string& name) { begin(name); };
  result = split_part(part, mesh, painting.traced.leaves, painting.traced.curves,
                      painting.materials, options);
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
  cmd->add_option("--thickness", args->thickness, "Skin thickness, model units")->capture_default_str();
  cmd->add_option("--direction", args->direction,
                  "Cut mode: sweep direction x,y,z (default: each region's mean normal)");
  cmd->add_option("-o,--output", args->output,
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
