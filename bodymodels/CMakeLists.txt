find_package(assimp 5 REQUIRED CONFIG GLOBAL)
find_package(Ceres REQUIRED CONFIG GLOBAL)
posebench_add_module(NAME bodymodels DEPS posebench::core PRIVATE_DEPS assimp::assimp TEST_DEPS Ceres::ceres)
