cmake_minimum_required(VERSION 3.25)
project(shotpaint VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(SHOTPAINT_WERROR "Treat warnings as errors" OFF)
option(SHOTPAINT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SHOTPAINT_BUILD_TESTS "Build the tests" ON)
option(SHOTPAINT_BUILD_BENCH "Build the benchmarks" ON)
option(SHOTPAINT_BUILD_EXPORT "Build export/ (split, CAD, mesh split, formats, render) and the samples" ON)
option(SHOTPAINT_BUILD_CLI "Build the shotpaint command line (needs SHOTPAINT_BUILD_EXPORT)" ON)
option(SHOTPAINT_BUILD_PLUGIN "Build the Python module for FreeCAD" ON)
# The Python module is a shared object that links the static libraries.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# FreeCAD 0.20.2 embeds Debian's Python; the module must be built for that one
# (the first python3 on PATH may be another).
set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module is built for")

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

add_compile_options(-Wall -Wextra -Wshadow)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC 12 warns falsely about std::string concatenation at -O3 (GCC bug 105329).
  add_compile_options(-Wno-restrict)
endif()
if(SHOTPAINT_WERROR)
  add_compile_options(-Werror)
endif()
if(SHOTPAINT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMesh REQUIRED)
find_package(nlohmann_json REQUIRED)
# Debian's libzip CMake package insists on its command-line tools; pkg-config does not.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)
find_package(pugixml REQUIRED)

# The libraries are built whether or not the command line is; the sanitizer
# build (scripts/build.sh sanitize) leaves out export/ and what needs it.
# docs/architecture.md draws what depends on what.
add_subdirectory(geometry)
add_subdirectory(haptics)
if(SHOTPAINT_BUILD_EXPORT)
  add_subdirectory(export)
  add_subdirectory(cli)
endif()
if(SHOTPAINT_BUILD_PLUGIN AND SHOTPAINT_BUILD_EXPORT AND NOT SHOTPAINT_SANITIZE)
  add_subdirectory(plugin)
endif()
if(SHOTPAINT_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(SHOTPAINT_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
