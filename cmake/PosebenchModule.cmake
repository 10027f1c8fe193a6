# posebench_add_module(NAME <module> [DEPS <targets>...] [PRIVATE_DEPS <targets>...]
#                      [TEST_DEPS <targets>...] [EXCLUDE <files>...])
#
# Declares the library of one top-level folder: posebench_<module>, alias posebench::<module>.
# Sources are the folder's *.cpp and internal/*.cpp, except *_test.cpp (linked into the test
# binary posebench_<module>_tests, discovered by CTest), *_benchmark.cpp (linked into
# posebench_<module>_benchmarks), *_fuzz.cpp (fuzz targets) and the EXCLUDE files (e.g. a main.cpp).
# Headers are included by module path: #include "<module>/<file>.h". The top-level CMakeLists.txt
# adds every module folder that has a CMakeLists.txt, and the posebench executable links them all.
function(posebench_add_module)
  cmake_parse_arguments(ARG "" "NAME" "DEPS;PRIVATE_DEPS;TEST_DEPS;EXCLUDE" ${ARGN})
  set(dir ${CMAKE_CURRENT_SOURCE_DIR})
  file(GLOB sources CONFIGURE_DEPENDS ${dir}/*.cpp ${dir}/internal/*.cpp)
  file(GLOB tests CONFIGURE_DEPENDS ${dir}/*_test.cpp ${dir}/internal/*_test.cpp)
  file(GLOB benchmarks CONFIGURE_DEPENDS ${dir}/*_benchmark.cpp)
  file(GLOB fuzzers CONFIGURE_DEPENDS ${dir}/*_fuzz.cpp)
  list(TRANSFORM ARG_EXCLUDE PREPEND ${dir}/)
  if(tests OR benchmarks OR fuzzers OR ARG_EXCLUDE)
    list(REMOVE_ITEM sources ${tests} ${benchmarks} ${fuzzers} ${ARG_EXCLUDE})
  endif()

  # POSEBENCH_TEST_FILTER (a regular expression on test file names, e.g. "skeleton|generators")
  # builds only the matching tests: lets one developer test their files while others' are
  # half-written.
  if(POSEBENCH_TEST_FILTER AND tests)
    list(FILTER tests INCLUDE REGEX "${POSEBENCH_TEST_FILTER}")
  endif()

  set(target posebench_${ARG_NAME})
  add_library(${target} STATIC ${sources})
  add_library(posebench::${ARG_NAME} ALIAS ${target})
  target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(${target} PUBLIC posebench_flags ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  posebench_use_pch(${target} LIBRARY)

  if(POSEBENCH_BUILD_TESTS AND tests)
    add_executable(${target}_tests ${tests})
    target_link_libraries(${target}_tests PRIVATE ${target} ${ARG_TEST_DEPS} GTest::gmock GTest::gtest_main)
    posebench_use_pch(${target}_tests EXECUTABLE)
    target_compile_definitions(${target}_tests PRIVATE
      POSEBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    gtest_discover_tests(${target}_tests
      TEST_PREFIX "${ARG_NAME}."
      DISCOVERY_TIMEOUT 60
      PROPERTIES LABELS ${ARG_NAME})
  endif()
  if(POSEBENCH_BUILD_BENCHMARKS AND benchmarks)
    add_executable(${target}_benchmarks ${benchmarks})
    # No PCH: the executables' PCH is built with GoogleTest's compile definitions, which a
    # benchmark does not have (gcc then rejects the PCH, an error under -Werror).
    target_link_libraries(${target}_benchmarks PRIVATE ${target} benchmark::benchmark_main)
  endif()
endfunction()
