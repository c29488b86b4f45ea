#include <iostream>

#include "cli_support.h"
#include "commands.h"

namespace shotpaint::cli {

void add_info_command(CLI::App& app) {
  auto path = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand("info", "Describe a mesh or a painted model");
  cmd->add_option("file", *path, "STL, OBJ, PLY, OFF or 3MF")->required();
  cmd->add_flag("--json", *json, "Print as JSON");
  cmd->callback([path, json] {
    const LoadedPart part = load_part(*path, BrushOptions{});
    nlohmann::json report = describe(*part.mesh, part.materials);
    report["file"] = *path;
    report["resampled_trees"] = part.resampled_trees;
    if (*json) {
      std::cout << report.dump(2) << "\n";
      return;
    }
    std::cout << *path << "\n";
    print_summary(std::cout, report);
    if (part.resampled_trees > 0) {
      std::cout << "  note: " << part.resampled_trees
                << " triangles carried painting from another program and were resampled\n";
    }
  });
}

}  // namespace shotpaint::cli
