# posebench: synthetic training data for pose estimation, and benchmarks of the methods trained on it.
cmake_minimum_required(VERSION 3.25)
project(posebench VERSION 0.1.0 DESCRIPTION "Synthetic pose-estimation data and benchmarks" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(POSEBENCH_BUILD_TESTS "Build the GoogleTest suites (*_test.cpp)" ON)
option(POSEBENCH_BUILD_BENCHMARKS "Build the Google Benchmark binaries (*_benchmark.cpp)" ON)
option(POSEBENCH_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
set(POSEBENCH_SANITIZERS "" CACHE STRING "Semicolon-separated sanitizers, e.g. address;undefined")

# Binaries of every preset land in build/<preset>/bin/.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(PosebenchOptions)
include(PosebenchModule)

find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED CONFIG)
find_package(OpenEXR 3 REQUIRED CONFIG)
find_package(PNG REQUIRED)
find_package(nlohmann_json 3 REQUIRED CONFIG)
find_package(yaml-cpp REQUIRED CONFIG)
find_package(CLI11 2 REQUIRED CONFIG)
if(POSEBENCH_BUILD_TESTS)
  find_package(GTest REQUIRED CONFIG)
  include(GoogleTest)
  enable_testing()
endif()
if(POSEBENCH_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED CONFIG)
endif()

include(PosebenchVersion)

# Modules, in dependency order (see docs/architecture.md). Each folder is one library; a planned
# module's folder appears with its code, and is built once it has a CMakeLists.txt.
set(POSEBENCH_MODULES)
foreach(module IN ITEMS core bodymodels render scenes forest fitting methods metrics benchmarks)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
    list(APPEND POSEBENCH_MODULES ${module})
  endif()
endforeach()
# The posebench command links every module above.
add_subdirectory(cli)
# Fuzz targets and their regression replay in the module test binaries (docs/fuzzing.md).
include(PosebenchFuzz)

include(PosebenchFormat)
