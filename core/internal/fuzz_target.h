// Shared by the fuzz targets (<module>/*_fuzz.cpp, docs/fuzzing.md) and their regression replay.
// A target is written once with POSEBENCH_FUZZ_TARGET; the fuzz preset (clang, libFuzzer) turns it
// into LLVMFuzzerTestOneInput, while the module's test binary (built with
// POSEBENCH_FUZZ_REPLAY) registers it by name so that <module>/fuzz_regression_test.cpp replays
// every kept input of <module>/testdata/fuzz/<target>/ through exactly the same code.
//
// The property every target checks: a parser given any bytes either succeeds or throws a
// bad-input core::Error whose message is one non-empty line. Any other exception, an internal
// Error, a crash, a sanitizer report, a hang or an oversized allocation is a finding.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include <unistd.h>

#include "core/error.h"
#include "core/file.h"

namespace posebench::core::internal {

using FuzzFunction = void (*)(std::span<const uint8_t> data);

// Targets registered in this binary (replay builds only), by name.
inline std::map<std::string, FuzzFunction>& FuzzRegistry() {
  static std::map<std::string, FuzzFunction> registry;
  return registry;
}

inline bool RegisterFuzzTarget(const char* name, FuzzFunction function) {
  FuzzRegistry()[name] = function;
  return true;
}

// Seed inputs a target makes with posebench's own writers (POSEBENCH_FUZZ_SEEDS), by target.
using FuzzSeedFunction = std::vector<std::string> (*)();

inline std::map<std::string, FuzzSeedFunction>& FuzzSeedRegistry() {
  static std::map<std::string, FuzzSeedFunction> registry;
  return registry;
}

inline bool RegisterFuzzSeeds(const char* name, FuzzSeedFunction function) {
  FuzzSeedRegistry()[name] = function;
  return true;
}

// A scratch folder of this process (under /dev/shm when it exists: the targets write every input
// to a file, because the parsers read files), removed at exit.
inline const std::filesystem::path& FuzzScratchDir() {
  static const std::filesystem::path dir = [] {
    std::error_code ec;
    std::filesystem::path base = std::filesystem::is_directory("/dev/shm", ec)
                                     ? std::filesystem::path("/dev/shm")
                                     : std::filesystem::temp_directory_path();
    std::filesystem::path d = base / ("posebench-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    std::atexit([] {
      std::error_code ignored;
      std::filesystem::remove_all(FuzzScratchDir(), ignored);
    });
    return d;
  }();
  return dir;
}

// The bytes of a kept input or seed file; throws a bad-input Error when it cannot be read. Not
// built from std::istreambuf_iterator: inlined at -O3, gcc 12 reports its streambuf reads as
// potential null dereferences (-Wnull-dereference) in every file including this header.
inline std::string ReadFuzzFile(const std::filesystem::path& path) {
  return ReadFileToString(path);
}

// Fuzz executables: with POSEBENCH_FUZZ_WRITE_SEEDS=DIR set, writes the registered seeds to
// DIR/seed-<target>-<i> and exits instead of fuzzing (scripts/fuzz.sh builds corpora this way).
inline void WriteSeedsIfAsked() {
  const char* dir = std::getenv("POSEBENCH_FUZZ_WRITE_SEEDS");
  if (dir == nullptr) return;
  std::filesystem::create_directories(dir);
  for (const auto& [name, function] : FuzzSeedRegistry()) {
    const std::vector<std::string> seeds = function();
    for (size_t i = 0; i < seeds.size(); ++i) {
      std::ofstream out(std::filesystem::path(dir) / ("seed-" + name + "-" + std::to_string(i)),
                        std::ios::binary);
      out << seeds[i];
      if (!out) std::abort();
    }
  }
  std::exit(0);
}

// Writes `data` to `relative` (folders created) under the scratch folder; returns the path.
inline std::filesystem::path WriteFuzzFile(const std::filesystem::path& relative,
                                           std::span<const uint8_t> data) {
  const std::filesystem::path path = FuzzScratchDir() / relative;
  std::filesystem::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data.data()), static_cast<std::streamsize>(data.size()));
  out.close();
  if (!out) std::abort();
  return path;
}

