// A fresh folder under the system temporary folder ($TMPDIR or /tmp), removed with its contents
// when the object goes out of scope. Used by tests and by scratch work.
#pragma once

#include <filesystem>
#include <string_view>

namespace posebench::core {

class ScopedTempDir {
 public:
  explicit ScopedTempDir(std::string_view prefix = "posebench");
  ~ScopedTempDir();
  ScopedTempDir(const ScopedTempDir&) = delete;
  ScopedTempDir& operator=(const ScopedTempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(std::string_view name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

}  // namespace posebench::core
