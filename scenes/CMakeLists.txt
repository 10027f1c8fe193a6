posebench_add_module(NAME scenes DEPS posebench::core posebench::render posebench::bodymodels)
