// split_case OUTDIR: for each benchmark part, everything both routes of
// bench/split_vs_freecad.py start from, in OUTDIR/<part>/:
//   strokes.jsonl  the fixed painting, for `shotpaint split --strokes`
//   curves.json    its boundary curves as `shotpaint split` finds them, the
//                  points moved onto the part's exact faces (for FreeCAD)
//   case.json      the part file, thickness, cut direction (the painted
//                  region's mean normal), painted material, a point inside
//                  the painted region, the painted area
//   toothbrush.step  the generated default part (the other parts are read
//                  from occt-misc's STEP files where they are)
// Everything is computed on the part as read back from the file the routes
// read, so both see the same faces.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "shotpaint/export/cad/bodies_step.h"
#include "shotpaint/export/formats/curve_files.h"
#include "shotpaint/geometry/boundary/painting_boundaries.h"
#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/io/atomic_file.h"
#include "shotpaint/geometry/io/stroke_file.h"
#include "shotpaint/geometry/paint/triangle_bvh.h"
#include "split_cases.h"

namespace fs = std::filesystem;

namespace shotpaint::bench {
namespace {

nlohmann::json to_json(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

// A point of the tessellation moved onto its exact face.
Vec3 on_face(const BrepPart& part, const TessellatedPart& mesh, const TriangleBvh& bvh,
             const Vec3& x) {
  const SurfaceHit hit = bvh.closest_point(x);
  if (!hit.found()) throw TopologyError("the tessellation has no triangles");
  return to_face_point(part, mesh, hit.triangle, hit.barycentric).point;
}

void export_case(const SplitCase& c, const fs::path& folder) {
  fs::create_directories(folder);
  fs::path part_file = c.file;
  if (part_file.empty()) {
    part_file = fs::absolute(folder / (c.name + ".step"));
    write_bodies_cad(part_file, load_case_part(c));
  }
  const BrepPart part = read_brep_part(part_file);
  require_valid_solids(part, part_file.string());
  const TessellatedPart mesh = tessellate(part);
  std::unique_ptr<PaintedMesh> painted = paint_case(c, mesh);
  const Stroke stroke = case_stroke(c, *painted);
  const PaintingBoundaries traced = smooth_painting_boundaries(*painted);
  const TriangleBvh bvh(mesh.mesh);

  std::vector<ExportCurve> curves;
  for (const SmoothBoundary& b : traced.curves) {
    ExportCurve e;
    for (const Vec3& x : b.points) e.points.push_back(on_face(part, mesh, bvh, x));
    e.closed = b.traced.closed;
    e.left = b.traced.left;
    e.right = b.traced.right;
    e.max_surface_distance = b.max_surface_distance;
    e.max_raw_distance = b.max_raw_distance;
    curves.push_back(std::move(e));
  }
  write_curves_json(folder / "curves.json", curves);
  write_strokes_jsonl(folder / "strokes.jsonl", {stroke});

  const Vec3 inside = on_face(part, mesh, bvh, stroke.samples[stroke.samples.size() / 2].position);
  const Vec3 normal = painted_normal_sum(traced.leaves, 1);
  if (!(normal.norm() > 0.0))
    throw InvalidInputError(c.name + ": nothing is painted with material 1");
  const nlohmann::json j = {
      {"name", c.name},
      {"part", fs::absolute(part_file).string()},
      {"painted_where", c.painted_where},
      {"strokes", fs::absolute(folder / "strokes.jsonl").string()},
      {"curves", fs::absolute(folder / "curves.json").string()},
      {"thickness", c.thickness},
      {"direction", to_json(normal.normalized())},
      {"material", 1},
      {"inside_point", to_json(inside)},
      {"painted_area", leaf_material_areas(traced.leaves)[1]},
      {"part_volume", part.volume()},
      {"face_count", part.face_count()},
      {"triangles", mesh.mesh.triangles.size()},
  };
  write_file_atomically(folder / "case.json", [&](const fs::path& tmp) {
    std::ofstream out(tmp);
    out << j.dump(2) << "\n";
    if (!out) throw IoError(tmp.string() + ": cannot write");
  });
  std::cout << c.name << ": " << curves.size() << " curve(s)";
  for (const ExportCurve& e : curves) {
    std::cout << " [" << e.points.size() << " points, " << (e.closed ? "closed" : "open") << "]";
  }
  std::cout << ", painted area " << j["painted_area"].get<double>() << " -> " << folder.string()
            << "\n";
}

}  // namespace
}  // namespace shotpaint::bench

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: split_case OUTDIR\n");
    return 2;
  }
  try {
    for (const shotpaint::bench::SplitCase& c : shotpaint::bench::split_cases()) {
      shotpaint::bench::export_case(c, fs::path(argv[1]) / c.name);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "split_case: %s\n", e.what());
    return 1;
  }
  return 0;
}
