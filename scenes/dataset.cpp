#include "scenes/dataset.h"

#include <algorithm>

#include "core/error.h"
#include "core/file.h"
#include "core/json.h"
#include "core/sha256.h"
#include "core/thread_pool.h"

namespace posebench::scenes {
namespace fs = std::filesystem;

Dataset Dataset::Open(const fs::path& dir) {
  if (!fs::is_directory(dir)) throw core::Error::BadInput(dir.string(), "no such dataset folder");
  Dataset dataset;
  dataset.dir_ = dir;
  dataset.manifest_ = ReadManifest(dir);
  return dataset;
}

std::vector<std::string> Dataset::FrameFiles(int64_t frame) const {
  if (frame < 0 || frame >= frames()) {
    throw core::Error::BadInput(dir_.string(),
                                core::StrCat("frame ", frame, " is outside [0, ", frames(), ")"));
  }
  const fs::path record_path = FrameRecordPath(dir_, frame);
  const core::Json record = core::ReadJsonFile(record_path);
  std::vector<std::string> files;
  try {
    for (const auto& [path, sha] : record.at("files").items()) files.push_back(path);
  } catch (const core::Json::exception& e) {
    throw core::Error::BadInput(record_path.string(), e.what());
  }
  std::sort(files.begin(), files.end());
  return files;
}

fs::path Dataset::Path(std::string_view relative_path) const {
  if (manifest_.files.count(std::string(relative_path)) == 0) {
    throw core::Error::BadInput(dir_.string(),
                                core::StrCat("the dataset has no file '", relative_path, "'"));
  }
  return dir_ / relative_path;
}

VerifySummary VerifyDataset(const fs::path& dir) {
  if (!fs::is_directory(dir)) throw core::Error::BadInput(dir.string(), "no such dataset folder");
  VerifySummary summary;
  const fs::path manifest_path = dir / kManifestFile;
  if (!fs::is_regular_file(manifest_path)) {
    summary.missing.push_back(std::string(kManifestFile));
    summary.manifest_problem =
        "no manifest.json: not a posebench dataset, or its writer was "
        "killed before starting";
    return summary;
  }
  Manifest manifest;
  try {
    const std::string text = core::ReadFileToString(manifest_path);
    summary.manifest_problem = ManifestIntegrityProblem(text);
    manifest =
        ManifestFromJson(core::ParseJson(text, manifest_path.string()), manifest_path.string());
  } catch (const std::exception& e) {
    // Unreadable: nothing else can be checked.
    summary.corrupt.push_back(std::string(kManifestFile));
    if (summary.manifest_problem.empty()) summary.manifest_problem = e.what();
    return summary;
  }
  if (!summary.manifest_problem.empty()) summary.corrupt.push_back(std::string(kManifestFile));
  summary.incomplete = !manifest.complete;
  const auto& files = manifest.files;
  std::vector<std::pair<std::string, std::string>> listed(files.begin(), files.end());
  std::vector<int> state(listed.size(), 0);  // 0 ok, 1 missing, 2 corrupt.
  core::ParallelFor(0, static_cast<int64_t>(listed.size()), 8, [&](int64_t b, int64_t e) {
    for (int64_t i = b; i < e; ++i) {
      const fs::path path = dir / listed[static_cast<size_t>(i)].first;
      if (!fs::is_regular_file(path)) {
        state[static_cast<size_t>(i)] = 1;
        continue;
      }
      try {
        if (core::Sha256HexOfFile(path) != listed[static_cast<size_t>(i)].second)
          state[static_cast<size_t>(i)] = 2;
      } catch (const core::Error&) {
        state[static_cast<size_t>(i)] = 2;  // Present but unreadable.
      }
    }
  });
  summary.files_checked = static_cast<int64_t>(listed.size());
  for (size_t i = 0; i < listed.size(); ++i) {
    if (state[i] == 1) summary.missing.push_back(listed[i].first);
    if (state[i] == 2) summary.corrupt.push_back(listed[i].first);
  }
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    const std::string relative = fs::relative(entry.path(), dir).generic_string();
    if (relative == kManifestFile || relative.starts_with(std::string(kBookkeepingFolder) + "/"))
      continue;
    if (files.count(relative) == 0) summary.extra.push_back(relative);
  }
  std::sort(summary.extra.begin(), summary.extra.end());
  return summary;
}

}  // namespace posebench::scenes
