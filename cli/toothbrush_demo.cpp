// The main job: the bundled toothbrush (a B-rep made in code) has its grip
// painted by a bundled stroke session, the boundaries are smoothed onto the
// part, and it is split into a substrate and one overmold skin per painted
// material (mesh-painting paper, section 7, Fig. 18). Everything a mold
// designer would look at is written to one folder.
#include "toothbrush_demo.h"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli_support.h"
#include "demo_pictures.h"
#include "shotpaint/export/cad/bodies_step.h"
#include "shotpaint/export/cad/body_meshes.h"
#include "shotpaint/export/cad/split_painted_part.h"
#include "shotpaint/export/formats/bodies_3mf.h"
#include "shotpaint/export/formats/bodies_stl.h"
#include "shotpaint/export/render/render_png.h"
#include "shotpaint/geometry/boundary/curve_repaint.h"
#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/io/colored_obj.h"
#include "shotpaint/geometry/io/materials_file.h"
#include "shotpaint/geometry/io/painted_3mf.h"
#include "shotpaint/geometry/io/stroke_file.h"
#include "shotpaint/samples/toothbrush.h"
#include "split_output.h"

namespace shotpaint::cli {
namespace {

constexpr double kSkinThickness = 1.5;  // mm, the split's default

std::string fixed(double v, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, v);
  return buffer;
}

std::string sci(double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.2g", v);
  return buffer;
}

// The report for people: the checks, the step times and the pictures.
std::string report_markdown(const BrepSplitResult& r, const nlohmann::json& steps, bool pictures) {
  std::string md = "# Shotpaint demo: the toothbrush's grip as a two-shot molding\n\n";
  md +=
      "The bundled toothbrush handle (a B-rep made by Shotpaint, 190 mm) has a thumb pad and a "
      "finger rest painted on its grip (`grip_strokes.jsonl`). The boundaries were smoothed onto "
      "the part, and the part was split in skin mode: under each painted region a skin " +
      fixed(kSkinThickness, 1) + " mm thick, the substrate the rest.\n\n";
  if (pictures)
    md += "![painted part](painted.png)\n\n![split bodies, pulled apart](bodies.png)\n\n";
  md += "## Bodies\n\n| body | material | volume (mm³) | valid | closed |\n|---|---|---|---|---|\n";
  for (const BodyReport& b : r.report.bodies) {
    md += "| " + b.name + " | " + b.material + " | " + fixed(b.volume, 3) + " | " +
          (b.valid ? "yes" : "**no**") + " | " + (b.closed ? "yes" : "**no**") + " |\n";
  }
  md += "\n## Checks\n\n";
  md += "- Part volume " + fixed(r.report.input_volume, 3) +
        " mm³; the bodies' volumes sum to it "
        "within " +
        sci(r.report.volume_sum_error) + " (relative; the target is 1e-6).\n";
  md += "- Volume the bodies share, pair by pair: " + sci(r.report.overlap_volume) + " mm³.\n";
  for (const SkinThickness& t : r.skin_thickness) {
    md += "- " + t.material + " skin thickness, over " + std::to_string(t.samples) +
          " rays from its outer face: " + fixed(t.min, 4) + " to " + fixed(t.max, 4) +
          " mm (median " + fixed(t.median, 4) + "; asked " + fixed(kSkinThickness, 1) + ").\n";
  }
  md += "\n## Steps\n\n| step | seconds |\n|---|---|\n";
  double total = 0.0;
  for (const nlohmann::json& s : steps) {
    md +=
        "| " + s["step"].get<std::string>() + " | " + fixed(s["seconds"].get<double>(), 2) + " |\n";
    total += s["seconds"].get<double>();
  }
  md += "| **all** | **" + fixed(total, 2) + "** |\n";
  return md;
}

}  // namespace

