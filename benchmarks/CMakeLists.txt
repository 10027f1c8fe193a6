posebench_add_module(NAME benchmarks DEPS posebench::core posebench::metrics)
