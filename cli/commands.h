// The shotpaint subcommands. Each registers itself on the application and
// runs from CLI11's callback; errors propagate as shotpaint exceptions.
#pragma once

#include <CLI/CLI.hpp>

namespace shotpaint::cli {

void add_paint_command(CLI::App& app);
void add_info_command(CLI::App& app);
void add_demo_command(CLI::App& app);
void add_boundary_command(CLI::App& app);
void add_haptics_command(CLI::App& app);
void add_trim_command(CLI::App& app);
void add_split_command(CLI::App& app);

}  // namespace shotpaint::cli
