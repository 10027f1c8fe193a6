# posebench::render: the renderer interface, the Embree backend, the shared resolve step, sensor
# models and stereo. The GL backends are shared libraries of their own, loaded at run time
# (render/gl/rasterizer.h explains why): libposebench_render_osmesa.so links only OSMesa,
# libposebench_render_egl.so only libEGL + libOpenGL; neither links posebench.
find_package(embree 3 REQUIRED CONFIG)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc calib3d)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
pkg_check_modules(OPENGL REQUIRED IMPORTED_TARGET opengl)

foreach(backend IN ITEMS osmesa egl)
  add_library(posebench_render_${backend} SHARED
    gl/gl_rasterizer.cpp gl/${backend}_context.cpp)
  target_include_directories(posebench_render_${backend} PRIVATE ${PROJECT_SOURCE_DIR})
  set_target_properties(posebench_render_${backend} PROPERTIES
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  target_link_libraries(posebench_render_${backend} PRIVATE posebench_flags)
  target_link_options(posebench_render_${backend} PRIVATE -Wl,--no-undefined)
endforeach()
target_link_libraries(posebench_render_osmesa PRIVATE PkgConfig::OSMESA)
target_link_libraries(posebench_render_egl PRIVATE PkgConfig::EGL PkgConfig::OPENGL)

posebench_add_module(NAME render
  DEPS posebench::core
  PRIVATE_DEPS embree opencv_core opencv_imgproc opencv_calib3d ${CMAKE_DL_LIBS}
  TEST_DEPS opencv_core)
target_compile_definitions(posebench_render PRIVATE
  POSEBENCH_RENDER_LIBRARY_DIR="${CMAKE_LIBRARY_OUTPUT_DIRECTORY}")
# Whatever links the render library gets the backend libraries built too.
add_dependencies(posebench_render posebench_render_osmesa posebench_render_egl)
