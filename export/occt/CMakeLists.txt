# Header-only helpers shared by the OCCT translation units of export/.
add_library(shotpaint_occt_support INTERFACE)
target_include_directories(shotpaint_occt_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
