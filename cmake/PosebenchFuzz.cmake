# Fuzz targets (docs/fuzzing.md). Every <module>/*_fuzz.cpp defines one libFuzzer target with
# POSEBENCH_FUZZ_TARGET (core/internal/fuzz_target.h).
#
# - POSEBENCH_BUILD_FUZZERS=ON (the `fuzz` preset, clang only): each target becomes the executable
#   build/fuzz/bin/<name> (libFuzzer + the preset's ASan + UBSan), built from the fuzz file, the
#   parser sources it needs and posebench::core only, so that CI's clean clang build stays short.
#   The custom target posebench_fuzzers builds them all; scripts/fuzz.sh runs them.
# - Any build with tests: the module's fuzz files are also compiled into its test binary with
#   POSEBENCH_FUZZ_REPLAY, where <module>/fuzz_regression_test.cpp replays the kept inputs of
#   <module>/testdata/fuzz/<target>/ through the same code.
option(POSEBENCH_BUILD_FUZZERS "Build the libFuzzer targets (*_fuzz.cpp); needs clang" OFF)

# Parser sources each fuzz executable compiles besides posebench::core (core's own targets need
# none). A target missing here links posebench::<module>.
set(_posebench_fuzz_sources_bvh_fuzz bodymodels/bvh.cpp)
set(_posebench_fuzz_sources_gltf_body_fuzz
  bodymodels/gltf_body.cpp bodymodels/internal/tinygltf.cpp bodymodels/skeleton.cpp)
set(_posebench_fuzz_sources_model_file_fuzz forest/model_file.cpp)
set(_posebench_fuzz_sources_joint_predictions_fuzz metrics/prediction_files.cpp)
set(_posebench_fuzz_sources_bop_results_fuzz metrics/prediction_files.cpp)
set(_posebench_fuzz_sources_bop_json_fuzz scenes/bop_dataset.cpp)

if(POSEBENCH_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "POSEBENCH_BUILD_FUZZERS needs clang (libFuzzer); use the fuzz preset")
  endif()
  # Coverage instrumentation for everything the fuzzers link; only the executables get the
  # libFuzzer main.
  target_compile_options(posebench_flags INTERFACE -fsanitize=fuzzer-no-link)
  add_custom_target(posebench_fuzzers)
endif()

set(POSEBENCH_FUZZ_TARGETS)
foreach(module IN LISTS POSEBENCH_MODULES)
  file(GLOB fuzzers CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${module}/*_fuzz.cpp)
  if(NOT fuzzers)
    continue()
  endif()
  if(POSEBENCH_BUILD_TESTS AND TARGET posebench_${module}_tests)
    target_sources(posebench_${module}_tests PRIVATE ${fuzzers})
    target_compile_definitions(posebench_${module}_tests PRIVATE POSEBENCH_FUZZ_REPLAY)
  endif()
  if(NOT POSEBENCH_BUILD_FUZZERS)
    continue()
  endif()
  foreach(fuzzer IN LISTS fuzzers)
    get_filename_component(name ${fuzzer} NAME_WE)
    list(APPEND POSEBENCH_FUZZ_TARGETS ${name})
    if(DEFINED _posebench_fuzz_sources_${name})
      set(extra ${_posebench_fuzz_sources_${name}})
      list(TRANSFORM extra PREPEND ${PROJECT_SOURCE_DIR}/)
      set(libraries posebench::core)
    else()
      set(extra)
      set(libraries posebench::${module})
    endif()
    add_executable(${name} ${fuzzer} ${extra})
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
    target_link_libraries(${name} PRIVATE posebench_flags ${libraries})
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    add_dependencies(posebench_fuzzers ${name})
  endforeach()
endforeach()
