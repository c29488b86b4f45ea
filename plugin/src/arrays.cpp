#include "arrays.h"

#include <cmath>

#include "shotpaint/geometry/errors.h"

namespace py = pybind11;

namespace shotpaint::python {
namespace {

void require_rows_of_three(const py::array& a, const std::string& what) {
  if (a.ndim() != 2 || a.shape(1) != 3) {
    std::string shape = "(";
    for (py::ssize_t k = 0; k < a.ndim(); ++k)
      shape += (k ? ", " : "") + std::to_string(a.shape(k));
    throw InvalidInputError(what + " must be an array of shape (n, 3), got shape " + shape +
                            (a.ndim() == 1 ? ",)" : ")"));
  }
}

}  // namespace

std::vector<Vec3> points_from(const PointArray& points, const std::string& what) {
  require_rows_of_three(points, what);
  const auto view = points.unchecked<2>();
  std::vector<Vec3> out(static_cast<std::size_t>(points.shape(0)));
  for (py::ssize_t i = 0; i < points.shape(0); ++i) {
    out[std::size_t(i)] = Vec3(view(i, 0), view(i, 1), view(i, 2));
    if (!out[std::size_t(i)].allFinite()) {
      throw InvalidInputError(what + ": row " + std::to_string(i) + " is not finite");
    }
  }
  return out;
}

std::vector<Tri> triangles_from(const IndexArray& triangles, std::size_t vertex_count) {
  require_rows_of_three(triangles, "triangles");
  const auto view = triangles.unchecked<2>();
  std::vector<Tri> out(static_cast<std::size_t>(triangles.shape(0)));
  for (py::ssize_t i = 0; i < triangles.shape(0); ++i) {
    for (int k = 0; k < 3; ++k) {
      const std::int64_t v = view(i, k);
      if (v < 0 || static_cast<std::uint64_t>(v) >= vertex_count) {
        throw InvalidInputError("triangles: row " + std::to_string(i) + " uses vertex " +
                                std::to_string(v) + " but there are " +
                                std::to_string(vertex_count) + " points");
      }
      out[std::size_t(i)][std::size_t(k)] = static_cast<std::uint32_t>(v);
    }
  }
  return out;
}

py::array_t<double> to_array(const std::vector<Vec3>& points) {
  py::array_t<double> out({static_cast<py::ssize_t>(points.size()), py::ssize_t(3)});
  auto view = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < points.size(); ++i) {
    for (int k = 0; k < 3; ++k) view(py::ssize_t(i), k) = points[i][k];
  }
  return out;
}

py::array_t<std::uint32_t> to_array(const std::vector<Tri>& triangles) {
  py::array_t<std::uint32_t> out({static_cast<py::ssize_t>(triangles.size()), py::ssize_t(3)});
  auto view = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    for (int k = 0; k < 3; ++k) view(py::ssize_t(i), k) = triangles[i][std::size_t(k)];
  }
  return out;
}

}  // namespace shotpaint::python
