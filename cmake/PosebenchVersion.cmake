# Generates version_info.cpp at build time (not only at configure time) so that the commit a binary
# reports is the commit it was built from. The file is rewritten only when its content changes.
set(POSEBENCH_VERSION_CPP ${CMAKE_BINARY_DIR}/generated/version_info.cpp)
add_custom_target(posebench_version_info
  COMMAND ${CMAKE_COMMAND}
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DOUTPUT=${POSEBENCH_VERSION_CPP}
    -DVERSION=${PROJECT_VERSION}
    -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
    -DCOMPILER=${CMAKE_CXX_COMPILER_ID}\ ${CMAKE_CXX_COMPILER_VERSION}
    -DSANITIZERS=${POSEBENCH_SANITIZERS}
    -P ${PROJECT_SOURCE_DIR}/cmake/WriteVersionInfo.cmake
  BYPRODUCTS ${POSEBENCH_VERSION_CPP}
  COMMENT "posebench version info"
  VERBATIM)
