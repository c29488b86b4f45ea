#include "shotpaint/geometry/io/colored_obj.h"

#include <charconv>
#include <string>
#include <vector>

#include "leaf_mesh_check.h"
#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/io/atomic_file.h"

namespace shotpaint {
namespace {

void put_number(std::string& out, double x) {
  char text[32];
  const auto end = std::to_chars(text, text + sizeof text, x).ptr;
  out.append(text, end);
}

}  // namespace

std::string obj_material_name(Material id, const std::string& name) {
  std::string out = "m" + std::to_string(id) + "_";
  for (char c : name) out.push_back(c == ' ' || c == '\t' || c == '\n' || c == '\r' ? '_' : c);
  return out;
}

void write_colored_obj(const std::filesystem::path& path, const LeafMesh& leaves,
                       const MaterialTable& materials) {
  require_writable(leaves, "write_colored_obj");
  const TriangleMesh& mesh = leaves.mesh;
  std::vector<std::vector<std::uint32_t>> by_material(kMaterialCount);
  for (std::uint32_t t = 0; t < mesh.triangles.size(); ++t)
    by_material[leaves.materials[t]].push_back(t);

  std::filesystem::path library = path;
  library.replace_extension(".mtl");
  std::string mtl = "# Shotpaint materials\n";
  std::string obj = "# Shotpaint painted mesh: one group per material\nmtllib " +
                    library.filename().string() + "\n";
  obj.reserve(obj.size() + 40 * mesh.positions.size() + 24 * mesh.triangles.size());
  for (const Vec3& p : mesh.positions) {
    obj += "v";
    for (int k = 0; k < 3; ++k) obj += ' ', put_number(obj, p[k]);
    obj += '\n';
  }
  for (Material m = 0; m < kMaterialCount; ++m) {
    if (by_material[m].empty()) continue;
    const MaterialInfo& info = materials.at(m);
    const std::string name = obj_material_name(m, info.name);
    mtl += "newmtl " + name + "\nKd";
    for (std::uint8_t c : info.rgb) mtl += ' ', put_number(mtl, c / 255.0);
    mtl += "\n\n";
    obj += "g " + name + "\nusemtl " + name + "\n";
    for (std::uint32_t t : by_material[m]) {
      obj += "f";
      for (std::uint32_t v : mesh.triangles[t]) obj += ' ' + std::to_string(v + 1);
      obj += '\n';
    }
  }
  write_bytes_atomically(library, mtl);
  write_bytes_atomically(path, obj);
}

}  // namespace shotpaint
