// Bodies of a split as CAD files: one named, coloured solid per body, with
// its molding material attached, so a CAD tool's tree shows which body is
// which shot.
#pragma once

#include <filesystem>

#include "shotpaint/export/cad/brep_part.h"

namespace shotpaint {

enum class BodiesCadFormat { kStep, kIges };

struct BodiesCadOptions {
  BodiesCadFormat format = BodiesCadFormat::kStep;  // STEP is written as AP214
};

// Writes every solid of `bodies` through an XCAF document: each solid a
// top-level shape named by its BrepBodyInfo::name ("body N", 1-based, when
// empty), coloured by its colour or else its material's (display sRGB values,
// written unchanged), and, in STEP, carrying its material's name
// (XCAFDoc_MaterialTool; no density). IGES keeps solids as B-rep solids with
// names and colours, but has no materials. Throws InvalidInputError for a part
// with no solid, IoError when the file cannot be written; nothing is left
// behind on failure.
void write_bodies_cad(const std::filesystem::path& path, const BrepPart& bodies,
                      const BodiesCadOptions& options = {});

}  // namespace shotpaint
