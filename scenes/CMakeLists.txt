posebench_add_module(NAME scenes DEPS posebench::core)
