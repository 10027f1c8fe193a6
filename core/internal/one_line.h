// Error messages quote text from the files they are about (keys, values, parser messages); a
// newline or control byte in that text would break posebench's one-line errors (core/error.h).
// OneLine escapes such bytes as \xNN; found by fuzzing (docs/fuzzing.md).
#pragma once

#include <string>
#include <string_view>

namespace posebench::core::internal {

inline std::string OneLine(std::string_view text) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) {
      out += "\\x";
      out += kHex[u >> 4];
      out += kHex[u & 15];
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace posebench::core::internal
