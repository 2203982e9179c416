find_package(benchmark REQUIRED)
add_executable(bench_scaling bench_scaling.cpp)
target_link_libraries(bench_scaling PRIVATE flexlink benchmark::benchmark)
target_compile_definitions(bench_scaling PRIVATE FLEXLINK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Work-precision of every integrator against SUNDIALS CVODE on the seed scene (when installed).
find_package(SUNDIALS CONFIG QUIET)
if(SUNDIALS_FOUND)
  add_executable(work_precision work_precision.cpp)
  target_link_libraries(work_precision PRIVATE flexlink SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared
    SUNDIALS::sunmatrixdense_shared SUNDIALS::sunmatrixband_shared SUNDIALS::sunlinsoldense_shared
    SUNDIALS::sunlinsolband_shared)
  target_compile_definitions(work_precision PRIVATE FLEXLINK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
else()
  message(STATUS "SUNDIALS not found: bench/work_precision is not built (Debian: libsundials-dev)")
endif()

add_executable(stress_study stress_study.cpp)
target_link_libraries(stress_study PRIVATE flexlink)
target_compile_definitions(stress_study PRIVATE FLEXLINK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Is every integrator's error monotone in the number of steps on the seed (300 ... 30 000 steps)?
add_executable(monotone_error monotone_error.cpp)
target_link_libraries(monotone_error PRIVATE flexlink)
target_compile_definitions(monotone_error PRIVATE FLEXLINK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# type: linkage against type: four_bar on the seed scene, and the cost per step against the number of loops.
add_executable(bench_linkage bench_linkage.cpp)
target_link_libraries(bench_linkage PRIVATE flexlink)
target_compile_definitions(bench_linkage PRIVATE FLEXLINK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Steady state (shooting) against the transient, the 100-speed sweep, and a long link (docs/analyses.md).
add_executable(bench_steady bench_steady.cpp)
target_link_libraries(bench_steady PRIVATE flexlink)

# Finite-element links (coupled, CHOLMOD) against lumped_fd (banded): cost per DOF and accuracy per cost.
add_executable(fe_accuracy_cost fe_accuracy_cost.cpp)
target_link_libraries(fe_accuracy_cost PRIVATE flexlink)
target_compile_definitions(fe_accuracy_cost PRIVATE FLEXLINK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Where a short run's time goes (scene, model, start, first step with modal_exponential's propagators, steps).
add_executable(one_time_costs one_time_costs.cpp)
target_link_libraries(one_time_costs PRIVATE flexlink)
target_compile_definitions(one_time_costs PRIVATE FLEXLINK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# flexlink fatigue against the steady state alone (docs/fatigue.md, "Cost").
add_executable(bench_fatigue bench_fatigue.cpp)
target_link_libraries(bench_fatigue PRIVATE flexlink)
target_compile_definitions(bench_fatigue PRIVATE FLEXLINK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
