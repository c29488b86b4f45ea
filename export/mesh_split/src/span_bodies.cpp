#include "span_bodies.h"

#include <string>
#include <unordered_map>

#include "halfedges.h"
#include "shotpaint/geometry/errors.h"
#include "skin_tool.h"
#include "span_patch.h"
#include "split_text.h"

namespace shotpaint {
namespace {

// A mesh of the triangles given, over `positions`, keeping only the vertices
// they use.
TriangleMesh compact(const std::vector<Vec3>& positions, const std::vector<Tri>& triangles) {
  TriangleMesh out;
  std::unordered_map<std::uint32_t, std::uint32_t> index;
  for (const Tri& t : triangles) {
    Tri u;
    for (int j = 0; j < 3; ++j) {
      const auto [it, inserted] =
          index.try_emplace(t[j], static_cast<std::uint32_t>(out.positions.size()));
      if (inserted) out.positions.push_back(positions[t[j]]);
      u[j] = it->second;
    }
    out.triangles.push_back(u);
  }
  return out;
}

// The patch's border as one loop of vertices v0, v1, ..., each vi -> vi+1 an
// edge of a patch triangle (so the patch lies on its left).
std::vector<std::uint32_t> border_loop(const TriangleMesh& part,
                                       const std::vector<Material>& materials,
                                       const std::vector<std::uint32_t>& patch,
                                       const std::unordered_map<std::uint64_t, std::uint32_t>& owner,
                                       const MaterialTable& names, const std::string& which) {
  const Material m = materials[patch.front()];
  std::unordered_map<std::uint32_t, std::uint32_t> next;  // border: from -> to
  for (std::uint32_t t : patch) {
    const Tri& tri = part.triangles[t];
    for (int j = 0; j < 3; ++j) {
      const std::uint32_t a = tri[j], b = tri[(j + 1) % 3];
      const Material other = materials[owner.at(directed_key(b, a))];
      if (other == m) continue;
      if (other != 0) {
        throw InvalidInputError(which + " borders the " + names.at(other).name +
                                " region at " + text(part.positions[a]) +
                                ": spanning surfaces close regions that border only the "
                                "substrate; cut it with sweeps (--surface sweep) or use skin mode");
      }
      if (!next.emplace(a, b).second) {
        throw InvalidInputError(which + ": its border touches itself at " +
                                text(part.positions[a]) +
                                ", so no one surface spans it; use --surface sweep or skin mode");
      }
    }
  }
  std::vector<std::uint32_t> loop;
  const std::uint32_t start = next.begin()->first;
  for (std::uint32_t v = start;;) {
    loop.push_back(v);
    v = next.at(v);
    if (v == start) break;
  }
  if (loop.size() != next.size()) {
    throw InvalidInputError(which + " has more than one border loop (a band round the part, or "
                            "a region with holes): a spanning surface closes one loop; use "
                            "--surface sweep or skin mode");
  }
  return loop;
}

}  // namespace

SpannedBodies split_by_spanning_surfaces(const TriangleMesh& part,
                                         const std::vector<Material>& materials,
                                         const MaterialTable& names, bool fair) {
  std::unordered_map<std::uint64_t, std::uint32_t> owner;
  owner.reserve(3 * part.triangles.size());
  for (std::uint32_t t = 0; t < part.triangles.size(); ++t) {
    const Tri& tri = part.triangles[t];
    for (int j = 0; j < 3; ++j) owner[directed_key(tri[j], tri[(j + 1) % 3])] = t;
  }
  std::map<Material, std::vector<std::uint32_t>> by_material;
  std::vector<Tri> substrate;
  for (std::uint32_t t = 0; t < part.triangles.size(); ++t) {
    if (materials[t] == 0) {
      substrate.push_back(part.triangles[t]);
    } else {
      by_material[materials[t]].push_back(t);
    }
  }
  std::vector<Vec3> positions = part.positions;
  std::map<Material, std::vector<Tri>> bodies;
  for (const auto& [m, triangles] : by_material) {
    for (const std::vector<std::uint32_t>& patch : patch_components(part, triangles)) {
      const std::string which = "the " + names.at(m).name + " region near " +
                                text(part.positions[part.triangles[patch.front()][0]]);
      const std::vector<std::uint32_t> loop =
          border_loop(part, materials, patch, owner, names, which);
      std::vector<Vec3> points, outside;
      for (std::uint32_t v : loop) points.push_back(part.positions[v]);
      for (std::size_t i = 0; i < loop.size(); ++i) {
        // Off each border edge along the surface's normal there (the mean
        // of its two triangles'), as far as the edge is long.
        const std::uint32_t a = loop[i], b = loop[(i + 1) % loop.size()];
        Vec3 normal = Vec3::Zero();
        for (std::uint32_t t : {owner.at(directed_key(a, b)), owner.at(directed_key(b, a))}) {
          const Tri& tri = part.triangles[t];
          const Vec3& p = part.positions[tri[0]];
          normal += (part.positions[tri[1]] - p).cross(part.positions[tri[2]] - p).normalized();
        }
        const Vec3 pa = part.positions[a], pb = part.positions[b];
        outside.push_back(0.5 * (pa + pb) + (pb - pa).norm() * normal.normalized());
      }
      const std::optional<SpanPatch> span = span_loop(points, outside, fair);
      if (!span) {
        throw TopologyError(which + ": no surface spans its border (it folds onto itself); "
                            "use --surface sweep or skin mode");
      }
      const std::uint32_t n = static_cast<std::uint32_t>(loop.size());
      const std::uint32_t first_inner = static_cast<std::uint32_t>(positions.size());
      positions.insert(positions.end(), span->inner.begin(), span->inner.end());
      auto vertex = [&](std::uint32_t k) { return k < n ? loop[k] : first_inner + (k - n); };
      // The body's closing patch runs each border edge v0 -> v1 backwards;
      // the span's own orientation is whatever the hole filling chose.
      bool flip = false;
      for (const auto& t : span->triangles) {
        for (int j = 0; j < 3; ++j) {
          if (t[j] == 0 && t[(j + 1) % 3] == 1) flip = true;
        }
      }
      std::vector<Tri>& body = bodies[m];
      for (std::uint32_t t : patch) body.push_back(part.triangles[t]);
      for (const auto& t : span->triangles) {
        const Tri in{vertex(t[0]), vertex(t[1]), vertex(t[2])};
        const Tri out{in[0], in[2], in[1]};
        body.push_back(flip ? out : in);
        substrate.push_back(flip ? in : out);
      }
    }
  }
  SpannedBodies out;
  out.substrate = compact(positions, substrate);
  for (const auto& [m, triangles] : bodies) out.bodies[m] = compact(positions, triangles);
  return out;
}

}  // namespace shotpaint
