// A haptic session as it was painted: the kernel's stroke format (JSON
// Lines, see stroke_file.h) with each sample's force "f" (newtons) and
// buttons "b" added, so `shotpaint paint --strokes` replays it into the
// kernel offline and the simulated device can play it back.
#pragma once

#include <filesystem>
#include <vector>

#include "shotpaint/haptics/paint_loop.h"

namespace shotpaint::haptics {

// Written atomically. Throws InvalidInputError for a sample the stroke
// reader would refuse, IoError when the file cannot be written.
void write_session_jsonl(const std::filesystem::path& path,
                         const std::vector<PaintedSample>& samples);

}  // namespace shotpaint::haptics
