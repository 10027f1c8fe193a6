// Writes datasets deterministically, sharded and resumable. A FrameGenerator produces the bytes of
// each frame's files as a pure function of (config, seed, frame); GenerateDataset writes them
// atomically on core's thread pool, records each completed frame, and writes manifest.json with
// every file's SHA-256. Any thread count, and any sharding followed by MergeDatasets, gives
// byte-identical files and manifest. A run killed at any moment and restarted with resume redoes
// only the frames without a completion record. An existing dataset is never overwritten unless
// resuming it with the same config.
//
// Layout of DIR: config.yaml (resolved config), manifest.json, the generator's dataset files and
// frame files, and .posebench/frames/<frame>.json (completion records: the frame's files and
// hashes).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "core/progress.h"

namespace posebench::scenes {

// One file produced in memory; relative_path uses '/' and stays inside the dataset folder.
struct OutputFile {
  std::string relative_path;
  std::string bytes;
};

// Produces the files of one dataset kind. GenerateFrame must be a pure function of the generator's
// configuration, seed and `frame`, and safe to call concurrently for different frames.
class FrameGenerator {
 public:
  virtual ~FrameGenerator() = default;
  virtual std::string kind() const = 0;
  virtual uint64_t seed() const = 0;
  // The resolved configuration, every parameter with its value (defaults included), as YAML.
  virtual std::string ResolvedConfigYaml() const = 0;
  // Files written once per dataset (e.g. camera.json, models/); identical in every shard.
  virtual std::vector<OutputFile> DatasetFiles() const { return {}; }
  virtual std::vector<OutputFile> GenerateFrame(int64_t frame) const = 0;
};

// Shard `index` of `count` owns frames [index * N / count, (index + 1) * N / count).
struct Shard {
  int index = 0;
  int count = 1;
  bool operator==(const Shard&) const = default;
};
// Parses "I/N" with 0 <= I < N; errors name `where`.
Shard ParseShard(std::string_view text, std::string_view where = "--shard");
// The frames [begin, end) of `shard` out of `frames`.
std::pair<int64_t, int64_t> ShardFrames(int64_t frames, const Shard& shard);

struct GenerateOptions {
  int64_t frames = 0;  // Frames of the whole dataset (all shards).
  Shard shard;
  bool resume = false;
  core::ProgressOptions progress;
};

struct GenerateSummary {
  int64_t frames_in_shard = 0;
  int64_t frames_generated = 0;
  int64_t frames_skipped = 0;  // Already complete (resume).
  double elapsed_s = 0.0;
  double frames_per_s = 0.0;  // Of the frames generated in this run.
};

GenerateSummary GenerateDataset(const FrameGenerator& generator,
                                const std::filesystem::path& out_dir,
                                const GenerateOptions& options);

// Merges complete shards of one dataset (same kind, seed, frame count and config) into out_dir,
// which must not exist or be empty. Throws a bad-input Error naming the shard that is incomplete,
// overlaps another, or disagrees with the first.
void MergeDatasets(const std::vector<std::filesystem::path>& shard_dirs,
                   const std::filesystem::path& out_dir);

// True for file names that a dataset folder holds for bookkeeping rather than as data.
inline constexpr std::string_view kBookkeepingFolder = ".posebench";
inline constexpr std::string_view kManifestFile = "manifest.json";
inline constexpr std::string_view kConfigFile = "config.yaml";

}  // namespace posebench::scenes
