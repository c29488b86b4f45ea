#include "demo_pictures.h"

#include "shotpaint/export/render/render_png.h"

namespace shotpaint::cli {
namespace {

// A long part seen from above and in front, its length across the picture.
RenderOptions view() {
  RenderOptions o;
  o.width = 1600;
  o.height = 700;
  o.view_direction = Vec3(-0.35, -1.0, 0.75);
  return o;
}

Vec3 centroid(const TriangleMesh& m) {
  Vec3 sum = Vec3::Zero();
  for (const Vec3& p : m.positions) sum += p;
  return m.positions.empty() ? sum : Vec3(sum / double(m.positions.size()));
}

}  // namespace

void picture_of_painting(const LeafMesh& painted, const MaterialTable& materials,
                         const std::filesystem::path& png) {
  RenderMesh mesh;
  mesh.mesh = painted.mesh;
  mesh.face_rgb.reserve(painted.materials.size());
  for (Material m : painted.materials) mesh.face_rgb.push_back(materials.at(m).rgb);
  render_png({mesh}, png, view());
}

void picture_of_bodies(const std::vector<MeshBody>& bodies, const std::filesystem::path& png) {
  if (bodies.empty()) return;
  const Vec3 middle = centroid(bodies.front().mesh);
  const double size = bounding_box(bodies.front().mesh).diagonal();
  std::vector<RenderMesh> meshes;
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    RenderMesh m;
    m.mesh = bodies[i].mesh;
    m.rgb = bodies[i].material.rgb;
    if (i > 0) {
      // Away from the substrate's middle, across the part's length.
      Vec3 away = centroid(m.mesh) - middle;
      away.x() = 0.0;
      if (away.norm() > 0.0) m.offset = 0.12 * size * away.normalized();
    }
    meshes.push_back(std::move(m));
  }
  render_png(meshes, png, view());
}

}  // namespace shotpaint::cli
