# Boundary-curve files. The plain formats (JSON, OBJ polylines) need only the
# kernel; STEP and IGES go through OpenCASCADE in a library of their own so
# nothing else compiles or links against OCCT.
add_library(shotpaint_curve_files curve_files.cpp)
target_include_directories(shotpaint_curve_files PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(shotpaint_curve_files
  PUBLIC shotpaint_geometry
  PRIVATE nlohmann_json::nlohmann_json)

# Debian's OCCT package config defines its toolkits as imported targets without
# include directories, hence the explicit (SYSTEM: OCCT's headers are not
# warning-clean) include path. Its version file accepts only an exact version,
# so none is asked for (we build against Debian 12's 7.6.3); nor components: the
# DataExchange targets refer to the Visualization and ApplicationFramework ones.
find_package(OpenCASCADE REQUIRED)
add_library(shotpaint_occt_curves curve_step.cpp)
target_include_directories(shotpaint_occt_curves SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
target_link_libraries(shotpaint_occt_curves
  PUBLIC shotpaint_curve_files
  PRIVATE shotpaint_occt_support TKernel TKMath TKG3d TKGeomBase TKGeomAlgo TKBRep TKTopAlgo TKXSBase TKSTEPBase TKSTEP TKIGES)
