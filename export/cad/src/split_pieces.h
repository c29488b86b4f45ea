// Inside the B-rep translation units only: what the skin and the cut
// modes share -- the bodies a split makes, the materials of faces, the
// pieces of a general fuse.
#pragma once

#include <TopoDS_Compound.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Shape.hxx>
#include <string>
#include <vector>

#include "shotpaint/export/cad/brep_part.h"
#include "shotpaint/export/split/split_options.h"
#include "shotpaint/export/split/split_report.h"
#include "shotpaint/geometry/materials.h"
#include "shotpaint/geometry/paint/leaf_mesh.h"
#include "shotpaint/geometry/paint/triangle_bvh.h"

namespace shotpaint {

// The pieces' volumes by OCCT's quick rule are good to ~1e-3 (the checks
// integrate them properly): enough to see a piece missing.
inline constexpr double kRoughVolume = 1e-2;
// A piece of less than this share of the part's volume is empty.
inline constexpr double kEmptyShare = 1e-9;

inline void step(const SplitOptions& o, const std::string& name) { report_step(o, name); }

// The material painted on a face: an area-weighted vote of its triangles'
// centres (a light mesh of the face, mesh_lightly) over the painted leaves
// within `near` of them; kMaterialCount when none is that near (a face
// inside the part).
Material material_of_face(const TopoDS_Face& face, const LeafMesh& painted, const TriangleBvh& bvh,
                          double near);
void mesh_lightly(const TopoDS_Shape& shape, double diagonal);

// A split's bodies as it makes them.
struct Pieces {
  std::vector<TopoDS_Shape> solids;
  std::vector<BrepBodyInfo> info;
  std::vector<SkinThickness> thickness;
};
// Appends a material's solids as bodies named "<base>" or "<base> k".
void add_bodies(Pieces& out, const std::vector<TopoDS_Shape>& solids,
                const MaterialTable& materials, Material m, const std::string& base);
// The substrate's solids go first, as the report and the files list them;
// none throws TopologyError "split: no substrate is left <what>".
void put_substrate_first(Pieces& out, const TopoDS_Shape& substrate, const MaterialTable& materials,
                         const std::string& what);

// The solids of `shape` that hold some volume (kEmptyShare).
std::vector<TopoDS_Shape> solids_with_volume(const TopoDS_Shape& shape, double part_volume);

// The part's pieces after one general fuse with `tools`, each with the
// indices of the tools it lies in (a piece that is also one of a tool's
// pieces is inside that tool). Throws TopologyError "split: the Boolean that
// <what> failed".
struct FusedPiece {
  TopoDS_Shape solid;
  std::vector<std::size_t> tools;
};
std::vector<FusedPiece> fuse_pieces(const TopoDS_Shape& part,
                                    const std::vector<TopoDS_Shape>& tools, double fuzzy,
                                    const std::string& what);

TopoDS_Compound compound_of(const std::vector<TopoDS_Shape>& shapes);
std::string number(double v);  // 4 significant digits
double area_of(const TopoDS_Shape& shape);

}  // namespace shotpaint
