# The posebench Python module (docs/python.md): python/*.cpp bound with pybind11 into one
# extension, build/<preset>/python/posebench.cpython-*.so, linking every posebench library. Tests
# are python/*_test.py, run with pytest by Debian's interpreter through CTest (label python).
if(NOT (Python3_Interpreter_FOUND AND Python3_Development.Module_FOUND AND Python3_NumPy_FOUND
        AND pybind11_FOUND))
  message(FATAL_ERROR "POSEBENCH_BUILD_PYTHON needs python3-dev, python3-numpy and pybind11-dev "
                      "for ${Python3_EXECUTABLE} (scripts/install-deps.sh)")
endif()

file(GLOB python_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
pybind11_add_module(posebench_python MODULE NO_EXTRAS ${python_sources})
set_target_properties(posebench_python PROPERTIES
  OUTPUT_NAME posebench
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
target_include_directories(posebench_python PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(posebench_python PRIVATE posebench_flags Python3::NumPy)
foreach(module IN LISTS POSEBENCH_MODULES)
  target_link_libraries(posebench_python PRIVATE posebench::${module})
endforeach()
# The static libraries' symbols stay inside the extension.
target_link_options(posebench_python PRIVATE -Wl,--exclude-libs,ALL)

# cmake --install: into <prefix>/${POSEBENCH_PYTHON_INSTALL_DIR}; the default is where Debian's
# python3 looks for /usr/local installs (lib/python3.X/dist-packages under the default prefix).
set(POSEBENCH_PYTHON_INSTALL_DIR
    "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
    CACHE STRING "Where cmake --install puts the posebench module (relative to the prefix, or absolute)")
install(TARGETS posebench_python LIBRARY DESTINATION ${POSEBENCH_PYTHON_INSTALL_DIR}
        COMPONENT python)

if(POSEBENCH_BUILD_TESTS)
  file(GLOB python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.py)
  if(POSEBENCH_TEST_FILTER)  # See cmake/PosebenchModule.cmake.
    list(FILTER python_tests INCLUDE REGEX "${POSEBENCH_TEST_FILTER}")
  endif()
endif()
if(POSEBENCH_BUILD_TESTS AND python_tests)
  set(data_dir ${CMAKE_CURRENT_BINARY_DIR}/test_data)
  set(python_env
    PYTHONPATH=${CMAKE_BINARY_DIR}/python
    POSEBENCH_CLI=$<TARGET_FILE:posebench>
    POSEBENCH_SOURCE_DIR=${PROJECT_SOURCE_DIR}
    POSEBENCH_PYTHON_TEST_DATA=${data_dir}
    PYTHONDONTWRITEBYTECODE=1)
  set(python_env_modification)
  if(POSEBENCH_SANITIZERS)
    # An instrumented extension in an uninstrumented interpreter: the sanitizer runtimes must be
    # loaded first, and the interpreter's own allocations are not leak-checked.
    set(preload)
    foreach(sanitizer IN LISTS POSEBENCH_SANITIZERS)
      if(sanitizer STREQUAL "address")
        set(runtime libasan.so)
      elseif(sanitizer STREQUAL "undefined")
        set(runtime libubsan.so)
      elseif(sanitizer STREQUAL "thread")
        set(runtime libtsan.so)
      else()
        continue()
      endif()
      execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=${runtime}
                      OUTPUT_VARIABLE path OUTPUT_STRIP_TRAILING_WHITESPACE)
      list(APPEND preload ${path})
    endforeach()
    list(JOIN preload ":" preload)
    list(APPEND python_env LD_PRELOAD=${preload})
    list(APPEND python_env_modification "ASAN_OPTIONS=string_append::detect_leaks=0")
  endif()
  # Small datasets, a forest model and an evaluation, written once by the posebench CLI for every
  # python test (CTest fixture python_data).
  add_test(NAME python.setup
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/make_test_data.py ${data_dir}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(python.setup PROPERTIES FIXTURES_SETUP python_data LABELS python
                       ENVIRONMENT "${python_env}"
                       ENVIRONMENT_MODIFICATION "${python_env_modification}")
  foreach(test_file IN LISTS python_tests)
    get_filename_component(name ${test_file} NAME_WE)
    string(REGEX REPLACE "_test$" "" name ${name})
    add_test(NAME python.${name}
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test_file}
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(python.${name} PROPERTIES FIXTURES_REQUIRED python_data LABELS python
                         ENVIRONMENT "${python_env}"
                         ENVIRONMENT_MODIFICATION "${python_env_modification}")
  endforeach()
endif()
