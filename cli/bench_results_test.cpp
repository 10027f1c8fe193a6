// The benchmark results committed in the repository (every `*bench*result*.json`) are what
// `posebench bench <suite> --json` writes: each carries the `machine` block of WriteBenchJson
// (cli/bench.h), so that no number is read without the machine and build it came from.
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/json.h"

namespace posebench::cli {
namespace {

namespace fs = std::filesystem;

// The members BenchMachineJson writes.
const std::vector<std::string> kMachineKeys = {"cpu",      "hardware_threads", "threads",
                                               "version",  "commit",           "build_type",
                                               "compiler", "sanitizers"};

bool IsBenchResult(const std::string& file_name) {
  const size_t bench = file_name.find("bench");
  return file_name.ends_with(".json") && bench != std::string::npos &&
         file_name.find("result", bench + 5) != std::string::npos;
}

// The committed files of the source tree (git ls-files), or, outside a git checkout, every file
// but those under build/, out/ and hidden folders.
std::vector<fs::path> SourceFiles(const fs::path& root) {
  std::vector<fs::path> files;
  const std::string command = "git -C '" + root.string() + "' ls-files 2>/dev/null";
  if (FILE* pipe = ::popen(command.c_str(), "r")) {
    std::string listing;
    char buffer[4096];
    for (size_t n; (n = std::fread(buffer, 1, sizeof(buffer), pipe)) > 0;)
      listing.append(buffer, n);
    if (::pclose(pipe) == 0) {
      for (size_t begin = 0, end; begin < listing.size(); begin = end + 1) {
        end = listing.find('\n', begin);
        if (end == std::string::npos) end = listing.size();
        if (end > begin) files.push_back(root / listing.substr(begin, end - begin));
      }
      return files;
    }
  }
  for (auto it = fs::recursive_directory_iterator(root); it != fs::recursive_directory_iterator();
       ++it) {
    const std::string name = it->path().filename().string();
    if (it->is_directory() &&
        (name.starts_with(".") || (it.depth() == 0 && (name == "build" || name == "out")))) {
      it.disable_recursion_pending();
      continue;
    }
    if (it->is_regular_file()) files.push_back(it->path());
  }
  return files;
}

TEST(BenchResults, EveryCommittedResultCarriesTheMachineBlock) {
  const fs::path root = POSEBENCH_SOURCE_DIR;
  int checked = 0;
  for (const fs::path& path : SourceFiles(root)) {
    if (!IsBenchResult(path.filename().string()) || !fs::exists(path)) continue;
    SCOPED_TRACE(fs::relative(path, root).string());
    ++checked;
    const core::Json results = core::ReadJsonFile(path);
    ASSERT_TRUE(results.is_object());
    ASSERT_TRUE(results.contains("machine")) << "no machine block: not written by the CLI";
    const core::Json& machine = results.at("machine");
    ASSERT_TRUE(machine.is_object());
    for (const std::string& key : kMachineKeys) EXPECT_TRUE(machine.contains(key)) << key;
  }
  // The render benchmark's results, at least, are committed.
  EXPECT_GT(checked, 0);
}

TEST(BenchResults, NamesOfResultFiles) {
  EXPECT_TRUE(IsBenchResult("bench_forest_result_idle.json"));
  EXPECT_TRUE(IsBenchResult("bench_generate_result.json"));
  EXPECT_FALSE(IsBenchResult("bench_forest_result.txt"));
  EXPECT_FALSE(IsBenchResult("result_bench.json"));
}

}  // namespace
}  // namespace posebench::cli
