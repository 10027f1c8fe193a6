// Small string helpers used to build messages and command lines: StrCat concatenates anything
// streamable, ShellQuote makes one shell word.
#pragma once

#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace posebench::core {

// Concatenates the arguments as an ostream would print them.
template <typename... Args>
std::string StrCat(const Args&... args) {
  std::ostringstream out;
  (out << ... << args);
  return out.str();
}

// Joins the items with `separator` between them.
template <typename Range>
std::string StrJoin(const Range& items, std::string_view separator) {
  std::ostringstream out;
  bool first = true;
  for (const auto& item : items) {
    if (!first) out << separator;
    out << item;
    first = false;
  }
  return out.str();
}

// Splits `text` at every `separator`; empty pieces are kept.
std::vector<std::string> StrSplit(std::string_view text, char separator);

// `text` as one POSIX shell word: in single quotes, each ' written as '\''.
std::string ShellQuote(std::string_view text);

}  // namespace posebench::core
