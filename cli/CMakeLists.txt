# The posebench command: subcommands live in posebench_cli (testable), main.cpp only calls RunCli.
posebench_add_module(NAME cli DEPS posebench::core CLI11::CLI11 EXCLUDE main.cpp)
add_executable(posebench main.cpp)
target_link_libraries(posebench PRIVATE posebench::cli)
if(TARGET posebench_cli_tests)
  target_compile_definitions(posebench_cli_tests PRIVATE POSEBENCH_CLI_PATH="$<TARGET_FILE:posebench>")
  add_dependencies(posebench_cli_tests posebench)
endif()
