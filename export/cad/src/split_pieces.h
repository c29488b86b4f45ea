// Inside the B-rep translation units only: what the skin and the cut
// modes share -- the bodies a split makes, the materials of faces, the
// pieces of a general fuse.
#pragma once

#include <Message_ProgressIndicator.hxx>
#include <Message_ProgressRange.hxx>
#include <TopTools_ListOfShape.hxx>
#include <TopoDS_Compound.hxx>
#include <chrono>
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

// How long one OCCT Boolean or offset may run before it is broken off: on
// some paintings the general fuse never finished (a dab on the bottle's
// neck, skin mode: still running after 10 minutes). Broken off, it reports
// an error like any failure, and the next route is tried or the split says
// which step took too long. The longest in the tests and the sweep takes a
// few seconds; a real part of many faces may take far longer, so the limit
// is generous. OCCT looks at the clock only now and then: a fuse asked to
// stop after 30 s ran for 90. (The sweep's figures in
// docs/split_benchmarks.md were taken with a limit of 15 s.)
inline constexpr double kBooleanSeconds = 60.0;

// A progress indicator for one such operation that asks it to stop once its
// time is up: `Booleans::start()` gives the range to pass it.
class Deadline : public Message_ProgressIndicator {
 public:
  explicit Deadline(double seconds = kBooleanSeconds)
      : end_(std::chrono::steady_clock::now() +
             std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                 std::chrono::duration<double>(seconds))) {}
  Standard_Boolean UserBreak() override {
    passed_ = passed_ || std::chrono::steady_clock::now() > end_;
    return passed_;
  }
  void Show(const Message_ProgressScope&, const Standard_Boolean) override {}
  bool passed() const { return passed_; }

 private:
  std::chrono::steady_clock::time_point end_;
  bool passed_ = false;
};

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
// <what> failed" (or "took longer than ...", see Deadline).
struct FusedPiece {
  TopoDS_Shape solid;
  std::vector<std::size_t> tools;
};
std::vector<FusedPiece> fuse_pieces(const TopoDS_Shape& part,
                                    const std::vector<TopoDS_Shape>& tools, double fuzzy,
                                    const std::string& what);

// `shape` split by `tools` (edges, faces or solids; OCCT's splitter), under
// a Deadline. Throws TopologyError "split: <what> failed" (or "took too
// long and was stopped").
TopoDS_Shape split_by(const TopoDS_Shape& shape, const TopTools_ListOfShape& tools, double fuzzy,
                      const std::string& what);

TopoDS_Compound compound_of(const std::vector<TopoDS_Shape>& shapes);
std::string number(double v);  // 4 significant digits
double area_of(const TopoDS_Shape& shape);

}  // namespace shotpaint
