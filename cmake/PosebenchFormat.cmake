# format-check: clang-format in dry-run mode over every C++ file of the project; fails on any
# difference. format: rewrites them in place.
find_program(CLANG_FORMAT_EXECUTABLE NAMES clang-format clang-format-14)
if(CLANG_FORMAT_EXECUTABLE)
  file(GLOB_RECURSE _posebench_format_files CONFIGURE_DEPENDS
    ${PROJECT_SOURCE_DIR}/*/*.cpp ${PROJECT_SOURCE_DIR}/*/*.h
    ${PROJECT_SOURCE_DIR}/*/internal/*.cpp ${PROJECT_SOURCE_DIR}/*/internal/*.h)
  list(FILTER _posebench_format_files EXCLUDE REGEX "/build/")
  add_custom_target(format-check
    COMMAND ${CLANG_FORMAT_EXECUTABLE} --dry-run --Werror ${_posebench_format_files}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    COMMENT "clang-format --dry-run over the sources"
    VERBATIM)
  add_custom_target(format
    COMMAND ${CLANG_FORMAT_EXECUTABLE} -i ${_posebench_format_files}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    VERBATIM)
else()
  message(STATUS "clang-format not found: format-check target unavailable")
endif()
