# What the painting becomes, beyond the kernel: the split into bodies and the
# files and pictures made of it. One library per folder:
#   split/       the split's options and report, shared by both routes (plain)
#   formats/     bodies as 3MF and STL, boundary curves as JSON and OBJ (plain)
#   cad/         CAD parts through OpenCASCADE: read, tessellate, split, STEP/IGES
#   mesh_split/  the same split for scanned meshes, with CGAL
#   render/      pictures through POV-Ray (plain)
# OCCT lives only in cad/, CGAL only in mesh_split/; never both in one
# translation unit.
add_subdirectory(split)
add_subdirectory(formats)
add_subdirectory(cad)
add_subdirectory(mesh_split)
add_subdirectory(render)
