find_package(nanoflann REQUIRED CONFIG)
posebench_add_module(NAME metrics DEPS posebench::core PRIVATE_DEPS nanoflann::nanoflann)
