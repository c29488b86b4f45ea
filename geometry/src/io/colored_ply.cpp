#include "shotpaint/geometry/io/colored_ply.h"

#include <bit>
#include <cstring>
#include <string>

#include "leaf_mesh_check.h"
#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/io/atomic_file.h"

namespace shotpaint {
namespace {

// Little-endian byte order whatever the host's.
void put_u32(std::string& out, std::uint32_t x) {
  for (int k = 0; k < 4; ++k) out.push_back(static_cast<char>((x >> (8 * k)) & 0xFF));
}
void put_f32(std::string& out, float x) { put_u32(out, std::bit_cast<std::uint32_t>(x)); }

std::string header(std::size_t vertices, std::size_t faces) {
  return "ply\n"
         "format binary_little_endian 1.0\n"
         "comment Shotpaint painted mesh: face colour and material id per leaf triangle\n"
         "element vertex " +
         std::to_string(vertices) +
         "\n"
         "property float x\n"
         "property float y\n"
         "property float z\n"
         "element face " +
         std::to_string(faces) +
         "\n"
         "property list uchar int vertex_indices\n"
         "property uchar red\n"
         "property uchar green\n"
         "property uchar blue\n"
         "property uchar material\n"
         "end_header\n";
}

}  // namespace

void write_colored_ply(const std::filesystem::path& path, const LeafMesh& leaves,
                       const MaterialTable& materials) {
  require_writable(leaves, "write_colored_ply");
  const TriangleMesh& mesh = leaves.mesh;
  std::string data = header(mesh.positions.size(), mesh.triangles.size());
  data.reserve(data.size() + 12 * mesh.positions.size() + 17 * mesh.triangles.size());
  for (const Vec3& p : mesh.positions) {
    for (int k = 0; k < 3; ++k) put_f32(data, static_cast<float>(p[k]));
  }
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Material m = leaves.materials[t];
    data.push_back(3);
    for (std::uint32_t v : mesh.triangles[t]) put_u32(data, v);
    for (std::uint8_t c : materials.at(m).rgb) data.push_back(static_cast<char>(c));
    data.push_back(static_cast<char>(m));
  }
  write_bytes_atomically(path, data);
}

}  // namespace shotpaint
