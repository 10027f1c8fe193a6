# The posebench command. Every cli/*.cpp except tests is compiled straight into the executable, so
# each <name>_command.cpp registers its subcommand statically (see cli/cli.h). The executable
# links every module library that exists.
file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
file(GLOB cli_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
list(REMOVE_ITEM cli_sources ${cli_tests})
if(POSEBENCH_TEST_FILTER AND cli_tests)  # See cmake/PosebenchModule.cmake.
  list(FILTER cli_tests INCLUDE REGEX "${POSEBENCH_TEST_FILTER}")
endif()

add_executable(posebench ${cli_sources})
target_include_directories(posebench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(posebench PRIVATE posebench_flags CLI11::CLI11)
# Lets commands find the repository's configs (scenes/configs, benchmarks/suites) when run from
# elsewhere in the build tree.
target_compile_definitions(posebench PRIVATE POSEBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(POSEBENCH_PRECOMPILED_HEADERS)  # Its own PCH: most commands include CLI11 (cmake/PosebenchPch.cmake).
  target_precompile_headers(posebench PRIVATE ${POSEBENCH_PCH_HEADERS} <CLI/CLI.hpp>)
endif()
foreach(module IN LISTS POSEBENCH_MODULES)
  target_link_libraries(posebench PRIVATE posebench::${module})
endforeach()

if(POSEBENCH_BUILD_TESTS AND cli_tests)
  # These tests run the real binary in a subprocess: exit codes and output formats are the contract.
  add_executable(posebench_cli_tests ${cli_tests})
  # The tests link the libraries only to prepare inputs (a small dataset, a model file) for the binary.
  target_link_libraries(posebench_cli_tests PRIVATE GTest::gmock GTest::gtest_main)
  foreach(module IN LISTS POSEBENCH_MODULES)
    target_link_libraries(posebench_cli_tests PRIVATE posebench::${module})
  endforeach()
  target_compile_definitions(posebench_cli_tests PRIVATE
    POSEBENCH_CLI_PATH="$<TARGET_FILE:posebench>" POSEBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(posebench_cli_tests posebench)
  posebench_use_pch(posebench_cli_tests EXECUTABLE)
  gtest_discover_tests(posebench_cli_tests TEST_PREFIX "cli." DISCOVERY_TIMEOUT 60 PROPERTIES LABELS cli)
endif()
