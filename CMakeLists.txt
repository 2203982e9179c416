cmake_minimum_required(VERSION 3.25)
project(flexlink VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(FLEXLINK_BUILD_TESTS "Build the GoogleTest suite" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)

# SuiteSparse 5.x on Debian ships no CMake package: find its headers and libraries directly.
find_path(SUITESPARSE_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
foreach(lib cholmod umfpack amd colamd camd ccolamd suitesparseconfig)
  find_library(SUITESPARSE_${lib}_LIBRARY ${lib} REQUIRED)
  list(APPEND SUITESPARSE_LIBRARIES ${SUITESPARSE_${lib}_LIBRARY})
endforeach()
find_package(BLAS REQUIRED)
find_package(LAPACK REQUIRED)

# Every .cpp under the four model folders belongs to the library: adding an integrator, element or
# mechanism needs no edit here.
file(GLOB FLEXLINK_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/elements/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/integrators/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/mechanisms/*.cpp)
add_library(flexlink ${FLEXLINK_SOURCES})
add_library(flexlink::flexlink ALIAS flexlink)
target_include_directories(flexlink PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  ${SUITESPARSE_INCLUDE_DIR})
target_link_libraries(flexlink PUBLIC Eigen3::Eigen yaml-cpp fmt::fmt
  ${SUITESPARSE_LIBRARIES} LAPACK::LAPACK BLAS::BLAS)
target_compile_definitions(flexlink PUBLIC FLEXLINK_VERSION="${PROJECT_VERSION}")
target_compile_options(flexlink PRIVATE -Wall -Wextra)

add_executable(flexlink_cli app/main.cpp)
set_target_properties(flexlink_cli PROPERTIES OUTPUT_NAME flexlink)
target_link_libraries(flexlink_cli PRIVATE flexlink CLI11::CLI11)

# Benchmarks (bench/) need SUNDIALS CVODE as the peer; built by default when it is installed.
find_package(SUNDIALS CONFIG QUIET)
option(FLEXLINK_BUILD_BENCH "Build the benchmarks in bench/ (needs SUNDIALS)" ${SUNDIALS_FOUND})
if(FLEXLINK_BUILD_BENCH)
  add_subdirectory(bench)
endif()

if(FLEXLINK_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
