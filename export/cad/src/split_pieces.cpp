#include "split_pieces.h"

#include <BRepAlgoAPI_BuilderAlgo.hxx>
#include <BRepAlgoAPI_Splitter.hxx>
#include <BRepGProp.hxx>
#include <BRepMesh_IncrementalMesh.hxx>
#include <BRep_Builder.hxx>
#include <BRep_Tool.hxx>
#include <GProp_GProps.hxx>
#include <Poly_Triangulation.hxx>
#include <TopTools_ListOfShape.hxx>
#include <TopTools_MapOfShape.hxx>
#include <cmath>
#include <cstdio>
#include <map>

#include "body_checks.h"
#include "shotpaint/geometry/errors.h"

namespace shotpaint {
namespace {

BrepBodyInfo info_for(const MaterialTable& materials, Material m, const std::string& name) {
  const MaterialInfo& mat = materials.at(m);
  return {name, Rgb{mat.rgb[0] / 255.0, mat.rgb[1] / 255.0, mat.rgb[2] / 255.0}, mat};
}

std::string numbered(const std::string& base, std::size_t k, std::size_t count) {
  return count > 1 ? base + " " + std::to_string(k + 1) : base;
}

}  // namespace

// The material painted on a face: an area-weighted vote of its triangles'
// centres (a light mesh of the face) over the painted leaves.
Material material_of_face(const TopoDS_Face& face, const LeafMesh& painted, const TriangleBvh& bvh,
                          double near) {
  TopLoc_Location location;
  const Handle(Poly_Triangulation) tri = BRep_Tool::Triangulation(face, location);
  std::map<Material, double> votes;
  if (tri.IsNull()) return 0;
  const gp_Trsf to_world = location.Transformation();
  for (int t = 1; t <= tri->NbTriangles(); ++t) {
    int n[3];
    tri->Triangle(t).Get(n[0], n[1], n[2]);
    const gp_Pnt a = tri->Node(n[0]).Transformed(to_world),
                 b = tri->Node(n[1]).Transformed(to_world),
                 c = tri->Node(n[2]).Transformed(to_world);
    const Vec3 centre((a.X() + b.X() + c.X()) / 3, (a.Y() + b.Y() + c.Y()) / 3,
                      (a.Z() + b.Z() + c.Z()) / 3);
    const SurfaceHit hit = bvh.closest_point(centre);
    if (!hit.found() || hit.distance > near) continue;  // not on the part's surface
    const double area = 0.5 * gp_Vec(a, b).Crossed(gp_Vec(a, c)).Magnitude();
    votes[painted.materials[hit.triangle]] += area;
  }
  Material best = 0;
  double most = -1.0;
  for (const auto& [m, v] : votes) {
    if (v > most) most = v, best = m;
  }
  return most > 0.0 ? best : kMaterialCount;  // kMaterialCount: not on the surface
}

void mesh_lightly(const TopoDS_Shape& shape, double diagonal) {
  BRepMesh_IncrementalMesh(shape, 2e-3 * diagonal, false, 0.5, false);
}


// Appends a material's solids as bodies named "<base>" or "<base> k".
void add_bodies(Pieces& out, const std::vector<TopoDS_Shape>& solids,
                const MaterialTable& materials, Material m, const std::string& base) {
  for (std::size_t k = 0; k < solids.size(); ++k) {
    out.solids.push_back(solids[k]);
    out.info.push_back(info_for(materials, m, numbered(base, k, solids.size())));
  }
}

// The substrate's solids go first, as the report and the files list them.
void put_substrate_first(Pieces& out, const TopoDS_Shape& substrate, const MaterialTable& materials,
                         const std::string& what) {
  const std::vector<TopoDS_Shape> rest = solids_of(substrate);
  if (rest.empty()) throw TopologyError("split: no substrate is left " + what);
  Pieces first;
  add_bodies(first, rest, materials, 0, "substrate");
  out.solids.insert(out.solids.begin(), first.solids.begin(), first.solids.end());
  out.info.insert(out.info.begin(), first.info.begin(), first.info.end());
}



// The solids of `shape` that hold some volume.
std::vector<TopoDS_Shape> solids_with_volume(const TopoDS_Shape& shape, double part_volume) {
  std::vector<TopoDS_Shape> out;
  for (const TopoDS_Shape& s : solids_of(shape)) {
    if (std::abs(volume_of(s)) > kEmptyShare * part_volume) out.push_back(s);
  }
  return out;
}

// The part's pieces after one general fuse with `tools` (a Common and a
// Cut per tool took several times as long), each with the indices of the
// tools it lies in: a piece that is also one of a tool's pieces is inside
// that tool.
std::vector<FusedPiece> fuse_pieces(const TopoDS_Shape& part,
                                    const std::vector<TopoDS_Shape>& tools, double fuzzy,
                                    const std::string& what) {
  BRepAlgoAPI_BuilderAlgo fuse;
  TopTools_ListOfShape arguments;
  arguments.Append(part);
  for (const TopoDS_Shape& t : tools) arguments.Append(t);
  fuse.SetArguments(arguments);
  fuse.SetRunParallel(false);
  if (fuzzy > 0.0) fuse.SetFuzzyValue(fuzzy);
  Handle(Deadline) deadline = new Deadline();
  fuse.Build(deadline->Start());
  if (deadline->passed()) {
    throw TopologyError("split: the Boolean that " + what + " took longer than " +
                        number(kBooleanSeconds) + " s and was stopped");
  }
  if (fuse.HasErrors()) throw TopologyError("split: the Boolean that " + what + " failed");
  const auto images = [&](const TopoDS_Shape& argument) {
    std::vector<TopoDS_Shape> out;
    const TopTools_ListOfShape& modified = fuse.Modified(argument);
    if (modified.IsEmpty()) {
      if (!fuse.IsDeleted(argument)) out = solids_of(argument);
      return out;
    }
    // The history can list a solid more than once (on its own and inside a
    // compound): each counts once, or a skin would be two bodies.
    TopTools_MapOfShape seen;
    for (const TopoDS_Shape& piece : modified) {
      for (const TopoDS_Shape& solid : solids_of(piece)) {
        if (seen.Add(solid)) out.push_back(solid);
      }
    }
    return out;
  };
  std::vector<std::vector<TopoDS_Shape>> tool_pieces;
  for (const TopoDS_Shape& t : tools) tool_pieces.push_back(images(t));
  // Coincident faces can leave a solid that bounds nothing: it is no body.
  const double nothing = kEmptyShare * volume_of(part);
  std::vector<FusedPiece> out;
  for (const TopoDS_Shape& piece : images(part)) {
    if (std::abs(volume_of(piece)) <= nothing) continue;
    FusedPiece f{piece, {}};
    for (std::size_t k = 0; k < tools.size(); ++k) {
      for (const TopoDS_Shape& t : tool_pieces[k]) {
        if (t.IsSame(piece)) f.tools.push_back(k);
      }
    }
    out.push_back(std::move(f));
  }
  return out;
}

TopoDS_Shape split_by(const TopoDS_Shape& shape, const TopTools_ListOfShape& tools, double fuzzy,
                      const std::string& what) {
  BRepAlgoAPI_Splitter splitter;
  TopTools_ListOfShape arguments;
  arguments.Append(shape);
  splitter.SetArguments(arguments);
  splitter.SetTools(tools);
  splitter.SetRunParallel(false);
  if (fuzzy > 0.0) splitter.SetFuzzyValue(fuzzy);
  Handle(Deadline) deadline = new Deadline();
  splitter.Build(deadline->Start());
  if (splitter.HasErrors()) {
    throw TopologyError("split: " + what + " " +
                        (deadline->passed() ? "took too long and was stopped" : "failed"));
  }
  return splitter.Shape();
}

TopoDS_Compound compound_of(const std::vector<TopoDS_Shape>& shapes) {
  TopoDS_Compound c;
  BRep_Builder builder;
  builder.MakeCompound(c);
  for (const TopoDS_Shape& s : shapes) builder.Add(c, s);
  return c;
}

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", v);
  return text;
}

double area_of(const TopoDS_Shape& shape) {
  GProp_GProps props;
  BRepGProp::SurfaceProperties(shape, props);
  return props.Mass();
}

}  // namespace shotpaint
