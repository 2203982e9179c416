find_package(GTest REQUIRED)
include(GoogleTest)
add_executable(flexlink_tests
  test_core_scene.cpp
)
target_link_libraries(flexlink_tests PRIVATE flexlink GTest::gtest_main)
target_compile_definitions(flexlink_tests PRIVATE FLEXLINK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(flexlink_tests DISCOVERY_TIMEOUT 60)
