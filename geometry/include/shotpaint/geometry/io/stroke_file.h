// Stroke sessions as JSON Lines, one sample per line:
//   {"stroke": 0, "t": 0.0, "p": [x, y, z], "r": 2.0, "m": 1, "n": [nx, ny, nz]}
// "n" (the force direction) is optional. Consecutive lines with the same
// "stroke" value form one stroke. A session recorded by `shotpaint haptics
// run` adds "f" (the force sent that tick, newtons) and "b" (the buttons
// held, a bit mask): checked, not used for painting.
#pragma once

#include <filesystem>
#include <vector>

#include "shotpaint/geometry/paint/stroke.h"

namespace shotpaint {

// Throws ParseError naming the line for malformed JSON, a missing or mistyped
// field, NaN/infinite numbers, a radius <= 0, a material outside 0..15, a zero
// force direction, or a stroke id that reappears after another stroke. Blank
// lines are skipped. "t" is optional (default: the sample's index within its
// stroke) and must not decrease within a stroke; "n" is normalised.
// Throws IoError when the file cannot be read.
std::vector<Stroke> read_strokes_jsonl(const std::filesystem::path& path);
// Writes the same format atomically (strokes without samples are left out).
// Throws InvalidInputError for a sample the reader would reject or a stroke id
// used twice, IoError when the file cannot be written.
void write_strokes_jsonl(const std::filesystem::path& path, const std::vector<Stroke>& strokes);

}  // namespace shotpaint
