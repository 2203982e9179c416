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
option(FLEXLINK_BUILD_BENCH "Build the benchmarks in bench/" ON)
option(FLEXLINK_BUILD_FUZZER "Build the libFuzzer targets for the scene loader and the run path (clang only)" OFF)
option(FLEXLINK_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# The Python package (python/, docs/python.md): on by default when pybind11 and the headers of
# FLEXLINK_PYTHON_EXECUTABLE's Python are found; off in sanitizer and fuzzer builds (an
# instrumented module cannot be loaded into the uninstrumented interpreter).
set(FLEXLINK_PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python the module is built for (Debian's: numpy, pandas)")
set(_flexlink_python_default OFF)
if(NOT FLEXLINK_SANITIZE AND NOT FLEXLINK_BUILD_FUZZER)
  set(Python_EXECUTABLE ${FLEXLINK_PYTHON_EXECUTABLE})
  find_package(Python COMPONENTS Interpreter Development.Module QUIET)
  if(Python_FOUND)
    set(PYBIND11_FINDPYTHON ON)
    find_package(pybind11 CONFIG QUIET)
  endif()
  if(Python_FOUND AND pybind11_FOUND)
    set(_flexlink_python_default ON)
  endif()
endif()
option(FLEXLINK_BUILD_PYTHON "Build the Python module (needs pybind11-dev and python3-dev)" ${_flexlink_python_default})
include(GNUInstallDirs)

# Sanitizers check flexlink's own code: the library, the CLI and the fuzz targets are compiled with
# AddressSanitizer and UndefinedBehaviorSanitizer (FLEXLINK_CHECKED_FLAGS), the library also with the
# fuzzers' coverage instrumentation. The test suite's own sources get AddressSanitizer only
# (tests/CMakeLists.txt): what they call is checked in full, and UBSan's and the coverage
# instrumentation's code in 35 test sources would nearly double the sanitizer build's compile time.
set(FLEXLINK_CHECKED_FLAGS)
set(FLEXLINK_COVERAGE_FLAGS)
if(FLEXLINK_SANITIZE OR FLEXLINK_BUILD_FUZZER)
  set(FLEXLINK_INSTRUMENTED ON)  # tests/CMakeLists.txt sizes its two longest CLI checks by it
  set(FLEXLINK_CHECKED_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
else()
  set(FLEXLINK_INSTRUMENTED OFF)
endif()
if(FLEXLINK_BUILD_FUZZER)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "FLEXLINK_BUILD_FUZZER needs clang (CXX=clang++)")
  endif()
  # The library is instrumented for coverage-guided fuzzing; the fuzzer targets link libFuzzer.
  set(FLEXLINK_COVERAGE_FLAGS -fsanitize=fuzzer-no-link)
endif()

# Instruction set. The copies of the steady state's replicated pass are rows of independent
# numbers, which the compiler and Eigen process 4 at a time with AVX2 against 2 with the x86-64
# baseline's SSE2 (docs/performance.md, "Instruction set"). AUTO targets x86-64-v3 when the machine
# that builds can run it, as the set-up command builds where flexlink runs; NONE keeps the
# compiler's default, for a binary that is to run on older processors. Without fused multiply-add
# (-mno-fma): a·b + c rounded once instead of twice would change results in their last bits, and
# with it off the seed scene's outputs are the same to the bit in both builds (SeedReference.*).
# Not x86-64-v4: valgrind, which CI runs over the scenes, does not decode AVX-512. The flags are part
# of the library's interface (Eigen's object layout depends on them), so everything linking
# flexlink, installed consumers included, is compiled with them.
set(FLEXLINK_SIMD AUTO CACHE STRING "Instruction set: AUTO (x86-64-v3 where this machine runs it), x86-64-v3 or NONE")
set_property(CACHE FLEXLINK_SIMD PROPERTY STRINGS AUTO x86-64-v3 NONE)
set(_flexlink_v3_flags -march=x86-64-v3 -mno-fma)
set(FLEXLINK_ARCH_FLAGS)
if(FLEXLINK_SIMD STREQUAL "AUTO")
  include(CheckCXXSourceRuns)
  list(JOIN _flexlink_v3_flags " " CMAKE_REQUIRED_FLAGS)
  check_cxx_source_runs([[
#include <immintrin.h>
int main() {
  if (!__builtin_cpu_supports("avx2") || !__builtin_cpu_supports("bmi2")) return 1;
  volatile long long x = 3;
  const __m256i a = _mm256_set1_epi64x(x);
  const __m256i b = _mm256_add_epi64(a, a);
  return _mm256_extract_epi64(b, 3) == 6 ? 0 : 1;
}]] FLEXLINK_HOST_RUNS_X86_64_V3)
  unset(CMAKE_REQUIRED_FLAGS)
  if(FLEXLINK_HOST_RUNS_X86_64_V3)
    set(FLEXLINK_ARCH_FLAGS ${_flexlink_v3_flags})
  endif()
elseif(FLEXLINK_SIMD STREQUAL "x86-64-v3")
  set(FLEXLINK_ARCH_FLAGS ${_flexlink_v3_flags})
elseif(NOT FLEXLINK_SIMD STREQUAL "NONE")
  message(FATAL_ERROR "FLEXLINK_SIMD must be AUTO, x86-64-v3 or NONE, not '${FLEXLINK_SIMD}'")
endif()
message(STATUS "flexlink instruction set: ${FLEXLINK_SIMD} -> ${FLEXLINK_ARCH_FLAGS}")

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)

# SuiteSparse 5.x on Debian ships no CMake package: find its headers and libraries directly.
find_path(SUITESPARSE_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
foreach(lib cholmod umfpack klu btf amd colamd camd ccolamd suitesparseconfig)
  find_library(SUITESPARSE_${lib}_LIBRARY ${lib} REQUIRED)
  list(APPEND SUITESPARSE_LIBRARIES ${SUITESPARSE_${lib}_LIBRARY})
endforeach()
find_package(BLAS REQUIRED)
find_package(LAPACK REQUIRED)
# Spectra (Debian libspectra-dev, header-only, on Eigen): the Lanczos eigensolver of
# analyses/LowestModes. In the system include directory; found here for a clear message.
find_path(SPECTRA_INCLUDE_DIR Spectra/SymGEigsShiftSolver.h REQUIRED)

# Every .cpp under the library folders belongs to the library: adding an integrator, element or
# mechanism needs no edit here.
file(GLOB FLEXLINK_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/elements/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/integrators/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/mechanisms/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/model/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/analyses/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/output/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/fatigue/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/loads/*.cpp)
add_library(flexlink ${FLEXLINK_SOURCES})
add_library(flexlink::flexlink ALIAS flexlink)
if(FLEXLINK_BUILD_PYTHON)
  # The static library is linked into the Python module, a shared object. Without semantic
  # interposition the compiler still inlines and calls directly within the library.
  set_target_properties(flexlink PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_compile_options(flexlink PRIVATE -fno-semantic-interposition)
endif()
# SuiteSparse paths stay out of the installed package: flexlinkConfig.cmake finds them again.
target_include_directories(flexlink PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/flexlink>
  $<BUILD_INTERFACE:${SUITESPARSE_INCLUDE_DIR}>)
target_link_libraries(flexlink PUBLIC Eigen3::Eigen yaml-cpp fmt::fmt
  $<BUILD_INTERFACE:${SUITESPARSE_LIBRARIES}> LAPACK::LAPACK BLAS::BLAS)
target_compile_definitions(flexlink PUBLIC FLEXLINK_VERSION="${PROJECT_VERSION}")
target_compile_options(flexlink PUBLIC ${FLEXLINK_ARCH_FLAGS})
target_compile_options(flexlink PRIVATE -Wall -Wextra ${FLEXLINK_CHECKED_FLAGS} ${FLEXLINK_COVERAGE_FLAGS})

add_executable(flexlink_cli app/main.cpp app/SpeedRange.cpp)
set_target_properties(flexlink_cli PROPERTIES OUTPUT_NAME flexlink)
target_link_libraries(flexlink_cli PRIVATE flexlink CLI11::CLI11)
target_compile_options(flexlink_cli PRIVATE ${FLEXLINK_CHECKED_FLAGS})
# Process start: the CLI takes yaml-cpp, SuiteSparse, reference LAPACK/BLAS and libgfortran from
# Debian's static archives when they are installed. Placed before the shared libraries on the link
# line, they resolve every symbol, and --as-needed then drops the 13 shared objects that would
# otherwise be loaded (and relocated) by every run: 8 remain (docs/performance.md, process start).
option(FLEXLINK_STATIC_CLI "Link the CLI's dependencies from static archives where available" ON)
if(FLEXLINK_STATIC_CLI AND NOT FLEXLINK_SANITIZE AND NOT FLEXLINK_BUILD_FUZZER)
  set(_archives)
  foreach(lib yaml-cpp umfpack cholmod klu btf amd colamd camd ccolamd suitesparseconfig lapack blas)
    find_library(FLEXLINK_${lib}_ARCHIVE NAMES lib${lib}.a)
    list(APPEND _archives ${FLEXLINK_${lib}_ARCHIVE})
  endforeach()
  foreach(lib gfortran quadmath)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=lib${lib}.a OUTPUT_VARIABLE _a
                    OUTPUT_STRIP_TRAILING_WHITESPACE)
    if(NOT IS_ABSOLUTE "${_a}")
      set(_a FLEXLINK_${lib}_ARCHIVE-NOTFOUND)
    endif()
    list(APPEND _archives ${_a})
  endforeach()
  find_library(FLEXLINK_metis_LIBRARY NAMES metis libmetis.so.5)  # the runtime package has no libmetis.so
  if(NOT "${_archives}" MATCHES "NOTFOUND" AND FLEXLINK_metis_LIBRARY)
    # CHOLMOD's archive needs METIS (shared only on Debian) and OpenMP's runtime (-fopenmp links it).
    target_link_libraries(flexlink_cli PRIVATE ${_archives} ${FLEXLINK_metis_LIBRARY})
    target_link_options(flexlink_cli PRIVATE -Wl,--as-needed -fopenmp)
  else()
    message(STATUS "static archives of the CLI's dependencies not all found: it links them shared")
  endif()
endif()

if(FLEXLINK_BUILD_FUZZER)
  add_executable(fuzz_scene_loader tests/fuzz/fuzz_scene_loader.cpp)
  target_link_libraries(fuzz_scene_loader PRIVATE flexlink)
  target_compile_options(fuzz_scene_loader PRIVATE ${FLEXLINK_CHECKED_FLAGS} ${FLEXLINK_COVERAGE_FLAGS})
  target_link_options(fuzz_scene_loader PRIVATE -fsanitize=fuzzer)
  # The whole `run` path: scene, step check, integration, CSV, report, summary.
  add_executable(fuzz_run tests/fuzz/fuzz_run.cpp)
  target_link_libraries(fuzz_run PRIVATE flexlink)
  target_compile_options(fuzz_run PRIVATE ${FLEXLINK_CHECKED_FLAGS} ${FLEXLINK_COVERAGE_FLAGS})
  target_link_options(fuzz_run PRIVATE -fsanitize=fuzzer)
endif()

if(FLEXLINK_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(FLEXLINK_BUILD_BENCH)
  add_subdirectory(bench)
endif()

if(FLEXLINK_BUILD_PYTHON)
  if(NOT pybind11_FOUND)
    message(FATAL_ERROR "FLEXLINK_BUILD_PYTHON needs pybind11 (Debian: pybind11-dev) and the headers of "
                        "${FLEXLINK_PYTHON_EXECUTABLE} (python3-dev)")
  endif()
  add_subdirectory(python)
endif()
# Installation: library, headers (keeping their folder layout
# under include/flexlink), the CLI, and a CMake package: find_package(flexlink) gives
# flexlink::flexlink.
install(TARGETS flexlink EXPORT flexlinkTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS flexlink_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY core elements integrators mechanisms model analyses output fatigue loads
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/flexlink FILES_MATCHING PATTERN "*.hpp")
set(FLEXLINK_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/flexlink)
install(EXPORT flexlinkTargets NAMESPACE flexlink:: DESTINATION ${FLEXLINK_CMAKE_DIR})
include(CMakePackageConfigHelpers)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/flexlinkConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/flexlinkConfig.cmake @ONLY CONTENT [=[
# flexlink CMake package: find_package(flexlink) -> target flexlink::flexlink.
include(CMakeFindDependencyMacro)
find_dependency(Eigen3 3.4 NO_MODULE)
find_dependency(yaml-cpp)
find_dependency(fmt)
find_dependency(BLAS)
find_dependency(LAPACK)
include("${CMAKE_CURRENT_LIST_DIR}/flexlinkTargets.cmake")
# SuiteSparse 5.x on Debian ships no CMake package: found here as flexlink's own build finds it.
find_path(FLEXLINK_SUITESPARSE_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
set(_flexlink_ss_libs)
foreach(_lib cholmod umfpack klu btf amd colamd camd ccolamd suitesparseconfig)
  find_library(FLEXLINK_SUITESPARSE_${_lib}_LIBRARY ${_lib})
  if(NOT FLEXLINK_SUITESPARSE_${_lib}_LIBRARY)
    set(flexlink_FOUND FALSE)
    set(flexlink_NOT_FOUND_MESSAGE "SuiteSparse library ${_lib} not found (Debian: libsuitesparse-dev)")
    return()
  endif()
  list(APPEND _flexlink_ss_libs ${FLEXLINK_SUITESPARSE_${_lib}_LIBRARY})
endforeach()
if(NOT FLEXLINK_SUITESPARSE_INCLUDE_DIR)
  set(flexlink_FOUND FALSE)
  set(flexlink_NOT_FOUND_MESSAGE "SuiteSparse headers not found (Debian: libsuitesparse-dev)")
  return()
endif()
set_property(TARGET flexlink::flexlink APPEND PROPERTY INTERFACE_INCLUDE_DIRECTORIES ${FLEXLINK_SUITESPARSE_INCLUDE_DIR})
set_property(TARGET flexlink::flexlink APPEND PROPERTY INTERFACE_LINK_LIBRARIES ${_flexlink_ss_libs})
unset(_flexlink_ss_libs)
]=])
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/flexlinkConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/flexlinkConfigVersion.cmake
  DESTINATION ${FLEXLINK_CMAKE_DIR})
