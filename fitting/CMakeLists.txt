find_package(Ceres REQUIRED CONFIG GLOBAL)
find_package(nanoflann REQUIRED CONFIG)
# Ceres only privately, and not again as a test dependency: a test binary linking libceres.a
# before the posebench libraries would take Eigen's inline allocators from Ceres' (unsanitised)
# objects, which disagree with the sanitised ones about aligned allocation.
posebench_add_module(NAME fitting DEPS posebench::core posebench::bodymodels
                     PRIVATE_DEPS Ceres::ceres nanoflann::nanoflann)
