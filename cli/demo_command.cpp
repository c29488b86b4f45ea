#include <chrono>
#include <filesystem>
#include <iostream>
#include <set>

#include "cli_support.h"
#include "commands.h"
#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/io/colored_ply.h"
#include "shotpaint/geometry/io/mesh_io.h"
#include "shotpaint/geometry/io/painted_3mf.h"
#include "shotpaint/geometry/paint/leaf_mesh.h"
#include "shotpaint/samples/handle_part.h"
#include "toothbrush_demo.h"

namespace shotpaint::cli {
namespace {

// The painting-only demo: a coarse handle mesh generated in code, painted
// with an "S" inside one of its big triangles and a grip band (paper, Fig. 8).
void run_handle_demo(const std::filesystem::path& folder) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) throw IoError(folder.string() + ": cannot create folder: " + ec.message());

  const auto t0 = std::chrono::steady_clock::now();
  TriangleMesh part = make_handle_part();
  const std::vector<Stroke> strokes = make_default_strokes(part);
  write_stl(folder / "handle.stl", part);
  write_strokes_jsonl(folder / "strokes.jsonl", strokes);

  MaterialTable materials;
  materials.set({0, "PP substrate", materials.at(0).rgb});
  materials.set({1, "S logo", materials.at(1).rgb});
  materials.set({2, "TPE grip", materials.at(2).rgb});

  PaintedMesh mesh(std::move(part));
  const SessionStats stats = paint_session(mesh, strokes);
  const auto t1 = std::chrono::steady_clock::now();

  const fs::path painted = folder / "handle_painted.3mf";
  const fs::path ply = folder / "handle_painted.ply";
  write_painted_3mf(painted, mesh.forest(), materials);
  write_colored_ply(ply, extract_leaf_mesh(mesh.forest()), materials);

  std::set<NodeId> s_triangles;
  const SubdivisionForest& f = mesh.forest();
  for (NodeId root = 0; root < f.base_triangle_count(); ++root) {
    f.for_each_leaf(root, [&](NodeId leaf) {
      if (f.node(leaf).material == 1) s_triangles.insert(root);
    });
  }
  const double ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
  std::cout << "Shotpaint demo: a generated handle painted with " << stats.strokes << " strokes ("
            << stats.samples << " samples) in " << ms << " ms\n";
  print_summary(std::cout, describe(mesh, materials));
  std::cout << "  the S logo lies inside " << s_triangles.size() << " original triangle(s)\n";
  std::cout << "  files in " << folder.string() << ":\n"
            << "    handle.stl            the unpainted part\n"
            << "    strokes.jsonl         the stroke session\n"
            << "    handle_painted.3mf    painted model (opens painted in PrusaSlicer)\n"
            << "    handle_painted.ply    painted triangles with face colours\n";
}

}  // namespace

void add_demo_command(CLI::App& app) {
  auto folder = std::make_shared<std::string>("shotpaint-demo");
  auto handle = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand(
      "demo",
      "The main job: paint the bundled toothbrush's grip, split it for two-shot molding, and "
      "write STEP, 3MF, STL, a report and pictures");
  cmd->add_option("-o,--output-dir", *folder, "Folder for the results")->capture_default_str();
  cmd->add_flag("--handle", *handle,
                "Instead, the painting-only demo on a coarse handle mesh (an S inside one "
                "triangle, paper Fig. 8)");
  cmd->callback([folder, handle] {
    if (*handle) {
      run_handle_demo(*folder);
    } else {
      run_toothbrush_demo(*folder);
    }
  });
}

}  // namespace shotpaint::cli
