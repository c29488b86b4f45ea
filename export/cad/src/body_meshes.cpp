// Each body is tessellated as a part of its own, so that its mesh is closed by
// itself: a split's bodies share their cutting faces, and one tessellation of
// the whole compound would weld them into a single non-manifold mesh.
#include "shotpaint/export/cad/body_meshes.h"

#include "occt_part.h"
#include "shotpaint/geometry/materials.h"

namespace shotpaint {

std::vector<MeshBody> body_meshes(const BrepPart& bodies, const TessellationOptions& options) {
  const BrepPart::Impl& p = bodies.impl();
  const MaterialInfo base = MaterialTable().at(0);
  std::vector<MeshBody> out;
  out.reserve(static_cast<std::size_t>(p.solids.Extent()));
  for (int s = 1; s <= p.solids.Extent(); ++s) {
    const BrepBodyInfo& info = p.bodies[static_cast<std::size_t>(s - 1)];
    MeshBody body;
    body.name = info.name;
    body.material = info.material.value_or(base);
    body.mesh = tessellate(make_part(p.solids(s)), options).mesh;
    out.push_back(std::move(body));
  }
  return out;
}

}  // namespace shotpaint
