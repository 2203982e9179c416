find_package(GTest REQUIRED)
include(GoogleTest)
# One executable for the whole suite: test_<module>_<what>.cpp files are picked up by name.
file(GLOB FLEXLINK_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(flexlink_tests ${FLEXLINK_TEST_SOURCES} ${PROJECT_SOURCE_DIR}/app/SpeedRange.cpp)
target_link_libraries(flexlink_tests PRIVATE flexlink GTest::gtest_main)
target_compile_definitions(flexlink_tests PRIVATE FLEXLINK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(FLEXLINK_CHECKED_FLAGS)
  # The tests' own code: AddressSanitizer only (the top-level CMakeLists.txt says why).
  target_compile_options(flexlink_tests PRIVATE -fsanitize=address -fno-omit-frame-pointer)
endif()
gtest_discover_tests(flexlink_tests DISCOVERY_TIMEOUT 60)

# The independent NumPy implementation of the seed's equations against deflection.csv.
add_test(NAME crosscheck.seed_moment_form
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/crosscheck/run_crosscheck.sh $<TARGET_FILE:flexlink_cli>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/crosscheck)
# Every scene in bad_inputs/ must fail with one clear line naming where the problem is.
add_test(NAME cli.bad_inputs COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bad_inputs/check.sh $<TARGET_FILE:flexlink_cli>)
# SIGINT mid-run: exit 130, one line, no output file kept.
add_test(NAME cli.interrupt COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_interrupt.sh
         $<TARGET_FILE:flexlink_cli> ${PROJECT_SOURCE_DIR}/input/vesal_fourbar.yaml)
# SIGINT/SIGTERM inside the eigen-phases (modes over 100 000 angles): 130/143 within a second; a
# driven joint with ground listed second validates.
add_test(NAME cli.eigen_interrupt COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_eigen_interrupt.sh
         $<TARGET_FILE:flexlink_cli> ${PROJECT_SOURCE_DIR})
# report.html rendered by headless Chromium (Debian `chromium`; scripts/test.sh installs it).
# Screenshots land in <build>/tests/report/.
find_program(FLEXLINK_CHROMIUM chromium)
if(FLEXLINK_CHROMIUM)
  add_test(NAME report.browser COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/report/check_report.sh
           $<TARGET_FILE:flexlink_cli> ${PROJECT_SOURCE_DIR}/input/vesal_fourbar.yaml
           ${CMAKE_CURRENT_BINARY_DIR}/report ${FLEXLINK_CHROMIUM})
  set_tests_properties(report.browser PROPERTIES TIMEOUT 300 LABELS browser)
else()
  message(STATUS "chromium not found: the report.browser test is not built (scripts/test.sh installs it)")
endif()
# cmake --install into a staging prefix, then a separate project builds with find_package(flexlink).
add_test(NAME package.consumer COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/check_consumer.sh
         ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/consumer)
set_tests_properties(package.consumer PROPERTIES TIMEOUT 300 LABELS package)
# info describes a linkage that cannot start or cannot make its motion; a 20 000-point link is
# quick; Ctrl-C in info, validate and run before the time stepping: exit 130.
# The instrumented (sanitizer) build runs the CLI 10 to 20 times slower: there its two longest
# checks take a tenth of the size (the same code paths; 160 and 210 s otherwise), the release
# build the full one.
if(FLEXLINK_INSTRUMENTED)
  set(_info_points 2000)
  set(_progress_steps 150000)
else()
  set(_info_points 20000)
  set(_progress_steps 1500000)
endif()
add_test(NAME cli.info COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_info.sh
         $<TARGET_FILE:flexlink_cli> ${PROJECT_SOURCE_DIR}/input/vesal_fourbar.yaml
         ${CMAKE_CURRENT_SOURCE_DIR}/bad_inputs ${_info_points})
set_tests_properties(cli.info PROPERTIES TIMEOUT 300)
# Progress line on a terminal only (script(1) provides the pseudo-terminal).
add_test(NAME cli.progress COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_progress.sh
         $<TARGET_FILE:flexlink_cli> ${PROJECT_SOURCE_DIR}/input/vesal_fourbar.yaml ${_progress_steps})
# The output directory: one run's complete set (summary.json listing it) or the previous one; a busy
# directory refused; failed writes and a vanished directory exit 3 naming the file and the reason.
add_test(NAME cli.output_integrity COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_output_integrity.sh
         $<TARGET_FILE:flexlink_cli> ${PROJECT_SOURCE_DIR}/input/vesal_fourbar.yaml)
set_tests_properties(cli.output_integrity PROPERTIES TIMEOUT 300)
# The constant-speed analyses on a new user's inputs: decimal whole numbers on the command line, no
# peak (null, empty) where there is no cycle, sweep.csv's residual, SIGTERM in a linkage's
# continuation within a second.
add_test(NAME cli.cycle_inputs COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_cycle_inputs.sh
         $<TARGET_FILE:flexlink_cli> ${PROJECT_SOURCE_DIR}/input)
set_tests_properties(cli.cycle_inputs PROPERTIES TIMEOUT 300)
# Unit slips named (every implausible length, a section deep against its link, a stress past any
# material), and none on the shipped scenes.
add_test(NAME cli.unit_warnings COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_unit_warnings.sh
         $<TARGET_FILE:flexlink_cli> ${PROJECT_SOURCE_DIR}/input)
set_tests_properties(cli.unit_warnings PROPERTIES TIMEOUT 300)
# A linkage assembled from its link lengths: the drawing check's warning, `assemble` whose output
# pasted back gives the same pose, `info` on a linkage that cannot assemble.
add_test(NAME cli.assembly COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_assembly.sh
         $<TARGET_FILE:flexlink_cli> ${PROJECT_SOURCE_DIR}/input ${CMAKE_CURRENT_SOURCE_DIR}/bad_inputs)
set_tests_properties(cli.assembly PROPERTIES TIMEOUT 300)
