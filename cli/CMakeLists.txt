# The `shotpaint` command line: one file per subcommand over the libraries,
# with the demo (the main job) and its pictures. The sample parts are a
# library of their own, built with or without the command line: tests and
# benchmarks use them too.
add_subdirectory(samples)
if(NOT SHOTPAINT_BUILD_CLI)
  return()
endif()
find_package(CLI11 REQUIRED)
add_executable(shotpaint
  main.cpp
  cli_support.cpp
  demo_command.cpp
  info_command.cpp
  paint_command.cpp
  boundary_command.cpp
  trim_command.cpp
  split_command.cpp
  split_output.cpp
  toothbrush_demo.cpp
  demo_pictures.cpp
  haptics_command.cpp
)
target_link_libraries(shotpaint PRIVATE shotpaint_geometry shotpaint_io shotpaint_formats
  shotpaint_cad shotpaint_mesh_split shotpaint_render shotpaint_samples shotpaint_haptics
  CLI11::CLI11 nlohmann_json::nlohmann_json)
install(TARGETS shotpaint RUNTIME DESTINATION bin)
