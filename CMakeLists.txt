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
include(PosebenchPch)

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
# The Python module (python/, docs/python.md), for Debian's python3 by default; ON when pybind11-dev
# and python3-numpy are found.
if(NOT DEFINED POSEBENCH_BUILD_PYTHON OR POSEBENCH_BUILD_PYTHON)
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The interpreter of the posebench module")
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module NumPy)
  if(Python3_FOUND)
    find_package(pybind11 CONFIG)
  endif()
endif()
if(Python3_NumPy_FOUND AND pybind11_FOUND)
  option(POSEBENCH_BUILD_PYTHON "Build the posebench Python module (python/)" ON)
else()
  option(POSEBENCH_BUILD_PYTHON "Build the posebench Python module (python/)" OFF)
endif()
if(POSEBENCH_BUILD_PYTHON)
  add_subdirectory(python)
endif()
# Fuzz targets and their regression replay in the module test binaries (docs/fuzzing.md).
include(PosebenchFuzz)

include(PosebenchFormat)
