// ASCII lower-casing for file extensions and format names: mesh formats are chosen by
// extension in any case (".DAE", ".Ply"), and so are the input checks run before assimp.
#pragma once

#include <algorithm>
#include <cctype>
#include <string>

namespace posebench::core::internal {

inline std::string AsciiLowercase(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

}  // namespace posebench::core::internal
