// The dataset kinds and how a config file becomes a FrameGenerator. The list of kinds is explicit
// (generators.cpp), not built by static initialisers, so that linking the static library never
// drops a kind.
//
// Every config has three top-level keys read here, and the kind's own keys:
//
//   kind: human_depth   # one of DatasetKinds()
//   seed: 1             # frame k depends only on (resolved config, seed, k)
//   frames: 64          # the dataset's frame count (all shards); --frames overrides it
//
// LoadGenerator reads and validates the whole file (unknown keys, ranges, missing model files)
// before anything renders, so a bad config fails fast with exit 2 naming the key or file.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "scenes/dataset_writer.h"
#include "scenes/generator_config.h"

namespace posebench::scenes {

// What the kinds' factories get besides their config.
struct GeneratorContext {
  std::string kind;
  uint64_t seed = 0;
  int64_t frames = 0;
  std::filesystem::path config_path;  // For resolving relative paths and for messages.
};

// What a dataset kind implements: the files of the dataset and of each frame. GenerateFrame must
// be a pure function of (config, seed, frame) and safe to call concurrently for different frames
// (keep per-thread scratch, e.g. a renderer, indexed by core::ThreadPool::CurrentThreadIndex()).
class KindGenerator {
 public:
  virtual ~KindGenerator() = default;
  virtual std::vector<OutputFile> DatasetFiles() const { return {}; }
  virtual std::vector<OutputFile> GenerateFrame(int64_t frame) const = 0;
};

// Reads the kind's keys from `config` (recording each), validates them and any files they name,
// and returns the generator. Throws bad-input Errors naming the key or file.
using KindFactory = std::unique_ptr<KindGenerator> (*)(GeneratorConfig& config,
                                                       const GeneratorContext& context);

struct DatasetKindInfo {
  std::string name;
  std::string summary;  // One line, for `posebench generate --help` and docs.
  KindFactory create = nullptr;
};

// Every dataset kind, in documentation order.
const std::vector<DatasetKindInfo>& DatasetKinds();

struct LoadedGenerator {
  std::unique_ptr<FrameGenerator> generator;
  int64_t frames = 0;  // From the config, or the override.
};

// Loads CONFIG, reads kind, seed and frames (frames_override replaces the file's value and is
// recorded in the resolved config), creates the kind's generator and rejects unknown keys.
LoadedGenerator LoadGenerator(const std::filesystem::path& config_path,
                              std::optional<int64_t> frames_override = std::nullopt);
// The same from YAML text; `source_name` names it in errors.
LoadedGenerator LoadGeneratorFromText(std::string_view yaml, std::string_view source_name,
                                      std::optional<int64_t> frames_override = std::nullopt);

}  // namespace posebench::scenes
