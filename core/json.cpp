#include "core/json.h"

#include "core/error.h"
#include "core/file.h"
#include "core/internal/one_line.h"

namespace posebench::core {

Json ParseJson(std::string_view text, std::string_view source_name) {
  try {
    return Json::parse(text);
  } catch (const Json::exception& e) {
    // e.what() reads "[json.exception.parse_error.101] parse error at line 3, column 5: ...".
    // Not only parse_error: a number too large for a double is out_of_range.406 (found by
    // fuzzing, docs/fuzzing.md). The message quotes the file, so it is kept on one line.
    std::string message = internal::OneLine(e.what());
    const size_t bracket = message.find("] ");
    if (bracket != std::string::npos) message.erase(0, bracket + 2);
    throw Error::BadInput(source_name, message);
  }
}

Json ReadJsonFile(const std::filesystem::path& path) {
  return ParseJson(ReadFileToString(path), path.string());
}

void WriteJsonFile(const std::filesystem::path& path, const Json& json, int indent) {
  std::string text = json.dump(indent);
  text.push_back('\n');
  WriteFileAtomically(path, text);
}

}  // namespace posebench::core
