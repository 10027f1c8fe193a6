// `posebench generate` as one library call, shared by the CLI (cli/generate_command.cpp) and the
// Python module (python/): load and validate a dataset config (scenes/generators.h), then write one
// shard of the dataset with the deterministic, resumable writer (scenes/dataset_writer.h).
//
//   scenes::GenerateRunOptions options;
//   options.frames = 16;
//   const auto run = scenes::GenerateFromConfig("scenes/configs/human_depth_quick.yaml", "out/",
//                                               options);
//   std::cout << scenes::GenerateRunLine(run, "out/") << '\n';
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "core/progress.h"
#include "scenes/dataset_writer.h"

namespace posebench::scenes {

struct GenerateRunOptions {
  std::optional<int64_t> frames;  // Frames of the whole dataset; replaces the config's `frames`.
  Shard shard;
  bool resume = false;  // Continue an interrupted run in the output folder (same config).
  core::ProgressOptions progress;
};

struct GenerateRunSummary {
  std::string kind;
  int64_t frames = 0;  // Of the whole dataset (all shards).
  Shard shard;
  GenerateSummary writer;
  int threads = 0;  // Threads of the default pool that wrote it.
};

// Loads CONFIG (bad-input Errors name the file and key before anything renders) and writes the
// shard into out_dir.
GenerateRunSummary GenerateFromConfig(const std::filesystem::path& config_path,
                                      const std::filesystem::path& out_dir,
                                      const GenerateRunOptions& options = {});

// What `posebench generate` prints when done, e.g. "human_depth: 16 frame(s) generated (shard 0/1,
// 16 frames) in 1.2 s, 13.3 frames/s on 2 thread(s) -> out/".
std::string GenerateRunLine(const GenerateRunSummary& summary,
                            const std::filesystem::path& out_dir);

}  // namespace posebench::scenes
