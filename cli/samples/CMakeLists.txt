# The bundled sample parts and their paintings, for the demo, the tests and
# the benchmarks (never read from ../shared): a coarse handle mesh with an
# "S" session (the paper's Fig. 8), and the toothbrush, a B-rep loft, with its
# grip session and materials (Fig. 18).
add_library(shotpaint_samples
  src/handle_part.cpp
  src/toothbrush.cpp
)
target_include_directories(shotpaint_samples PUBLIC include)
target_link_libraries(shotpaint_samples PUBLIC shotpaint_geometry shotpaint_cad)
