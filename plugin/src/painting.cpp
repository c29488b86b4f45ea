// A painting on a mesh (PaintedMesh): strokes, undo and redo, the leaf mesh
// as arrays, corner filtering, and the painting as one text per base
// triangle (PrusaSlicer's mmu_segmentation encoding), which is how a
// document stores it and rebuilds it exactly.
#include <pybind11/stl.h>

#include <memory>

#include "arrays.h"
#include "bindings.h"
#include "shotpaint/geometry/boundary/corner_filter.h"
#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/io/mmu_segmentation.h"
#include "shotpaint/geometry/paint/leaf_mesh.h"
#include "shotpaint/geometry/paint/painted_mesh.h"

namespace py = pybind11;

namespace shotpaint::python {
namespace {

py::dict result_dict(const SampleResult& r) {
  py::dict d;
  d["contact"] = r.contact;
  d["leaves_added"] = r.leaves_added;
  d["leaves_changed"] = r.leaves_changed;
  d["merges"] = r.merges;
  return d;
}

StrokeSample sample_at(const Vec3& p, double radius, int material) {
  if (material < 0 || material >= kMaterialCount) {
    throw InvalidInputError("material " + std::to_string(material) + " is outside 0.." +
                            std::to_string(kMaterialCount - 1));
  }
  StrokeSample s;
  s.position = p;
  s.radius = radius;
  s.material = static_cast<Material>(material);
  return s;
}

std::unique_ptr<PaintedMesh> painting_of(const PointArray& points, const IndexArray& triangles) {
  TriangleMesh base;
  base.positions = points_from(points, "points");
  base.triangles = triangles_from(triangles, base.positions.size());
  return std::make_unique<PaintedMesh>(std::move(base));
}

// One stroke through `points` with one radius per point (or one for all).
SampleResult paint_stroke(PaintedMesh& mesh, const PointArray& points, const PointArray& radii,
                          int material) {
  const std::vector<Vec3> at = points_from(points, "points");
  if (radii.ndim() > 1 || (radii.size() != 1 && std::size_t(radii.size()) != at.size())) {
    throw InvalidInputError("radius: give one radius or one per point (" +
                            std::to_string(at.size()) + "), got " + std::to_string(radii.size()));
  }
  Stroke stroke;
  for (std::size_t i = 0; i < at.size(); ++i) {
    const double r = radii.data()[radii.size() == 1 ? 0 : i];
    stroke.samples.push_back(sample_at(at[i], r, material));
    stroke.samples.back().t = double(i);
  }
  py::gil_scoped_release unlocked;
  return mesh.paint_stroke(stroke);
}

py::dict leaves_of(const PaintedMesh& mesh) {
  LeafMesh leaves;
  {
    py::gil_scoped_release unlocked;
    leaves = extract_leaf_mesh(mesh.forest());
  }
  py::dict d;
  d["points"] = to_array(leaves.mesh.positions);
  d["triangles"] = to_array(leaves.mesh.triangles);
  d["materials"] = to_array(leaves.materials);
  d["base_of"] = to_array(leaves.base_of);
  return d;
}

std::vector<std::string> encode_painting(PaintedMesh& mesh) {
  mesh.settle();
  const SubdivisionForest& forest = mesh.forest();
  std::vector<std::string> out(forest.base_triangle_count());
  for (std::size_t t = 0; t < out.size(); ++t) {
    out[t] = mmu_segmentation_of(forest, static_cast<NodeId>(t));
  }
  return out;
}

std::size_t decode_painting(PaintedMesh& mesh, const std::vector<std::string>& texts) {
  const std::size_t n = mesh.forest().base_triangle_count();
  if (texts.size() != n) {
    throw InvalidInputError("painting: " + std::to_string(texts.size()) +
                            " triangle codes for a mesh of " + std::to_string(n) + " triangles");
  }
  std::vector<PaintTree> trees(n);
  for (std::size_t t = 0; t < n; ++t) {
    if (!texts[t].empty()) trees[t] = decode_paint_tree(texts[t], t);
  }
  py::gil_scoped_release unlocked;
  return apply_paint_trees(mesh.forest_for_loading(), trees);
}

// The leaves of the given base triangles as separate triangles (corners
// not shared), for a display that rewrites only those.
py::dict leaf_triangles(const PaintedMesh& mesh, const IndexArray& roots) {
  const SubdivisionForest& forest = mesh.forest();
  if (roots.ndim() != 1) throw InvalidInputError("roots must be a 1-d array of triangle indices");
  const std::size_t n = forest.base_triangle_count();
  std::vector<NodeId> ids(static_cast<std::size_t>(roots.size()));
  for (std::size_t i = 0; i < ids.size(); ++i) {
    const std::int64_t r = roots.data()[i];
    if (r < 0 || static_cast<std::uint64_t>(r) >= n) {
      throw InvalidInputError("roots: entry " + std::to_string(i) + " is " + std::to_string(r) +
                              " but the mesh has " + std::to_string(n) + " triangles");
    }
    ids[i] = static_cast<NodeId>(r);
  }
  std::vector<Vec3> corners;
  std::vector<Material> materials;
  std::vector<std::uint32_t> base_of;
  for (NodeId root : ids) {
    forest.for_each_leaf(root, [&](NodeId leaf) {
      const ForestNode& node = forest.node(leaf);
      for (VertexId v : node.v) corners.push_back(forest.position(v));
      materials.push_back(node.material);
      base_of.push_back(root);
    });
  }
  py::array_t<double> c = to_array(corners);
  c.resize({static_cast<py::ssize_t>(materials.size()), py::ssize_t(3), py::ssize_t(3)});
  py::dict d;
  d["corners"] = c;
  d["materials"] = to_array(materials);
  d["base_of"] = to_array(base_of);
  return d;
}

py::dict filter_corners(PaintedMesh& mesh, double threshold_degrees) {
  CornerFilterOptions o;
  o.threshold_degrees = threshold_degrees;
  CornerFilterResult r;
  bool changed = false;
  {
    py::gil_scoped_release unlocked;
    mesh.settle();
    changed =
        mesh.edit_as_step([&](SubdivisionForest& forest) { r = filter_sharp_corners(forest, o); });
  }
  py::dict d;
  d["changed"] = changed;
  d["reverted"] = r.reverted;
  d["filled"] = r.filled;
  d["passes"] = r.passes;
  return d;
}

}  // namespace

void bind_painting(py::module_& m) {
  py::class_<PaintedMesh>(m, "PaintedMesh")
      .def(py::init(&painting_of), py::arg("points"), py::arg("triangles"))
      .def_property_readonly("base_points",
                             [](const PaintedMesh& p) { return to_array(p.base().positions); })
      .def_property_readonly("base_triangles",
                             [](const PaintedMesh& p) { return to_array(p.base().triangles); })
      .def_property_readonly("diagonal", &PaintedMesh::diagonal)
      .def_property_readonly("leaf_count",
                             [](const PaintedMesh& p) { return p.forest().leaf_count(); })
      .def_property_readonly("undo_count",
                             [](const PaintedMesh& p) { return p.history().undo_count(); })
      .def_property_readonly("redo_count",
                             [](const PaintedMesh& p) { return p.history().redo_count(); })
      .def_property_readonly("steps_made",
                             [](const PaintedMesh& p) { return p.history().committed_count(); })
      .def_property_readonly("stroke_open", &PaintedMesh::stroke_open)
      .def_property_readonly("memory_bytes", &PaintedMesh::memory_bytes)
      .def(
          "paint_stroke",
          [](PaintedMesh& p, const PointArray& points, const PointArray& radii, int material) {
            return result_dict(paint_stroke(p, points, radii, material));
          },
          py::arg("points"), py::arg("radii"), py::arg("material"))
      .def("begin_stroke", &PaintedMesh::begin_stroke)
      .def(
          "add_sample",
          [](PaintedMesh& p, double x, double y, double z, double radius, int material) {
            const StrokeSample s = sample_at(Vec3(x, y, z), radius, material);
            py::gil_scoped_release unlocked;
            return p.add_sample(s);
          },
          py::arg("x"), py::arg("y"), py::arg("z"), py::arg("radius"), py::arg("material"))
      .def("end_stroke",
           [](PaintedMesh& p) {
             py::gil_scoped_release unlocked;
             return p.end_stroke();
           })
      .def("settle",
           [](PaintedMesh& p) {
             py::gil_scoped_release unlocked;
             return p.settle();
           })
      .def("undo",
           [](PaintedMesh& p) {
             py::gil_scoped_release unlocked;
             return p.undo();
           })
      .def("redo",
           [](PaintedMesh& p) {
             py::gil_scoped_release unlocked;
             return p.redo();
           })
      .def("leaves", &leaves_of)
      .def("material_areas",
           [](const PaintedMesh& p) {
             const auto areas = p.material_areas();
             return to_array(std::vector<double>(areas.begin(), areas.end()));
           })
      .def("track_changes", &PaintedMesh::track_changes, py::arg("on"))
      .def("take_changed_roots", [](PaintedMesh& p) { return to_array(p.take_changed_roots()); })
      .def("leaf_triangles", &leaf_triangles, py::arg("roots"))
      .def("encode_painting", &encode_painting)
      .def("decode_painting", &decode_painting, py::arg("codes"))
      .def("filter_corners", &filter_corners, py::arg("threshold_degrees"));
  py::class_<SampleResult>(m, "SampleResult")
      .def_readonly("contact", &SampleResult::contact)
      .def_readonly("leaves_added", &SampleResult::leaves_added)
      .def_readonly("leaves_changed", &SampleResult::leaves_changed)
      .def_readonly("merges", &SampleResult::merges);
}

}  // namespace shotpaint::python
