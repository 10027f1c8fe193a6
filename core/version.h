// What this binary is: version, the commit it was built from, build type and compiler.
#pragma once

namespace posebench::core {

struct BuildInfo {
  const char* version;  // Semantic version of posebench, e.g. "0.1.0".
  const char* commit;   // Git commit hash, "-dirty" appended for uncommitted changes; or "unknown".
  const char* build_type;  // CMAKE_BUILD_TYPE, e.g. "Release".
  const char* compiler;    // e.g. "GNU 12.2.0".
  const char* sanitizers;  // e.g. "address,undefined"; empty when none.
};

// Generated at build time by cmake/WriteVersionInfo.cmake.
const BuildInfo& GetBuildInfo();

}  // namespace posebench::core