void run_toothbrush_demo(const fs::path& folder) {
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) throw IoError(folder.string() + ": cannot create folder: " + ec.message());
  const fs::path stl_dir = folder / "bodies_stl";
  const MaterialTable materials = toothbrush_materials();
  std::cout << "Shotpaint demo: the bundled toothbrush, its grip painted and split for two-shot "
               "molding\n";
  nlohmann::json steps = nlohmann::json::array();
  StepClock clock(steps, "demo", /*lines=*/true);

  clock.begin("making the toothbrush (B-rep)");
  const BrepPart part = make_toothbrush_part();
  write_bodies_cad(folder / "toothbrush.step", part);
  clock.begin("tessellating");
  const TessellatedPart mesh = tessellate(part);
  clock.begin("painting the grip");
  PaintedMesh painted(mesh.mesh);
  const std::vector<Stroke> strokes = toothbrush_grip_strokes(painted);
  paint_session(painted, strokes, "the bundled strokes");
  write_strokes_jsonl(folder / "grip_strokes.jsonl", strokes);
  write_materials_json(folder / "materials.json", materials, 2);
  write_painted_3mf(folder / "toothbrush_painted.3mf", painted.forest(), materials);

  SplitOptions options;
  options.thickness = kSkinThickness;
  options.on_step = [&](const std::string& name) { clock.begin(name); };
  const PaintedPartSplit split = split_painted_part(part, mesh, painted, materials, options);
  const BrepSplitResult& result = split.split;
  clock.begin("meshing the bodies");
  const std::vector<MeshBody> meshes = body_meshes(result.bodies);
  clock.begin("repainting to the curves");
  // Repainted to the smooth curves: the regions as the split cut them.
  const LeafMesh repainted =
      repaint_to_curves(split.boundaries.leaves, split.boundaries.curves).mesh;
  clock.begin("writing STEP, 3MF, STL and OBJ");
  write_colored_obj(folder / "toothbrush_painted.obj", repainted, materials);
  write_bodies_cad(folder / "toothbrush_bodies.step", result.bodies);
  write_bodies_3mf(folder / "toothbrush_bodies.3mf", meshes);
  fs::create_directories(stl_dir, ec);
  if (ec) throw IoError(stl_dir.string() + ": cannot create folder: " + ec.message());
  write_bodies_stl(stl_dir, meshes);
  const bool pictures = renderer_available();
  if (pictures) {
    clock.begin("rendering pictures (POV-Ray)");
    picture_of_painting(repainted, materials, folder / "painted.png");
    picture_of_bodies(meshes, folder / "bodies.png");
  }
  clock.begin("");

  write_text_file(folder / "report.json",
                  report_json(result.report, result.skin_thickness, steps).dump(2) + "\n");
  write_text_file(folder / "report.md", report_markdown(result, steps, pictures));

  std::cout << "\n" << result.report.bodies.size() << " bodies (mm, mm3):\n";
  print_bodies(std::cout, result.report, result.skin_thickness, "valid");
  std::cout << "files in " << folder.string() << ":\n"
            << "  toothbrush.step           the part, as made\n"
            << "  grip_strokes.jsonl        the stroke session; materials.json its materials\n"
            << "  toothbrush_painted.3mf    the painted part (opens painted in PrusaSlicer)\n"
            << "  toothbrush_painted.obj    the same repainted to the curves, a group and\n"
            << "                            colour (.mtl) per material\n"
            << "  toothbrush_bodies.step    one named, coloured solid per body (FreeCAD)\n"
            << "  toothbrush_bodies.3mf     one object per body (PrusaSlicer)\n"
            << "  bodies_stl/               one STL per body\n"
            << "  report.md, report.json    the checks and the step times\n";
  if (pictures) {
    std::cout << "  painted.png, bodies.png   pictures (POV-Ray)\n";
  } else {
    std::cout << "  (no pictures: POV-Ray is not installed; scripts/setup.sh installs it)\n";
  }
}

}  // namespace shotpaint::cli
