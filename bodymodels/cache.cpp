#include "bodymodels/cache.h"

#include <cstdlib>
#include <cstring>

#include "core/error.h"
#include "core/file.h"

namespace posebench::bodymodels {

std::filesystem::path CacheDirectory() {
  if (const char* dir = std::getenv("POSEBENCH_CACHE_DIR"); dir != nullptr && *dir != '\0')
    return dir;
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg != nullptr && *xdg != '\0')
    return std::filesystem::path(xdg) / "posebench";
  if (const char* home = std::getenv("HOME"); home != nullptr && *home != '\0')
    return std::filesystem::path(home) / ".cache" / "posebench";
  throw core::Error::BadInput("POSEBENCH_CACHE_DIR",
                              "no cache folder: set POSEBENCH_CACHE_DIR, XDG_CACHE_HOME or HOME");
}

uint64_t HashBytes(std::string_view bytes, uint64_t seed) {
  uint64_t h = seed;
  for (char c : bytes) {
    h ^= static_cast<uint8_t>(c);
    h *= 0x100000001b3ull;
  }
  return h;
}

uint64_t HashMesh(const core::TriangleMesh& mesh) {
  uint64_t h = HashBytes(std::string_view(reinterpret_cast<const char*>(mesh.positions.data()),
                                          mesh.positions.size() * sizeof(Eigen::Vector3f)));
  return HashBytes(std::string_view(reinterpret_cast<const char*>(mesh.triangles.data()),
                                    mesh.triangles.size() * sizeof(core::TriangleMesh::Triangle)),
                   h);
}

std::optional<std::string> ReadCacheFile(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return std::nullopt;
  return core::ReadFileToString(path);
}

void WriteCacheFile(const std::filesystem::path& path, std::string_view bytes) {
  std::filesystem::create_directories(path.parent_path());
  core::WriteFileAtomically(path, bytes);
}

bool ByteReader::GetBytes(void* data, size_t size) {
  if (bytes_.size() - offset_ < size) return false;
  std::memcpy(data, bytes_.data() + offset_, size);
  offset_ += size;
  return true;
}

}  // namespace posebench::bodymodels
