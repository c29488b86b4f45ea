// Saving and loading the painted model as 3MF: the base mesh, one
// `slic3rpe:mmu_segmentation` string per painted base triangle (so PrusaSlicer
// 2.5 opens it painted), core-3MF <basematerials> with names and colours and a
// per-triangle pid/p1 (the material covering most of the triangle).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "shotpaint/geometry/io/mmu_segmentation.h"
#include "shotpaint/geometry/materials.h"
#include "shotpaint/geometry/paint/subdivision_forest.h"
#include "shotpaint/geometry/triangle_mesh.h"

namespace shotpaint {

struct Painted3mf {
  TriangleMesh base;
  MaterialTable materials;
  std::vector<PaintTree> trees;  // one per base triangle
};

// Writes atomically (nothing is left behind on failure). Throws IoError, or
// InvalidInputError when a leaf has material 15 or more (no PrusaSlicer state).
void write_painted_3mf(const std::filesystem::path& path, const SubdivisionForest& forest,
                       const MaterialTable& materials);

// Reads any 3MF: all mesh objects of the build merged into one mesh (item
// transforms applied), paint trees where present, base materials where
// present. Throws ParseError (entry and element named) or IoError.
Painted3mf read_painted_3mf(const std::filesystem::path& path);

// Just the geometry, for read_mesh().
TriangleMesh read_3mf_mesh(const std::filesystem::path& path);

}  // namespace shotpaint
