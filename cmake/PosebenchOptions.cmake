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
endif()
