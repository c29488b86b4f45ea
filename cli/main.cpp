// shotpaint: paint material regions on meshes for multi-shot molding.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "commands.h"
#include "shotpaint/geometry/errors.h"

int main(int argc, char** argv) {
  CLI::App app{
      "shotpaint: paint material regions onto parts and scanned meshes, then export them.\n"
      "Run 'shotpaint demo' to paint the bundled example part."};
  app.require_subcommand(1);
  shotpaint::cli::add_paint_command(app);
  shotpaint::cli::add_info_command(app);
  shotpaint::cli::add_demo_command(app);
  shotpaint::cli::add_boundary_command(app);
  shotpaint::cli::add_trim_command(app);
  shotpaint::cli::add_split_command(app);
  shotpaint::cli::add_haptics_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const shotpaint::Error& e) {
    std::fprintf(stderr, "shotpaint: error: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "shotpaint: internal error: %s\n", e.what());
    return 3;
  }
  return 0;
}
