// Materials files: a JSON list of {"id": 1, "name": "TPE grip", "color": "#2060c0"},
// each entry over the defaults of MaterialTable.
#pragma once

#include <filesystem>

#include "shotpaint/geometry/materials.h"

namespace shotpaint {

// Throws ParseError (with the list index or the byte) for malformed JSON, an
// unknown or missing field, an id outside 0..15 or given twice, an empty name
// or a colour that is not #rrggbb; IoError when the file cannot be read.
MaterialTable read_materials_json(const std::filesystem::path& path);

// Writes materials 0..last in the same format, atomically. Throws
// InvalidInputError for a `last` outside 0..15, IoError when it cannot write.
void write_materials_json(const std::filesystem::path& path, const MaterialTable& materials,
                          Material last);

}  // namespace shotpaint
