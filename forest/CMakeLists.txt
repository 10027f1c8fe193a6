# OpenCV's RTrees is the reference the forest benchmark (forest/bench.cpp) measures against.
find_package(OpenCV REQUIRED COMPONENTS core ml)
posebench_add_module(NAME forest DEPS posebench::core PRIVATE_DEPS opencv_core opencv_ml)
