# Benchmarks: work-precision of every integrator against SUNDIALS CVODE on the seed scene.
find_package(SUNDIALS REQUIRED CONFIG)
add_executable(work_precision work_precision.cpp)
target_link_libraries(work_precision PRIVATE flexlink SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared
  SUNDIALS::sunmatrixdense_shared SUNDIALS::sunmatrixband_shared SUNDIALS::sunlinsoldense_shared
  SUNDIALS::sunlinsolband_shared)
target_compile_definitions(work_precision PRIVATE FLEXLINK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(stress_study stress_study.cpp)
target_link_libraries(stress_study PRIVATE flexlink)
target_compile_definitions(stress_study PRIVATE FLEXLINK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
