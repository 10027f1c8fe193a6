// GoogleTest replay of the fuzz targets compiled into a module's test binary
// (cmake/PosebenchFuzz.cmake adds <module>/*_fuzz.cpp with POSEBENCH_FUZZ_REPLAY): every file of
// <module>/testdata/fuzz/<target>/ (inputs that once crashed, hung or misbehaved, kept after the
// fix, and a few small valid files) and every seed the target writes itself go through exactly the
// code the fuzzer runs. A regression aborts the test binary with the sanitizer's or the target's
// report; the input being replayed is printed first.
#pragma once

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <gtest/gtest.h>

#include "core/internal/fuzz_target.h"

namespace posebench::core::internal {

inline void ReplayFuzzInputs(std::string_view module) {
  ASSERT_FALSE(FuzzRegistry().empty()) << "no fuzz target of " << module << " in this binary";
  for (const auto& [name, function] : FuzzRegistry()) {
    const std::filesystem::path dir =
        std::filesystem::path(POSEBENCH_SOURCE_DIR) / module / "testdata" / "fuzz" / name;
    std::vector<std::filesystem::path> files;
    if (std::filesystem::is_directory(dir)) {
      for (const auto& entry : std::filesystem::directory_iterator(dir))
        if (entry.is_regular_file()) files.push_back(entry.path());
    }
    std::sort(files.begin(), files.end());
    size_t replayed = files.size();
    for (const std::filesystem::path& file : files) {
      std::fprintf(stderr, "replaying %s\n", file.string().c_str());
      const std::string bytes = ReadFuzzFile(file);
      function(std::span(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()));
    }
    const auto seeds = FuzzSeedRegistry().find(name);
    const std::vector<std::string> inputs =
        seeds == FuzzSeedRegistry().end() ? std::vector<std::string>() : seeds->second();
    replayed += inputs.size();
    EXPECT_GT(replayed, 0u) << name << " has neither kept inputs in " << dir << " nor seeds";
    for (size_t i = 0; i < inputs.size(); ++i) {
      std::fprintf(stderr, "replaying seed %zu of %s\n", i, name.c_str());
      function(std::span(reinterpret_cast<const uint8_t*>(inputs[i].data()), inputs[i].size()));
    }
  }
}

}  // namespace posebench::core::internal
