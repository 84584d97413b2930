cmake_minimum_required(VERSION 3.20)
project(rbcshape VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
# Must precede find_package(CGAL), which warns on an empty build type.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(RBC_WARNINGS_AS_ERRORS "Treat warnings in rbcshape's own code as errors" OFF)
option(RBC_BUILD_TESTS "Build the test suite" ON)
option(RBC_OPENMP "Parallel energy evaluation on meshes of >= 10k vertices (util/parallel.h)" ON)
option(RBC_BUILD_BENCH "Build the microbenchmarks (tools/bench)" ON)
option(RBC_FUZZ "Build the libFuzzer harnesses (clang; tools/fuzz sets this up)" OFF)
option(RBC_MPI "rbcshape sweep --mpi (when MPI is found)" ON)
option(RBC_PYTHON "The Python module (import rbcshape; when pybind11 is found)" ON)

# The hot loops (geometry, the barrier law) in wide SIMD lanes (src/geometry/README.md): "auto"
# takes the widest level the machine that configures runs (avx512, then avx2), as a build for the
# machine it is made on; "off" runs on any x86-64. A binary that finds itself on a processor
# without what it was built for says so (util/simd.h).
set(RBC_SIMD auto CACHE STRING "SIMD for the hot loops: auto, avx512, avx2 or off")
set_property(CACHE RBC_SIMD PROPERTY STRINGS auto avx512 avx2 off)
if(RBC_SIMD STREQUAL "auto")
  try_run(simd_runs simd_compiles ${CMAKE_BINARY_DIR}/simd_probe ${CMAKE_SOURCE_DIR}/cmake/simd_probe.cpp
          CMAKE_FLAGS -DINCLUDE_DIRECTORIES=${CMAKE_SOURCE_DIR}/src RUN_OUTPUT_VARIABLE simd_probed)
  string(STRIP "${simd_probed}" simd_probed)
  if(simd_compiles AND simd_runs EQUAL 0 AND simd_probed MATCHES "^(avx512|avx2|off)$")
    set(RBC_SIMD_LEVEL ${simd_probed})
  else()
    set(RBC_SIMD_LEVEL off)
  endif()
elseif(RBC_SIMD MATCHES "^(avx512|avx2|off)$")
  set(RBC_SIMD_LEVEL ${RBC_SIMD})
else()
  message(FATAL_ERROR "RBC_SIMD=${RBC_SIMD}: expected auto, avx512, avx2 or off")
endif()
message(STATUS "rbcshape SIMD: ${RBC_SIMD_LEVEL} (RBC_SIMD=${RBC_SIMD})")

# The static parts also go into the shared library and the Python module.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CGAL 5.5 REQUIRED)
find_package(tomlplusplus 3 REQUIRED CONFIG)
find_package(nlohmann_json 3 REQUIRED CONFIG)
find_package(CLI11 2 REQUIRED CONFIG)

# Warnings for our targets only (never global flags).
add_library(rbc_warnings INTERFACE)
target_compile_options(rbc_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                       $<$<BOOL:${RBC_WARNINGS_AS_ERRORS}>:-Werror>)

# The code version recorded in every output: the release in version.h, the commit in a source
# regenerated at every build (at configure time too, so that it exists before the first build).
configure_file(src/util/version.h.in ${CMAKE_BINARY_DIR}/generated/util/version.h @ONLY)
set(RBC_VERSION_SOURCE ${CMAKE_BINARY_DIR}/generated/util/version.cpp)
set(RBC_DESCRIBE_ARGS -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DVERSION=${PROJECT_VERSION} -DSIMD=${RBC_SIMD_LEVEL} -DOUT=${RBC_VERSION_SOURCE} -P
                      ${CMAKE_SOURCE_DIR}/cmake/git_describe.cmake)
execute_process(COMMAND ${CMAKE_COMMAND} ${RBC_DESCRIBE_ARGS})
add_custom_target(rbc_git_describe COMMAND ${CMAKE_COMMAND} ${RBC_DESCRIBE_ARGS} BYPRODUCTS ${RBC_VERSION_SOURCE})

add_subdirectory(src)
include(cmake/install.cmake)
if(RBC_BUILD_BENCH)
  add_subdirectory(tools/bench)
endif()
if(RBC_FUZZ)
  add_subdirectory(tools/fuzz)
endif()
if(RBC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
