# The split's contract, whichever route splits: options (mode, thickness,
# direction, progress) with their checks, and what a split reports.
add_library(shotpaint_split src/split_options.cpp)
target_include_directories(shotpaint_split PUBLIC include)
target_link_libraries(shotpaint_split PUBLIC shotpaint_geometry)
