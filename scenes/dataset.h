// Opening a dataset folder written by GenerateDataset: its manifest, its frames' files, and
// verification of every file against the manifest's SHA-256 (`posebench verify`). Kind-specific
// frame readers (depth, labels, joints, BOP scenes) build on this.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "scenes/manifest.h"

namespace posebench::scenes {

class Dataset {
 public:
  // Reads DIR/manifest.json; throws a bad-input Error naming the file if it is missing or
  // malformed.
  static Dataset Open(const std::filesystem::path& dir);

  const std::filesystem::path& dir() const { return dir_; }
  const Manifest& manifest() const { return manifest_; }
  const std::string& kind() const { return manifest_.kind; }
  int64_t frames() const { return manifest_.frames; }
  bool complete() const { return manifest_.complete; }

  // Relative paths of the files of `frame` (from its completion record), sorted.
  std::vector<std::string> FrameFiles(int64_t frame) const;
  // Absolute path of a file listed in the manifest; throws naming the dataset if it is not listed.
  std::filesystem::path Path(std::string_view relative_path) const;

 private:
  std::filesystem::path dir_;
  Manifest manifest_;
};

struct VerifySummary {
  std::vector<std::string> missing;  // Listed in the manifest (or manifest.json), absent on disk.
  // Present, but the SHA-256 differs or the file cannot be read; manifest.json when its own
  // manifest_sha256 does not match (see ManifestIntegrityProblem), with the reason in
  // manifest_problem.
  std::vector<std::string> corrupt;
  std::vector<std::string> extra;  // On disk, not listed (bookkeeping and manifest.json excepted).
  std::string manifest_problem;  // Why manifest.json is missing or corrupt; empty when it is fine.
  bool incomplete = false;       // The manifest says the dataset is not complete (resume it).
  int64_t files_checked = 0;
  bool ok() const { return missing.empty() && corrupt.empty() && extra.empty() && !incomplete; }
};

// Checks manifest.json against its own digest, then recomputes every listed file's SHA-256 (in
// parallel) and compares with the manifest. Throws a bad-input Error only when `dir` is not a
// folder; a missing or damaged manifest.json is reported in the summary.
VerifySummary VerifyDataset(const std::filesystem::path& dir);

}  // namespace posebench::scenes
