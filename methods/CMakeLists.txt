find_package(nanoflann REQUIRED CONFIG)
# OpenCV's kmeans clusters the stereo method's training poses (methods/stereo_orientation.cpp).
find_package(OpenCV 4 REQUIRED COMPONENTS core)
posebench_add_module(NAME methods DEPS posebench::core posebench::forest posebench::scenes posebench::metrics
                     posebench::bodymodels posebench::fitting PRIVATE_DEPS nanoflann::nanoflann opencv_core)
