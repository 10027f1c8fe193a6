// manifest.json of a dataset folder: what the dataset is (kind, frames, seed, the posebench version
// and commit that wrote it), whether it is complete, and every data file with its SHA-256.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>

#include "core/json.h"
#include "scenes/dataset_writer.h"

namespace posebench::scenes {

inline constexpr int kManifestFormatVersion = 1;

struct Manifest {
  std::string kind;
  int64_t frames = 0;  // Frames of the whole dataset.
  uint64_t seed = 0;
  std::string posebench_version;
  std::string commit;
  bool complete = false;
  int64_t frames_done = 0;                   // Frames with a completion record in this folder.
  std::optional<Shard> shard;                // Set for one shard of a sharded run.
  std::string config_sha256;                 // Of config.yaml.
  std::map<std::string, std::string> files;  // Relative path -> SHA-256 hex, config.yaml included.
};

core::Json ManifestToJson(const Manifest& manifest);
// Errors name `where` and the key.
Manifest ManifestFromJson(const core::Json& json, std::string_view where);
Manifest ReadManifest(const std::filesystem::path& dataset_dir);
// Writes DIR/manifest.json atomically (ManifestText).
void WriteManifest(const std::filesystem::path& dataset_dir, const Manifest& manifest);

// The bytes of manifest.json: ManifestToJson plus "manifest_sha256", the SHA-256 of the same JSON
// text without that key, so that `posebench verify` notices a change to the manifest itself.
std::string ManifestText(const Manifest& manifest);
// Empty when `text` is exactly what ManifestText writes for the manifest it holds (no byte
// changed); otherwise why not, e.g. "manifest_sha256 does not match its contents".
std::string ManifestIntegrityProblem(std::string_view text);

// Path of the completion record of `frame` inside a dataset folder.
std::filesystem::path FrameRecordPath(const std::filesystem::path& dataset_dir, int64_t frame);

}  // namespace posebench::scenes
