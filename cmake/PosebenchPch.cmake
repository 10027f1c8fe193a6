# Precompiled headers (POSEBENCH_PRECOMPILED_HEADERS, ON by default).
#
# Most posebench translation units include the same standard headers and Eigen, and every test
# includes GoogleTest and GoogleMock: parsing them was a third to a half of each small file's
# compile time in the ASan build. They are compiled once per kind of target and reused:
#   posebench_pch       position-independent code (-fPIC), for the module libraries;
#   posebench_exe_pch   -fPIE, with GoogleTest/GoogleMock when tests are on, for the test
#                       executables (gcc rejects a PCH built with other -fpic/-fpie settings or
#                       without the same macros, e.g. GoogleTest's GTEST_HAS_PTHREAD, and with
#                       -Winvalid-pch under -Werror that is an error, not a silent slow build).
# Headers in the PCH are the project's own includes plus nothing that changes behaviour (no
# macros defined before them); the code still includes what it uses, so a build with
# -DPOSEBENCH_PRECOMPILED_HEADERS=OFF works the same.
option(POSEBENCH_PRECOMPILED_HEADERS "Precompile the standard, Eigen and GoogleTest headers" ON)

set(POSEBENCH_PCH_HEADERS
    <algorithm> <array> <chrono> <cmath> <cstdint> <cstdio> <cstdlib> <cstring> <filesystem>
    <functional> <limits> <map> <memory> <mutex> <numbers> <numeric> <optional> <set> <span>
    <sstream> <string> <string_view> <utility> <vector> <Eigen/Core> <Eigen/Geometry>)

if(POSEBENCH_PRECOMPILED_HEADERS)
  set(_pch_dir ${CMAKE_BINARY_DIR}/posebench_pch)
  file(WRITE ${_pch_dir}/pch_lib.cpp.in "// Carries posebench's precompiled headers (cmake/PosebenchPch.cmake).\n")
  file(WRITE ${_pch_dir}/pch_exe.cpp.in "// Carries posebench's precompiled headers (cmake/PosebenchPch.cmake).\nint main() { return 0; }\n")
  configure_file(${_pch_dir}/pch_lib.cpp.in ${_pch_dir}/pch_lib.cpp COPYONLY)
  configure_file(${_pch_dir}/pch_exe.cpp.in ${_pch_dir}/pch_exe.cpp COPYONLY)

  add_library(posebench_pch OBJECT ${_pch_dir}/pch_lib.cpp)
  target_link_libraries(posebench_pch PRIVATE posebench_flags Eigen3::Eigen)
  target_precompile_headers(posebench_pch PRIVATE ${POSEBENCH_PCH_HEADERS})

  set(_exe_headers ${POSEBENCH_PCH_HEADERS})
  add_executable(posebench_exe_pch EXCLUDE_FROM_ALL ${_pch_dir}/pch_exe.cpp)
  target_link_libraries(posebench_exe_pch PRIVATE posebench_flags Eigen3::Eigen)
  if(POSEBENCH_BUILD_TESTS)
    list(APPEND _exe_headers <gtest/gtest.h> <gmock/gmock.h>)
    target_link_libraries(posebench_exe_pch PRIVATE GTest::gmock GTest::gtest)
  endif()
  target_precompile_headers(posebench_exe_pch PRIVATE ${_exe_headers})
endif()

# posebench_use_pch(TARGET LIBRARY|EXECUTABLE): TARGET reuses the matching precompiled header.
function(posebench_use_pch target kind)
  if(NOT POSEBENCH_PRECOMPILED_HEADERS)
    return()
  endif()
  if(kind STREQUAL "LIBRARY")
    target_precompile_headers(${target} REUSE_FROM posebench_pch)
  elseif(kind STREQUAL "EXECUTABLE")
    target_precompile_headers(${target} REUSE_FROM posebench_exe_pch)
  else()
    message(FATAL_ERROR "posebench_use_pch: kind must be LIBRARY or EXECUTABLE, not ${kind}")
  endif()
endfunction()
