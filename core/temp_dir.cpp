#include "core/temp_dir.h"

#include <cstdlib>
#include <string>
#include <vector>

#include "core/error.h"

namespace posebench::core {

ScopedTempDir::ScopedTempDir(std::string_view prefix) {
  const std::string pattern =
      (std::filesystem::temp_directory_path() / StrCat(prefix, "-XXXXXX")).string();
  std::vector<char> buffer(pattern.begin(), pattern.end());
  buffer.push_back('\0');
  if (::mkdtemp(buffer.data()) == nullptr)
    throw Error::Internal(StrCat("cannot create a folder like ", pattern));
  path_ = buffer.data();
}

ScopedTempDir::~ScopedTempDir() {
  std::error_code ignored;
  std::filesystem::remove_all(path_, ignored);
}

}  // namespace posebench::core
