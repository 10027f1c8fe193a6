# Compiler flags shared by every posebench target, carried by the interface target posebench_flags.
#
# Floating point: -ffp-contract=off everywhere and no -march=native, so that committed reference
# results reproduce bit for bit on another x86-64 machine (DEVELOPERS.md, Determinism).
add_library(posebench_flags INTERFACE)
target_compile_options(posebench_flags INTERFACE
  -ffp-contract=off
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wcast-align -Wunused -Woverloaded-virtual
  -Wnull-dereference -Wimplicit-fallthrough -Wformat=2)
if(POSEBENCH_WARNINGS_AS_ERRORS)
  target_compile_options(posebench_flags INTERFACE -Werror)
endif()
if(POSEBENCH_SANITIZERS)
  list(JOIN POSEBENCH_SANITIZERS "," _posebench_sanitizers)
  target_compile_options(posebench_flags INTERFACE
    -fsanitize=${_posebench_sanitizers} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  target_link_options(posebench_flags INTERFACE -fsanitize=${_posebench_sanitizers})
  # Eigen falls back to its own aligned allocator when it sees AddressSanitizer, but the Eigen
  # code inside Debian's static libceres.a (uninstrumented) uses plain malloc/realloc; the linker
  # keeps one copy of each shared template (e.g. the AMD ordering the auto-rig's sparse Cholesky
  # uses), so the two would free each other's memory. glibc's malloc is 16-byte aligned on x86-64
  # with or without the sanitizer, which is all Eigen needs here.
  target_compile_definitions(posebench_flags INTERFACE EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()
