// Meshes and point lists between numpy arrays and the kernel, copied in one
// pass each way (no per-element Python calls).
#pragma once

#include <pybind11/numpy.h>

#include <cstdint>
#include <string>
#include <vector>

#include "shotpaint/geometry/triangle_mesh.h"

namespace shotpaint::python {

using PointArray = pybind11::array_t<double, pybind11::array::c_style | pybind11::array::forcecast>;
using IndexArray =
    pybind11::array_t<std::int64_t, pybind11::array::c_style | pybind11::array::forcecast>;

// (n, 3) finite coordinates; throws InvalidInputError naming `what` and the
// first bad row otherwise.
std::vector<Vec3> points_from(const PointArray& points, const std::string& what);
// (m, 3) vertex indices into `vertex_count` vertices; throws InvalidInputError
// naming the first bad row.
std::vector<Tri> triangles_from(const IndexArray& triangles, std::size_t vertex_count);

pybind11::array_t<double> to_array(const std::vector<Vec3>& points);
pybind11::array_t<std::uint32_t> to_array(const std::vector<Tri>& triangles);
template <class T>
pybind11::array_t<T> to_array(const std::vector<T>& values) {
  pybind11::array_t<T> out(static_cast<pybind11::ssize_t>(values.size()));
  std::copy(values.begin(), values.end(), out.mutable_data());
  return out;
}

}  // namespace shotpaint::python
