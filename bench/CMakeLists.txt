find_package(benchmark REQUIRED)
add_executable(bench_scaling bench_scaling.cpp)
target_link_libraries(bench_scaling PRIVATE flexlink benchmark::benchmark)
target_compile_definitions(bench_scaling PRIVATE FLEXLINK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
