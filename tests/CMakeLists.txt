find_package(GTest REQUIRED)
include(GoogleTest)
# One executable for the whole suite: test_<module>_<what>.cpp files are picked up by name.
file(GLOB FLEXLINK_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(flexlink_tests ${FLEXLINK_TEST_SOURCES})
target_link_libraries(flexlink_tests PRIVATE flexlink GTest::gtest_main)
target_compile_definitions(flexlink_tests PRIVATE FLEXLINK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(flexlink_tests DISCOVERY_TIMEOUT 60)

# Every scene in bad_inputs/ must fail with one clear line naming where the problem is.
add_test(NAME cli.bad_inputs COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bad_inputs/check.sh $<TARGET_FILE:flexlink_cli>)
# SIGINT mid-run: exit 130, one line, no output file kept.
add_test(NAME cli.interrupt COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_interrupt.sh
         $<TARGET_FILE:flexlink_cli> ${PROJECT_SOURCE_DIR}/input/vesal_fourbar.yaml)
