find_package(assimp 5 REQUIRED CONFIG)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgcodecs)
find_package(OpenSSL 3 REQUIRED COMPONENTS Crypto)
find_package(ZLIB REQUIRED)  # internal/zip_entries.cpp inflates Collada documents inside .zae archives
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET GLOBAL libdeflate)  # png.cpp's fast encoder
posebench_add_module(NAME core
  DEPS Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE_DEPS OpenEXR::OpenEXR OpenEXR::OpenEXRCore PNG::PNG yaml-cpp assimp::assimp opencv_core
    opencv_imgcodecs
    OpenSSL::Crypto ZLIB::ZLIB PkgConfig::LIBDEFLATE)
target_sources(posebench_core PRIVATE ${POSEBENCH_VERSION_CPP})
add_dependencies(posebench_core posebench_version_info)
