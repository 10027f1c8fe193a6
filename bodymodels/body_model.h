// A body: a rest mesh (vertex indices shared by every pose and shape of it) with its rig. The
// MakeHuman body is loaded from the Debian data and rigged once; the rig is cached in the user
// cache folder (cache.h) under a key of the mesh and the rig algorithm's version.
#pragma once

#include <filesystem>
#include <string>

#include "bodymodels/rig.h"
#include "core/mesh.h"

namespace posebench::bodymodels {

struct BodyModel {
  std::string name;
  core::TriangleMesh rest_mesh;  // Body frame of base_mesh.h.
  Rig rig;
};

struct BodyLoadOptions {
  bool use_cache = true;            // Read a cached rig when present and current.
  bool rebuild_rig = false;         // Ignore the cache and rebuild (then write it if use_cache).
  std::filesystem::path cache_dir;  // Empty: CacheDirectory().
};

struct BodyLoadSummary {
  bool rig_from_cache = false;
  std::filesystem::path rig_cache_file;
};

// Version of the auto-rig algorithm; part of every rig cache key.
inline constexpr uint64_t kRigAlgorithmVersion = 1;

// The MakeHuman body with its auto-rig (cached).
BodyModel LoadMakeHumanBody(const BodyLoadOptions& options = {},
                            BodyLoadSummary* summary = nullptr);

// Cache key of a rig built from this mesh.
uint64_t RigCacheKey(const core::TriangleMesh& mesh);

}  // namespace posebench::bodymodels
