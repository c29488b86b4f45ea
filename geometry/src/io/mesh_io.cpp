#include "shotpaint/geometry/io/mesh_io.h"

#include <algorithm>
#include <cctype>
#include <string>

#include "mesh_reader_support.h"
#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/io/painted_3mf.h"

namespace shotpaint {

TriangleMesh read_mesh(const std::filesystem::path& path) {
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension == ".stl") return read_stl(path);
  if (extension == ".obj") return read_obj(path);
  if (extension == ".off") return read_off(path);
  if (extension == ".ply") return read_ply(path);
  if (extension == ".3mf") {
    // The painted-3MF module owns the format; the same checks apply to its result.
    TriangleMesh mesh = read_3mf_mesh(path);
    mesh_reading::require_triangles(path, mesh);
    return mesh;
  }
  throw InvalidInputError(
      path.string() + ": unknown mesh format " +
      (extension.empty() ? std::string("(no extension)") : "'" + extension + "'") +
      "; supported: .stl .obj .off .ply .3mf");
}

}  // namespace shotpaint
