add_subdirectory(occt)
add_subdirectory(curves)
add_subdirectory(bodies)
add_subdirectory(brep)
add_subdirectory(mesh_split)
add_subdirectory(render)
# File output and the `shotpaint` command line. (B-rep export with OpenCASCADE
# arrives with the multi-shot molding work; it will live here in its own
# translation units.)
add_executable(shotpaint
  cli/main.cpp
  cli/cli_support.cpp
  cli/demo_command.cpp
  cli/info_command.cpp
  cli/paint_command.cpp
  cli/boundary_command.cpp
  cli/trim_command.cpp
  cli/split_command.cpp
  cli/split_steps.cpp
  cli/toothbrush_demo.cpp
  cli/demo_pictures.cpp
  cli/haptics_command.cpp
)
target_include_directories(shotpaint PRIVATE cli)
target_link_libraries(shotpaint PRIVATE shotpaint_geometry shotpaint_curve_files shotpaint_occt_curves
  shotpaint_brep shotpaint_bodies shotpaint_mesh_split shotpaint_render shotpaint_haptics
  CLI11::CLI11 nlohmann_json::nlohmann_json)
install(TARGETS shotpaint RUNTIME DESTINATION bin)
