find_package(Ceres REQUIRED CONFIG GLOBAL)
find_package(nanoflann REQUIRED CONFIG)
find_package(Spectra REQUIRED CONFIG)
# Ceres only privately, and not again as a test dependency: a test binary linking libceres.a
# before the posebench libraries would take Eigen's inline allocators from Ceres' (unsanitised)
# objects, which disagree with the sanitised ones about aligned allocation. Spectra (header-only
# Lanczos eigensolvers) serves the Normalized Cut of the skeleton pose prior.
posebench_add_module(NAME fitting DEPS posebench::core posebench::bodymodels
                     PRIVATE_DEPS Ceres::ceres nanoflann::nanoflann Spectra::Spectra)
