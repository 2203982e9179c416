find_package(GTest REQUIRED)
include(GoogleTest)
# One executable for the whole suite: test_<module>_<what>.cpp files are picked up by name.
file(GLOB FLEXLINK_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(flexlink_tests ${FLEXLINK_TEST_SOURCES})
target_link_libraries(flexlink_tests PRIVATE flexlink GTest::gtest_main)
target_compile_definitions(flexlink_tests PRIVATE FLEXLINK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(flexlink_tests DISCOVERY_TIMEOUT 60)

# The independent NumPy implementation of the seed's equations against deflection.csv.
add_test(NAME crosscheck.seed_moment_form
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/crosscheck/run_crosscheck.sh $<TARGET_FILE:flexlink_cli>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/crosscheck)
