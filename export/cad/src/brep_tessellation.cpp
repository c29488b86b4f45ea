// Tessellation through BRepMesh. Each face gets its own triangulation, whose
// nodes on a shared edge come from that edge's single discretisation; welding
// nodes that coincide (to 1e-9 of the diagonal) therefore joins the faces, and
// closes periodic faces across their seams, without any search along edges.
#include "shotpaint/export/cad/brep_tessellation.h"

#include <BRepMesh_IncrementalMesh.hxx>
#include <BRepTools.hxx>
#include <BRep_Tool.hxx>
#include <GeomLProp_SLProps.hxx>
#include <Geom_Surface.hxx>
#include <Poly_Triangulation.hxx>
#include <ShapeAnalysis_Surface.hxx>
#include <Standard_Failure.hxx>
#include <TopLoc_Location.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Face.hxx>
#include <cmath>
#include <string>
#include <unordered_map>

#include "occt_part.h"
#include "shotpaint/geometry/errors.h"

namespace shotpaint {
namespace {

// Nodes closer than `tolerance` become one vertex: a hash of grid cells of
// that size, each node checked against the 27 cells around it.
class Welder {
 public:
  Welder(TriangleMesh& mesh, double tolerance) : mesh_(mesh), tolerance_(tolerance) {}

  std::uint32_t add(const Vec3& p) {
    const Key k = key(p);
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = cells_.find(Key{k.x + dx, k.y + dy, k.z + dz});
          if (it == cells_.end()) continue;
          for (const std::uint32_t v : it->second) {
            if ((mesh_.positions[v] - p).norm() <= tolerance_) return v;
          }
        }
      }
    }
    const auto id = static_cast<std::uint32_t>(mesh_.positions.size());
    mesh_.positions.push_back(p);
    cells_[k].push_back(id);
    return id;
  }

 private:
  struct Key {
    long long x, y, z;
    bool operator==(const Key&) const = default;
  };
  struct Hash {
    std::size_t operator()(const Key& k) const {
      return static_cast<std::size_t>(k.x * 73856093LL ^ k.y * 19349663LL ^ k.z * 83492791LL);
    }
  };
  Key key(const Vec3& p) const {
    return {std::llround(p.x() / tolerance_), std::llround(p.y() / tolerance_),
            std::llround(p.z() / tolerance_)};
  }

  TriangleMesh& mesh_;
  double tolerance_;
  std::unordered_map<Key, std::vector<std::uint32_t>, Hash> cells_;
};

constexpr int kMeshAttempts = 4;

// The first face (0-based) with a triangle facing against its surface's
// normal at the triangle's centre, or -1: BRepMesh's rare folded meshes.
int first_folded_face(const BrepPart::Impl& p) {
  for (int f = 1; f <= p.faces.Extent(); ++f) {
    const TopoDS_Face& face = TopoDS::Face(p.faces(f));
    TopLoc_Location location;
    const Handle(Poly_Triangulation) tri = BRep_Tool::Triangulation(face, location);
    if (tri.IsNull() || !tri->HasUVNodes()) continue;
    const Handle(Geom_Surface) surface = BRep_Tool::Surface(face);
    const gp_Trsf to_world = location.Transformation();
    for (int t = 1; t <= tri->NbTriangles(); ++t) {
      int n[3];
      tri->Triangle(t).Get(n[0], n[1], n[2]);
      const gp_Pnt a = tri->Node(n[0]).Transformed(to_world);
      const gp_Pnt b = tri->Node(n[1]).Transformed(to_world);
      const gp_Pnt c = tri->Node(n[2]).Transformed(to_world);
      const gp_Vec normal = gp_Vec(a, b).Crossed(gp_Vec(a, c));
      const gp_XY uv =
          (tri->UVNode(n[0]).XY() + tri->UVNode(n[1]).XY() + tri->UVNode(n[2]).XY()) / 3.0;
      GeomLProp_SLProps props(surface, uv.X(), uv.Y(), 1, 1e-9);
      if (!props.IsNormalDefined()) continue;  // at a pole: nothing to compare
      // The triangles wind like the surface's (u, v): the face's orientation
      // is applied when they are copied out, not here.
      if (normal.Dot(gp_Vec(props.Normal())) < 0.0) return f - 1;
    }
  }
  return -1;
}

}  // namespace

