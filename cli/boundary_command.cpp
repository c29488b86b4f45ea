// `shotpaint boundary`: from a painted model to smooth boundary curves on the
// part (corner filter, trace, smooth, project), written as JSON and optionally
// OBJ, STEP and IGES, with the filtered or repainted painting as 3MF.
#include <unistd.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "cli_support.h"
#include "commands.h"
#include "shotpaint/export/cad/curve_step.h"
#include "shotpaint/export/formats/curve_files.h"
#include "shotpaint/geometry/boundary/curve_repaint.h"
#include "shotpaint/geometry/boundary/painting_boundaries.h"
#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/io/painted_3mf.h"
#include "shotpaint/geometry/paint/leaf_mesh.h"
#include "staged_outputs.h"

namespace shotpaint::cli {
namespace {

namespace fs = std::filesystem;

struct BoundaryArgs {
  std::string input, output, obj, step, iges, repaint, filtered;
  // Numbers are taken as text and parsed here: CLI11's own conversion errors
  // take two lines, and it lets "nan" through anyway.
  std::string corner_angle = "135", crease_angle = "45", spacing, tolerance;
  bool spacing_given = false, tolerance_given = false;  // an empty value is still given
  bool no_corner_filter = false;
  bool uniform = false;
  std::string painted_side = "higher";
};

PaintingBoundaryOptions settings_from(const BoundaryArgs& a) {
  PaintingBoundaryOptions s;
  s.filter_corners = !a.no_corner_filter;
  s.keep_filtered = !a.filtered.empty();
  const double angle = parse_number("--corner-angle", a.corner_angle);
  if (!(angle > 0.0 && angle <= 180.0)) {
    throw InvalidInputError("--corner-angle must lie in (0, 180] degrees, got " + a.corner_angle);
  }
  s.corners.threshold_degrees = angle;
  s.curves.crease_angle_deg = parse_number("--crease-angle", a.crease_angle);
  if (!(s.curves.crease_angle_deg > 0.0 && s.curves.crease_angle_deg <= 180.0)) {
    throw InvalidInputError("--crease-angle must lie in (0, 180] degrees, got " + a.crease_angle);
  }
  if (a.spacing_given) {
    s.curves.spacing = parse_number("--spacing", a.spacing);
    if (!(s.curves.spacing > 0.0) || !std::isfinite(s.curves.spacing)) {
      throw InvalidInputError("--spacing must be a positive length, got " + a.spacing);
    }
  }
  if (a.tolerance_given) {
    s.curves.surface_tolerance = parse_number("--tolerance", a.tolerance);
    if (!(s.curves.surface_tolerance > 0.0) || !std::isfinite(s.curves.surface_tolerance)) {
      throw InvalidInputError("--tolerance must be a positive length, got " + a.tolerance);
    }
  }
  s.curves.kind = a.uniform ? CatmullRomKind::kUniform : CatmullRomKind::kCentripetal;
  if (a.painted_side == "higher") {
    s.curves.painted_side = PaintedSide::kLeft;
  } else if (a.painted_side == "lower") {
    s.curves.painted_side = PaintedSide::kRight;
  } else if (a.painted_side == "staircase") {
    s.curves.painted_side = PaintedSide::kUnknown;
  } else {
    throw InvalidInputError("--painted-side must be higher, lower or staircase, got \"" +
                            a.painted_side + "\"");
  }
  return s;
}

// The single material covering every leaf, or nullopt when there are several.
std::optional<Material> only_material(const SubdivisionForest& forest) {
  std::optional<Material> seen;
  for (NodeId root = 0; root < forest.base_triangle_count(); ++root) {
    bool mixed = false;
    forest.for_each_leaf(root, [&](NodeId leaf) {
      const Material m = forest.node(leaf).material;
      if (!seen) seen = m;
      mixed = mixed || m != *seen;
    });
    if (mixed) return std::nullopt;
  }
  return seen;
}
std::optional<Material> only_material(const LeafMesh& leaves) {
  const std::vector<Material>& m = leaves.materials;
  if (m.empty() || std::any_of(m.begin(), m.end(), [&](Material x) { return x != m.front(); })) {
    return std::nullopt;
  }
  return m.front();
}

void require_two_materials(const std::string& input, std::optional<Material> only,
                           const std::string& when) {
  if (!only) return;
  if (*only == 0)
    throw InvalidInputError(input + ": nothing is painted" + when + ": no boundaries to trace");
  throw InvalidInputError(input + ": material " + std::to_string(int{*only}) +
                          " covers the whole part" + when + ": no boundaries to trace");
}

std::string material_name(const MaterialTable& materials, Material m) {
  if (m >= kMaterialCount) return std::to_string(int{m});
  return std::to_string(int{m}) + " (" + materials.at(m).name + ")";
}

std::vector<ExportCurve> export_curves(const std::vector<SmoothBoundary>& smooth) {
  std::vector<ExportCurve> out;
  out.reserve(smooth.size());
  for (const SmoothBoundary& b : smooth) {
    out.push_back({b.points, b.traced.closed, b.traced.left, b.traced.right, b.max_surface_distance,
                   b.max_raw_distance});
  }
  return out;
}

// The repainted leaves as a painting of their own: the cut mesh becomes the
// base mesh, each of its triangles an unsplit tree with its material.
SubdivisionForest forest_of(const LeafMesh& leaves) {
  SubdivisionForest forest(leaves.mesh);
  for (NodeId root = 0; root < leaves.materials.size(); ++root) {
    forest.set_material(root, leaves.materials[root]);
  }
  return forest;
}

void print_report(const BoundaryArgs& a, const PaintingBoundaryOptions& s, const LoadedPart& part,
                  const std::optional<CornerFilterResult>& filtered,
                  const std::vector<SmoothBoundary>& curves, const LeafMesh& leaves,
                  const std::optional<RepaintResult>& repainted,
                  const std::vector<std::string>& written) {
  std::size_t closed = 0;
  double longest = 0.0, surface = 0.0, raw = 0.0;
  for (const SmoothBoundary& c : curves) {
    closed += c.traced.closed;
    longest = std::max(longest, c.length);
    surface = std::max(surface, c.max_surface_distance);
    raw = std::max(raw, c.max_raw_distance);
  }
  std::ostream& out = std::cout;
  out << "Boundaries of " << a.input << ": " << curves.size() << " curve(s), " << closed
      << " closed, " << curves.size() - closed << " open\n";
  if (part.resampled_trees > 0) {
    out << "  note: " << part.resampled_trees
        << " triangles carried painting from another program and were resampled\n";
  }
  if (filtered) {
    out << "  corner filter (corners sharper than " << number(s.corners.threshold_degrees)
        << " deg): " << filtered->reverted << " painted triangles reverted, " << filtered->filled
        << " unpainted triangles filled, " << filtered->passes << " passes\n";
  } else {
    out << "  corner filter: off\n";
  }
  out << "  smoothing: " << (a.uniform ? "uniform" : "centripetal")
      << " Catmull-Rom, key points every "
      << (!a.spacing_given ? "~" + number(s.curves.auto_spacing_edges) + " traced edges"
                           : number(s.curves.spacing))
      << "\n";
  constexpr std::size_t kListed = 20;
  for (std::size_t i = 0; i < curves.size() && i < kListed; ++i) {
    const SmoothBoundary& c = curves[i];
    out << "  curve " << i << ": materials " << material_name(part.materials, c.traced.left)
        << " | " << material_name(part.materials, c.traced.right) << ", "
        << (c.traced.closed ? "closed" : "open") << ", " << c.points.size() << " points, length "
        << number(c.length) << ", off the surface " << number(c.max_surface_distance)
        << ", off the traced boundary " << number(c.max_raw_distance) << "\n";
  }
  if (curves.size() > kListed) out << "  ... and " << curves.size() - kListed << " more\n";
  out << "  largest: length " << number(longest) << ", off the surface " << number(surface)
      << ", off the traced boundary " << number(raw) << "\n";
  if (repainted) {
    const auto before = leaf_material_areas(leaves);
    const auto after = leaf_material_areas(repainted->mesh);
    out << "  repainted to the curves: " << repainted->cut_triangles << " triangles cut, "
        << repainted->mesh.mesh.triangles.size() << " triangles in all\n";
    for (Material m = 1; m < kMaterialCount; ++m) {
      if (before[m] == 0.0 && after[m] == 0.0) continue;
      out << "    material " << material_name(part.materials, m) << ": area " << number(before[m])
          << " painted, " << number(after[m]) << " repainted\n";
    }
  }
  out << "  wrote";
  for (std::size_t i = 0; i < written.size(); ++i) out << (i ? ", " : " ") << written[i];
  out << "\n";
}

void run_boundary(const BoundaryArgs& a) {
  const PaintingBoundaryOptions s = settings_from(a);

  // Where everything goes is settled before any work, so a typo in the last
  // path costs nothing. The writers are bound to results filled in below.
  std::vector<ExportCurve> curves;
  std::optional<SubdivisionForest> repainted_forest;
  LoadedPart part;
  PaintingBoundaries traced;
  StagedOutputs outputs;
  outputs.add("-o", a.output, [&](const fs::path& p) { write_curves_json(p, curves); });
  if (!a.obj.empty()) {
    outputs.add("--obj", a.obj, [&](const fs::path& p) { write_curves_obj(p, curves); });
  }
  if (!a.step.empty()) {
    outputs.add("--step", a.step,
                [&](const fs::path& p) { write_curves_cad(p, curves, {CurveCadFormat::kStep}); });
  }
  if (!a.iges.empty()) {
    outputs.add("--iges", a.iges,
                [&](const fs::path& p) { write_curves_cad(p, curves, {CurveCadFormat::kIges}); });
  }
  if (!a.filtered.empty()) {
    outputs.add("--filtered", a.filtered, [&](const fs::path& p) {
      write_painted_3mf(p, traced.filtered ? *traced.filtered : part.mesh->forest(),
                        part.materials);
    });
  }
  if (!a.repaint.empty()) {
    outputs.add("--repaint", a.repaint, [&](const fs::path& p) {
      write_painted_3mf(p, *repainted_forest, part.materials);
    });
  }
  outputs.check_not(a.input);

  Progress progress("boundary");
  progress.stage("reading");
  part = load_part(a.input, BrushOptions{});
  require_two_materials(a.input, only_material(part.mesh->forest()), "");

  try {
    traced = smooth_painting_boundaries(*part.mesh, s,
                                        [&](const std::string& step) { progress.stage(step); });
  } catch (const TopologyError& e) {
    throw TopologyError(a.input + ": " + e.what());
  } catch (const InvalidInputError& e) {
    throw InvalidInputError(a.input + ": " + e.what());
  }
  if (traced.corners) {
    require_two_materials(a.input, only_material(traced.leaves), " after the corner filter");
  }
  const LeafMesh& leaves = traced.leaves;
  const std::vector<SmoothBoundary>& smooth = traced.curves;
  if (smooth.empty()) {
    throw InvalidInputError(a.input +
                            ": every connected piece of the part has one material: "
                            "no boundaries to trace");
  }
  curves = export_curves(smooth);

  std::optional<RepaintResult> repainted;
  if (!a.repaint.empty()) {
    progress.stage("repainting to the curves");
    try {
      repainted = repaint_to_curves(leaves, smooth);
      repainted_forest.emplace(forest_of(repainted->mesh));
    } catch (const TopologyError& e) {
      throw TopologyError(a.input + ": repainting: " + e.what());
    } catch (const InvalidInputError& e) {
      throw InvalidInputError(a.input + ": repainting: " + e.what());
    }
  }

  progress.stage("writing");
  const std::vector<std::string> written = outputs.targets();
  outputs.commit();
  progress.done();
  print_report(a, s, part, traced.corners, smooth, leaves, repainted, written);
}

}  // namespace

void add_boundary_command(CLI::App& app) {
  auto args = std::make_shared<BoundaryArgs>();
  CLI::App* cmd = app.add_subcommand(
      "boundary",
      "Trace the painted regions' boundaries as smooth curves on the part and export them");
  cmd->add_option("input", args->input, "Painted model (.3mf), as written by 'shotpaint paint'")
      ->required();
  cmd->add_option("-o,--output", args->output,
                  "Curves as JSON: points, closed, materials [left, right], length, distances")
      ->required();
  cmd->add_option("--obj", args->obj, "Also write the curves as OBJ polylines");
  cmd->add_option("--step", args->step, "Also write the curves as STEP B-spline curves");
  cmd->add_option("--iges", args->iges, "Also write the curves as IGES B-spline curves");
  cmd->add_option(
         "--corner-angle", args->corner_angle,
         "Corner filter: painted corners sharper than this many degrees are removed, (0, 180]")
      ->type_name("DEGREES")
      ->capture_default_str();
  cmd->add_flag("--no-corner-filter", args->no_corner_filter, "Trace the painting as it is");
  cmd->add_option("--crease-angle", args->crease_angle,
                  "Where a boundary runs along a fold of the part sharper than this many "
                  "degrees (a region filled up to a CAD edge), it stays on the fold; 180 "
                  "smooths it like the rest, (0, 180]")
      ->type_name("DEGREES")
      ->capture_default_str();
  CLI::Option* spacing =
      cmd->add_option(
             "--spacing", args->spacing,
             "Key-point spacing along the curves, in model units (default: about 4 traced edges)")
          ->type_name("LENGTH");
  cmd->add_flag("--uniform", args->uniform,
                "Uniform Catmull-Rom (the paper's) instead of centripetal");
  CLI::Option* tolerance =
      cmd->add_option(
             "--tolerance", args->tolerance,
             "Largest distance of the curves from the surface (default: 1e-6 of the part's size)")
          ->type_name("LENGTH");
  cmd->add_option("--painted-side", args->painted_side,
                  "Which material of each pair the brush painted over the other: higher "
                  "(the usual case, a region painted onto the part), lower (erasing), or "
                  "staircase (unknown: follow the traced boundary)")
      ->type_name("higher|lower|staircase")
      ->capture_default_str();
  cmd->add_option("--repaint", args->repaint,
                  "Also write the painting cut along the smooth curves (.3mf)");
  cmd->add_option("--filtered", args->filtered,
                  "Also write the painting after the corner filter (.3mf)");
  cmd->callback([args, spacing, tolerance] {
    args->spacing_given = spacing->count() > 0;
    args->tolerance_given = tolerance->count() > 0;
    run_boundary(*args);
  });
}

}  // namespace shotpaint::cli
