// The main job (`shotpaint demo`): the bundled toothbrush painted, split
// into a substrate and overmold skins, checked, exported and reported.
#pragma once

#include <filesystem>

namespace shotpaint::cli {

// Writes everything into `folder` (created if needed) and prints the steps
// with their times, the bodies and the checks. Throws like `shotpaint split`.
void run_toothbrush_demo(const std::filesystem::path& folder);

}  // namespace shotpaint::cli
