# The bundled sample parts.
include(GoogleTest)
add_executable(samples_tests handle_part_test.cpp toothbrush_test.cpp)
target_include_directories(samples_tests PRIVATE ${CMAKE_SOURCE_DIR}/tests)
target_link_libraries(samples_tests PRIVATE shotpaint_samples shotpaint_io GTest::gtest_main)
target_compile_definitions(samples_tests PRIVATE SHOTPAINT_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}")
gtest_discover_tests(samples_tests DISCOVERY_TIMEOUT 60)
