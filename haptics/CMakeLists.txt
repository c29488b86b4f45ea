# Devices, force rendering and the haptic loop. Depends on the kernel only;
# libusb-1.0 reaches the Falcon and the SpaceMouse, and the OpenHaptics
# runtime is loaded with dlopen when present (never linked).
find_package(Threads REQUIRED)
pkg_check_modules(LIBUSB REQUIRED IMPORTED_TARGET libusb-1.0)

add_library(shotpaint_haptics
  src/falcon_device.cpp
  src/falcon_protocol.cpp
  src/force_shading.cpp
  src/haptic_loop.cpp
  src/libusb_transport.cpp
  src/loop_timing.cpp
  src/openhaptics_device.cpp
  src/paint_loop.cpp
  src/proxy_renderer.cpp
  src/session_file.cpp
  src/simulated_device.cpp
  src/spacemouse.cpp
  src/stylus_paths.cpp
)
target_include_directories(shotpaint_haptics PUBLIC include)
target_link_libraries(shotpaint_haptics
  PUBLIC shotpaint_geometry Threads::Threads
  PRIVATE shotpaint_io PkgConfig::LIBUSB nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
