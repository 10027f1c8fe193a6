find_package(Ceres REQUIRED CONFIG GLOBAL)
find_package(nanoflann REQUIRED CONFIG)
posebench_add_module(NAME fitting DEPS posebench::core posebench::bodymodels
                     PRIVATE_DEPS Ceres::ceres nanoflann::nanoflann TEST_DEPS Ceres::ceres)
