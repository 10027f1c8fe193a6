// One model file holding several forests and a JSON header, for the stereo methods' two stages
// (an orientation forest and one pose forest per cluster): magic "PBBUNDLE", bundle version, the
// header, each forest as a forest model file's bytes (forest/model_file.h, checksummed on its own)
// and a SHA-256 over everything before it. Reading refuses a damaged file, another method's model
// or another version with a one-line bad-input Error naming the file.
#pragma once

#include <filesystem>
#include <string_view>
#include <vector>

#include "core/json.h"
#include "forest/model_file.h"

namespace posebench::methods::internal {

inline constexpr uint32_t kModelBundleVersion = 1;

struct ModelBundle {
  core::Json header;  // Always holds "format" and "version".
  std::vector<forest::RawModel> forests;
};

// Writes `bundle` atomically.
void WriteModelBundle(const std::filesystem::path& path, const ModelBundle& bundle);
// Reads a bundle whose header's "format" is `format` (e.g. "posebench.stereo_grid", named as
// `method` in errors) and whose "version" is `version`.
ModelBundle ReadModelBundle(const std::filesystem::path& path, std::string_view format,
                            std::string_view method, int version);

}  // namespace posebench::methods::internal
