// Reading triangle meshes from STL (ASCII and binary), OBJ, PLY, OFF and 3MF.
// Every reader checks what it reads and throws ParseError naming the file and
// the line or byte offset, IoError when the file cannot be opened, and
// TopologyError when the file holds no triangle.
#pragma once

#include <filesystem>

#include "shotpaint/geometry/triangle_mesh.h"

namespace shotpaint {

// Chooses the reader from the extension (case-insensitive). Throws
// InvalidInputError for an unknown extension.
TriangleMesh read_mesh(const std::filesystem::path& path);

// STL, ASCII or binary (told apart by content, not by the word "solid").
// Coincident vertices are welded by exact position.
TriangleMesh read_stl(const std::filesystem::path& path);
// OBJ: `v` and `f` lines (polygons fan-triangulated, negative indices allowed).
TriangleMesh read_obj(const std::filesystem::path& path);
// OFF (plain, ASCII).
TriangleMesh read_off(const std::filesystem::path& path);
// PLY (ASCII and binary), read through OpenMesh.
TriangleMesh read_ply(const std::filesystem::path& path);

// Binary STL writer, used by tests and by later export steps.
void write_stl(const std::filesystem::path& path, const TriangleMesh& mesh);

}  // namespace shotpaint
