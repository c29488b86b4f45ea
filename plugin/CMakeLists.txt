# The Python module `shotpaint` (package plugin/shotpaint around the pybind11
# extension `_shotpaint`), built against Debian's /usr/bin/python3, the
# interpreter FreeCAD 0.20.2 embeds. The build tree's python/ folder holds
# the importable package.
find_package(Python3 3.11 EXACT REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.10 CONFIG REQUIRED)

pybind11_add_module(_shotpaint MODULE NO_EXTRAS  # no LTO: lean builds on two cores
  src/module.cpp
  src/errors.cpp
  src/arrays.cpp
  src/meshes.cpp
  src/painting.cpp
  src/boundaries.cpp
  src/trim.cpp
  src/material_lists.cpp
  src/split_reports.cpp
  src/cad.cpp
  src/mesh_split.cpp
  src/haptics.cpp
)
target_link_libraries(_shotpaint PRIVATE shotpaint_geometry shotpaint_io shotpaint_split shotpaint_formats
  shotpaint_cad shotpaint_mesh_split shotpaint_haptics)
set(SHOTPAINT_PYTHON_DIR "${CMAKE_BINARY_DIR}/python" CACHE INTERNAL "")
set_target_properties(_shotpaint PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${SHOTPAINT_PYTHON_DIR}/shotpaint")

# The package's Python files next to the extension.
file(GLOB SHOTPAINT_PY_FILES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/shotpaint/*.py")
set(copied)
foreach(f IN LISTS SHOTPAINT_PY_FILES)
  get_filename_component(name "${f}" NAME)
  set(out "${SHOTPAINT_PYTHON_DIR}/shotpaint/${name}")
  add_custom_command(OUTPUT "${out}" COMMAND ${CMAKE_COMMAND} -E copy_if_different "${f}" "${out}"
                     DEPENDS "${f}" VERBATIM)
  list(APPEND copied "${out}")
endforeach()
add_custom_target(shotpaint_python ALL DEPENDS ${copied} _shotpaint)
