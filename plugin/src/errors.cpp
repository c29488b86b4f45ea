// Each kernel exception arrives in Python as its own class with the kernel's
// message. Every class derives from shotpaint's Error and also from the
// built-in one a Python user would catch: ValueError for bad input and
// malformed files, OSError for files that cannot be read or written.
#include "shotpaint/geometry/errors.h"

#include <Python.h>
#include <pybind11/pybind11.h>

#include "bindings.h"

namespace py = pybind11;

namespace shotpaint::python {
namespace {

// A new exception class `_shotpaint.<name>` with the given bases, owned by the module.
PyObject* new_class(py::module_& m, const char* name, py::tuple bases) {
  const std::string qualified = std::string("_shotpaint.") + name;
  PyObject* type = PyErr_NewException(qualified.c_str(), bases.ptr(), nullptr);
  if (type == nullptr) throw py::error_already_set();
  m.add_object(name, py::handle(type));  // the module keeps a reference
  return type;
}

PyObject* error_class = nullptr;
PyObject* invalid_class = nullptr;
PyObject* io_class = nullptr;
PyObject* parse_class = nullptr;
PyObject* topology_class = nullptr;

}  // namespace

void bind_errors(py::module_& m) {
  error_class = new_class(m, "Error", py::make_tuple(py::handle(PyExc_Exception)));
  const py::handle base(error_class);
  invalid_class =
      new_class(m, "InvalidInputError", py::make_tuple(base, py::handle(PyExc_ValueError)));
  io_class = new_class(m, "IoError", py::make_tuple(base, py::handle(PyExc_OSError)));
  parse_class = new_class(m, "ParseError", py::make_tuple(base, py::handle(PyExc_ValueError)));
  topology_class =
      new_class(m, "TopologyError", py::make_tuple(base, py::handle(PyExc_ValueError)));
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ParseError& e) {
      PyErr_SetString(parse_class, e.what());
    } catch (const InvalidInputError& e) {
      PyErr_SetString(invalid_class, e.what());
    } catch (const IoError& e) {
      PyErr_SetString(io_class, e.what());
    } catch (const TopologyError& e) {
      PyErr_SetString(topology_class, e.what());
    } catch (const Error& e) {
      PyErr_SetString(error_class, e.what());
    }
  });
}

}  // namespace shotpaint::python
