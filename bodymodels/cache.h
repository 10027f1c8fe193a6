// The user cache of derived body data (rigs, geodesic kernels): files keyed by a 64-bit hash of
// their inputs and the algorithm version, so a stale file is never used. Never inside the source
// tree: $POSEBENCH_CACHE_DIR, else $XDG_CACHE_HOME/posebench, else $HOME/.cache/posebench.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "core/mesh.h"

namespace posebench::bodymodels {

std::filesystem::path CacheDirectory();

// FNV-1a 64 of bytes, chained from `seed`.
uint64_t HashBytes(std::string_view bytes, uint64_t seed = 0xcbf29ce484222325ull);
// Hash of a mesh's positions and triangles (their bytes).
uint64_t HashMesh(const core::TriangleMesh& mesh);

// The cached file's bytes, if present.
std::optional<std::string> ReadCacheFile(const std::filesystem::path& path);
// Writes atomically, creating the folder.
void WriteCacheFile(const std::filesystem::path& path, std::string_view bytes);

// Binary little-endian writer/reader helpers for cache files.
class ByteWriter {
 public:
  template <typename T>
  void Put(const T& value) {
    bytes_.append(reinterpret_cast<const char*>(&value), sizeof(T));
  }
  void PutBytes(const void* data, size_t size) {
    bytes_.append(static_cast<const char*>(data), size);
  }
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

class ByteReader {
 public:
  explicit ByteReader(const std::string& bytes) : bytes_(bytes) {}
  template <typename T>
  bool Get(T& value) {
    return GetBytes(&value, sizeof(T));
  }
  bool GetBytes(void* data, size_t size);
  bool AtEnd() const { return offset_ == bytes_.size(); }

 private:
  const std::string& bytes_;
  size_t offset_ = 0;
};

}  // namespace posebench::bodymodels
