// Boundary curves as B-spline curves in STEP or IGES, through OpenCASCADE.
// Closed curves become periodic interpolations. This header keeps OCCT out of
// its users: only the .cpp includes OCCT.
#pragma once

#include <filesystem>
#include <vector>

#include "shotpaint/export/formats/curve_files.h"

namespace shotpaint {

enum class CurveCadFormat { kStep, kIges };

struct CurveCadOptions {
  CurveCadFormat format = CurveCadFormat::kStep;
  // Interpolation points closer than this are merged first (OCCT throws on them).
  double point_tolerance = 1e-7;
};

// Writes one B-spline edge per curve (named by its materials). Throws
// InvalidInputError for an empty list or a curve with fewer than 2 distinct
// points (3 when closed), IoError when the file cannot be written; nothing is left behind.
void write_curves_cad(const std::filesystem::path& path, const std::vector<ExportCurve>& curves,
                      const CurveCadOptions& options = {});

}  // namespace shotpaint
