// Input checks run around assimp: Debian's assimp 5.2.5 hangs, crashes or allocates without bound
// on some malformed files (found by fuzzing, docs/fuzzing.md), so LoadMesh refuses those files
// with a one-line bad-input Error before assimp reads them, and checks what assimp built before
// post-processing it. Every check reads the same GuardedFile, whose head is read once.
#pragma once

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

struct aiScene;

namespace posebench::core::internal {

// A mesh file as the input checks see it: opened once, its first kHeadBytes read once, more read
// on demand into the same buffer (a check that needs the whole file reads it once for all).
class GuardedFile {
 public:
  static constexpr size_t kHeadBytes = 4096;

  explicit GuardedFile(const std::filesystem::path& path);
  ~GuardedFile();
  GuardedFile(const GuardedFile&) = delete;
  GuardedFile& operator=(const GuardedFile&) = delete;

  // False when the file cannot be opened; the checks then leave it to assimp, which reports it.
  bool is_open() const { return file_ != nullptr; }
  const std::filesystem::path& path() const { return path_; }
  // The extension in lower case, with its dot (".dae"); empty when there is none.
  const std::string& extension() const { return extension_; }
  // The file's size in bytes, when the file system states it.
  std::optional<uintmax_t> size() const { return size_; }

  // The first min(n, file size) bytes, read on first need. Valid until the next Prefix call.
  std::string_view Prefix(size_t n);
  std::string_view Head() { return Prefix(kHeadBytes); }
  std::string_view All() { return Prefix(SIZE_MAX); }

 private:
  std::filesystem::path path_;
  std::string extension_;
  std::optional<uintmax_t> size_;
  std::FILE* file_ = nullptr;
  std::string bytes_;  // The first bytes_.size() bytes of the file.
  bool at_end_ = false;
};

// `size` (at most 4) bytes at bytes[pos] as a little-endian unsigned integer; the caller checks
// the range.
inline uint32_t ReadLe(std::string_view bytes, size_t pos, int size) {
  uint32_t value = 0;
  for (int i = size; i-- > 0;) value = (value << 8) | static_cast<uint8_t>(bytes[pos + i]);
  return value;
}

// Every check of `file` before assimp reads it: the PLY header, Collada documents
// (collada_guard.h), 3DS keyframe tracks, the binary glTF header and the glTF JSON. Throws a
// bad-input Error naming `where` (and the line or key) on the first problem.
void CheckAssimpInput(GuardedFile& file, const std::string& where);

// The scene assimp imported, before post-processing: its node tree (CheckNodeTree) and every
// face's indices.
void CheckImportedScene(const aiScene& scene, const std::string& where);

}  // namespace posebench::core::internal
