find_package(nanoflann REQUIRED CONFIG)
posebench_add_module(NAME methods DEPS posebench::core posebench::forest posebench::scenes posebench::metrics
                     posebench::bodymodels posebench::fitting PRIVATE_DEPS nanoflann::nanoflann)
