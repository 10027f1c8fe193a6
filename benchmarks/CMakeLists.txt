posebench_add_module(NAME benchmarks
                     DEPS posebench::core posebench::metrics posebench::methods posebench::scenes
                          posebench::bodymodels
                     PRIVATE_DEPS yaml-cpp)
# Suites are found by name under the working directory, then under this source tree.
target_compile_definitions(posebench_benchmarks PRIVATE POSEBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
