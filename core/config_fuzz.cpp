// Fuzz target: YAML configs (core/config.h). The text is parsed, then the keys are read the ways a
// config reader reads them (scalars of each supported type, lists, ranges, choices, children and
// sequences, recursively), and unknown keys are checked. Seeds: the repository's YAML configs
// (docs/fuzzing.md).
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/config.h"
#include "core/internal/fuzz_target.h"

namespace {

namespace core = posebench::core;

// Every read of a wrongly typed value must be a bad-input Error, so each is checked on its own.
// Exceptions are slow under the sanitizers: each key gets one typed read, chosen from its name and
// position so that the corpus covers every type, then Child and Sequence.
void Walk(const core::ConfigNode& node, int depth) {
  if (depth > 8) return;
  const std::vector<std::string> keys = node.Keys();
  for (size_t i = 0; i < keys.size() && i < 32; ++i) {
    const std::string& key = keys[i];
    // Program code reads fixed key names, in which a dot separates levels; a file key that holds a
    // dot is only ever reported (as unknown), never looked up.
    if (key.empty() || key.find('.') != std::string::npos) continue;
    const size_t pick = (i + static_cast<size_t>(depth) + key.size()) % 14;
    core::internal::ExpectSuccessOrBadInput([&] {
      switch (pick) {
        case 0:
          node.Get<bool>(key, false);
          break;
        case 1:
          node.Get<int>(key, 0);
          break;
        case 2:
          node.Get<int64_t>(key, 0);
          break;
        case 3:
          node.Get<uint32_t>(key, 0u);
          break;
        case 4:
          node.Get<uint64_t>(key, 0u);
          break;
        case 5:
          node.Get<float>(key, 0.0f);
          break;
        case 6:
          node.Get<double>(key, 0.0);
          break;
        case 7:
          node.Get<std::string>(key, "");
          break;
        case 8:
          node.Get<std::vector<double>>(key, {});
          break;
        case 9:
          node.Get<std::vector<int>>(key, {});
          break;
        case 10:
          node.Get<std::vector<std::string>>(key, {});
          break;
        case 11:
          node.GetInRange<double>(key, 1.0, 0.0, 10.0);
          break;
        case 12:
          node.GetChoice(key, "a", {"a", "b", "embree"});
          break;
        default:
          node.Required<std::string>(key);
          break;
      }
    });
    core::internal::ExpectSuccessOrBadInput([&] { Walk(node.Child(key), depth + 1); });
    core::internal::ExpectSuccessOrBadInput([&] {
      for (const core::ConfigNode& element : node.Sequence(key)) Walk(element, depth + 1);
    });
  }
  core::internal::ExpectSuccessOrBadInput([&] { node.Get<double>("camera.fx", 1.0); });
  core::internal::ExpectSuccessOrBadInput([&] { node.RejectUnknownKeys(); });
}

}  // namespace

POSEBENCH_FUZZ_TARGET(config_fuzz, data) {
  const std::string_view text(reinterpret_cast<const char*>(data.data()), data.size());
  core::internal::ExpectSuccessOrBadInput([&] {
    core::ConfigNode root = core::ParseYamlConfig(text, "fuzz.yaml");
    core::internal::ExpectSuccessOrBadInput([&] { root.RejectUnknownKeys(); });
    Walk(root, 0);
  });
}