inline std::filesystem::path WriteFuzzFile(const std::filesystem::path& relative,
                                           std::string_view text) {
  return WriteFuzzFile(relative, std::span<const uint8_t>(
                                     reinterpret_cast<const uint8_t*>(text.data()), text.size()));
}

// Runs `parse`; a bad-input Error with a one-line message is an accepted outcome, an internal
// Error or a multi-line / empty message aborts (a finding). Other exceptions propagate, which
// libFuzzer and GoogleTest both report.
template <typename Function>
void ExpectSuccessOrBadInput(Function&& parse) {
  try {
    parse();
  } catch (const Error& e) {
    const std::string_view message = e.what();
    if (e.kind() != ErrorKind::kBadInput || message.empty() ||
        message.find('\n') != std::string_view::npos) {
      std::fprintf(stderr, "fuzz finding: %s error: %s\n",
                   e.kind() == ErrorKind::kBadInput ? "bad-input" : "internal", e.what());
      std::abort();
    }
  }
}

}  // namespace posebench::core::internal

#define POSEBENCH_FUZZ_CONCAT_INNER(a, b) a##b
#define POSEBENCH_FUZZ_CONCAT(a, b) POSEBENCH_FUZZ_CONCAT_INNER(a, b)

// POSEBENCH_FUZZ_TARGET(bvh_fuzz, data) { ... } defines the target `bvh_fuzz` whose body sees the
// input as std::span<const uint8_t> `data`.
#ifdef POSEBENCH_FUZZ_REPLAY
#define POSEBENCH_FUZZ_TARGET(name, data)                                            \
  static void POSEBENCH_FUZZ_CONCAT(PosebenchFuzz_, name)(std::span<const uint8_t>); \
  [[maybe_unused]] static const bool POSEBENCH_FUZZ_CONCAT(kRegistered_, name) =     \
      ::posebench::core::internal::RegisterFuzzTarget(                               \
          #name, &POSEBENCH_FUZZ_CONCAT(PosebenchFuzz_, name));                      \
  static void POSEBENCH_FUZZ_CONCAT(PosebenchFuzz_, name)(std::span<const uint8_t> data)
#else
#define POSEBENCH_FUZZ_TARGET(name, data)                                               \
  static void POSEBENCH_FUZZ_CONCAT(PosebenchFuzz_, name)(std::span<const uint8_t>);    \
  extern "C" int LLVMFuzzerInitialize(int*, char***) {                                  \
    ::posebench::core::internal::WriteSeedsIfAsked();                                   \
    return 0;                                                                           \
  }                                                                                     \
  extern "C" int LLVMFuzzerTestOneInput(const uint8_t* bytes, size_t size) {            \
    POSEBENCH_FUZZ_CONCAT(PosebenchFuzz_, name)(std::span<const uint8_t>(bytes, size)); \
    return 0;                                                                           \
  }                                                                                     \
  static void POSEBENCH_FUZZ_CONCAT(PosebenchFuzz_, name)(std::span<const uint8_t> data)
#endif

// POSEBENCH_FUZZ_SEEDS(exr_fuzz) { return {EncodeExr(...), ...}; } gives the target seed inputs
// written by posebench's own writers, so that the fuzzer starts from real outputs; the replay test
// runs them through the target too.
#define POSEBENCH_FUZZ_SEEDS(name)                                                    \
  static std::vector<std::string> POSEBENCH_FUZZ_CONCAT(PosebenchFuzzSeeds_, name)(); \
  [[maybe_unused]] static const bool POSEBENCH_FUZZ_CONCAT(kSeedsRegistered_, name) = \
      ::posebench::core::internal::RegisterFuzzSeeds(                                 \
          #name, &POSEBENCH_FUZZ_CONCAT(PosebenchFuzzSeeds_, name));                  \
  static std::vector<std::string> POSEBENCH_FUZZ_CONCAT(PosebenchFuzzSeeds_, name)()
