#include "bodymodels/body_model.h"

#include <cstdio>

#include "bodymodels/base_mesh.h"
#include "bodymodels/cache.h"
#include "core/strings.h"

namespace posebench::bodymodels {

uint64_t RigCacheKey(const core::TriangleMesh& mesh) {
  return HashBytes(std::to_string(kRigAlgorithmVersion), HashMesh(mesh));
}

BodyModel LoadMakeHumanBody(const BodyLoadOptions& options, BodyLoadSummary* summary) {
  BodyModel body;
  body.name = "makehuman";
  body.rest_mesh = LoadMakeHumanMesh();
  const uint64_t key = RigCacheKey(body.rest_mesh);
  char hex[17];
  std::snprintf(hex, sizeof(hex), "%016llx", static_cast<unsigned long long>(key));
  const std::filesystem::path folder =
      options.cache_dir.empty() ? CacheDirectory() : options.cache_dir;
  const std::filesystem::path file = folder / core::StrCat("rig-makehuman-", hex, ".bin");
  BodyLoadSummary s;
  s.rig_cache_file = file;
  if (options.use_cache && !options.rebuild_rig) {
    if (const auto bytes = ReadCacheFile(file))
      s.rig_from_cache = DecodeRig(*bytes, key, body.rest_mesh.num_vertices(), body.rig);
  }
  if (!s.rig_from_cache) {
    body.rig = AutoRig(body.rest_mesh);
    if (options.use_cache) WriteCacheFile(file, EncodeRig(body.rig, key));
  }
  if (summary != nullptr) *summary = s;
  return body;
}

}  // namespace posebench::bodymodels