TessellatedPart tessellate(const BrepPart& part, const TessellationOptions& options) {
  const BrepPart::Impl& p = part.impl();
  if (!(options.linear_deflection >= 0.0) || !std::isfinite(options.linear_deflection)) {
    throw InvalidInputError("the linear deflection must be a finite number >= 0, got " +
                            std::to_string(options.linear_deflection));
  }
  if (!(options.angular_deflection > 0.0) || !std::isfinite(options.angular_deflection)) {
    throw InvalidInputError("the angular deflection must be a finite number > 0, got " +
                            std::to_string(options.angular_deflection));
  }
  if (p.faces.Extent() == 0) throw InvalidInputError("the part has no faces to tessellate");
  const double diagonal = part.bounds().diagonal();
  TessellatedPart out;
  out.linear_deflection =
      options.linear_deflection > 0.0 ? options.linear_deflection : 1e-3 * diagonal;
  // BRepMesh can fold a B-spline face at one deflection and not at a nearby
  // one; a finer retry is cheap next to handing the painter a mesh that
  // overlaps itself.
  int folded_face = -1;
  double deflection = out.linear_deflection;
  for (int attempt = 0; attempt < kMeshAttempts; ++attempt, deflection *= 0.8) {
    try {
      BRepTools::Clean(p.shape);
      BRepMesh_IncrementalMesh mesher(p.shape, deflection, false, options.angular_deflection,
                                      false);
      if (!mesher.IsDone())
        throw TopologyError("the part could not be tessellated (BRepMesh failed)");
    } catch (const Standard_Failure& e) {
      throw TopologyError(std::string("the part could not be tessellated: ") +
                          e.GetMessageString());
    }
    folded_face = first_folded_face(p);
    if (folded_face < 0) break;
  }
  if (folded_face >= 0) {
    throw TopologyError("face " + std::to_string(folded_face) +
                        " of the part folds over itself when meshed, at every deflection tried");
  }
  out.linear_deflection = deflection;

  Welder weld(out.mesh, 1e-9 * diagonal);
  std::vector<std::uint32_t> node_vertex;
  for (int f = 1; f <= p.faces.Extent(); ++f) {
    const TopoDS_Face& face = TopoDS::Face(p.faces(f));
    TopLoc_Location location;
    const Handle(Poly_Triangulation) tri = BRep_Tool::Triangulation(face, location);
    if (tri.IsNull() || tri->NbTriangles() == 0) {
      throw TopologyError("face " + std::to_string(f - 1) + " of the part could not be meshed");
    }
    const gp_Trsf to_world = location.Transformation();
    node_vertex.assign(static_cast<std::size_t>(tri->NbNodes()) + 1, 0);
    for (int n = 1; n <= tri->NbNodes(); ++n) {
      const gp_Pnt q = tri->Node(n).Transformed(to_world);
      node_vertex[static_cast<std::size_t>(n)] = weld.add(Vec3(q.X(), q.Y(), q.Z()));
    }
    const bool reversed = face.Orientation() == TopAbs_REVERSED;
    for (int t = 1; t <= tri->NbTriangles(); ++t) {
      int n[3];
      tri->Triangle(t).Get(n[0], n[1], n[2]);
      if (reversed) std::swap(n[1], n[2]);
      const Tri v{node_vertex[static_cast<std::size_t>(n[0])],
                  node_vertex[static_cast<std::size_t>(n[1])],
                  node_vertex[static_cast<std::size_t>(n[2])]};
      if (v[0] == v[1] || v[1] == v[2] || v[2] == v[0]) continue;  // collapsed at a pole
      std::array<Vec2, 3> uv;
      for (int k = 0; k < 3; ++k) {
        const gp_Pnt2d w = tri->HasUVNodes() ? tri->UVNode(n[k]) : gp_Pnt2d(0.0, 0.0);
        uv[k] = Vec2(w.X(), w.Y());
      }
      out.mesh.triangles.push_back(v);
      out.face_of.push_back(static_cast<std::uint32_t>(f - 1));
      out.corner_uv.push_back(uv);
    }
  }
  return out;
}

FacePoint to_face_point(const BrepPart& part, const TessellatedPart& mesh, std::uint32_t triangle,
                        const Vec3& barycentric) {
  if (triangle >= mesh.face_of.size()) {
    throw InvalidInputError("triangle " + std::to_string(triangle) + " of a tessellation with " +
                            std::to_string(mesh.face_of.size()) + " triangles");
  }
  FacePoint out;
  out.face = mesh.face_of[triangle];
  const std::array<Vec2, 3>& uv = mesh.corner_uv[triangle];
  const Tri& t = mesh.mesh.triangles[triangle];
  const Vec3 x = barycentric[0] * mesh.mesh.positions[t[0]] +
                 barycentric[1] * mesh.mesh.positions[t[1]] +
                 barycentric[2] * mesh.mesh.positions[t[2]];
  const Vec2 guess = barycentric[0] * uv[0] + barycentric[1] * uv[1] + barycentric[2] * uv[2];
  const TopoDS_Face& face = TopoDS::Face(part.impl().faces(static_cast<int>(out.face) + 1));
  const Handle(Geom_Surface) surface = BRep_Tool::Surface(face);
  ShapeAnalysis_Surface analysis(surface);
  const gp_Pnt2d refined = analysis.NextValueOfUV(
      gp_Pnt2d(guess.x(), guess.y()), gp_Pnt(x.x(), x.y(), x.z()), 1e-9 * part.bounds().diagonal());
  out.uv = Vec2(refined.X(), refined.Y());
  const gp_Pnt q = surface->Value(refined.X(), refined.Y());
  out.point = Vec3(q.X(), q.Y(), q.Z());
  return out;
}

}  // namespace shotpaint
