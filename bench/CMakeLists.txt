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

# Finite-element links (coupled, CHOLMOD) against lumped_fd (banded): cost per DOF and accuracy per cost.
add_executable(fe_accuracy_cost fe_accuracy_cost.cpp)
target_link_libraries(fe_accuracy_cost PRIVATE flexlink)
target_compile_definitions(fe_accuracy_cost PRIVATE FLEXLINK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
