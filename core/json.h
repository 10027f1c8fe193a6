// JSON files (nlohmann::json): reading with errors that name the file and position, and atomic
// writing with a trailing newline.
#pragma once

#include <filesystem>

#include <nlohmann/json.hpp>

namespace posebench::core {

using Json = nlohmann::json;

// Parses the file; throws a bad-input Error "<file>: <parse error with line and column>".
Json ReadJsonFile(const std::filesystem::path& path);
// Parses text; errors name `source_name`.
Json ParseJson(std::string_view text, std::string_view source_name);
// Writes `json` (pretty-printed with `indent` spaces, or compact when indent < 0) atomically.
void WriteJsonFile(const std::filesystem::path& path, const Json& json, int indent = 2);

}  // namespace posebench::core
