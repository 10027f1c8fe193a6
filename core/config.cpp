#include "core/config.h"

#include <charconv>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <type_traits>

#include <yaml-cpp/yaml.h>

#include "core/file.h"
#include "core/internal/one_line.h"
#include "core/internal/value_type_name.h"

namespace posebench::core {
namespace internal {

enum class ReadMode { kLeaf, kRecurse };

struct ConfigState {
  std::string source_name;
  std::map<std::string, ReadMode> read_keys;
};

}  // namespace internal

namespace {

using internal::ReadMode;

// Keys, values and yaml-cpp's messages quote the file; keep the error on one line.
Error BadInput(std::string_view where, std::string_view what) {
  return Error::BadInput(internal::OneLine(where), internal::OneLine(what));
}

std::string LineOf(const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  if (mark.line < 0) return "";
  return StrCat(" (line ", mark.line + 1, ")");
}

const char* KindName(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Map:
      return "a mapping";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Null:
      return "empty";
    case YAML::NodeType::Scalar:
      return "a scalar";
    case YAML::NodeType::Undefined:
      return "undefined";
  }
  return "unknown";
}

// YAML aliases share nodes, so a small file can expand into a huge tree ("billion laughs": fuzzing
// found a 300-byte config that kept this walk busy for minutes, docs/fuzzing.md). Every reader
// walks the expanded tree, so the file is refused once the walk visits more nodes than any real
// config has, or nests deeper.
constexpr int64_t kMaxConfigNodes = 1'000'000;
constexpr int kMaxConfigDepth = 200;

void RejectDuplicateKeys(const YAML::Node& node, const std::string& source_name,
                         const std::string& path, int64_t& visited, int depth) {
  if (++visited > kMaxConfigNodes || depth > kMaxConfigDepth) {
    throw BadInput(
        StrCat(source_name, ": ", path.empty() ? "<top level>" : path),
        StrCat("the config expands to more than ", kMaxConfigNodes, " values or nests deeper than ",
               kMaxConfigDepth, " levels (YAML aliases?)"));
  }
  if (node.IsMap()) {
    std::set<std::string> seen;
    for (const auto& entry : node) {
      const std::string key = entry.first.IsScalar() ? entry.first.Scalar() : "?";
      const std::string full = path.empty() ? key : StrCat(path, ".", key);
      if (!entry.first.IsScalar()) {
        throw BadInput(StrCat(source_name, ": ", path.empty() ? "<top level>" : path),
                       StrCat("keys must be plain scalars", LineOf(entry.first)));
      }
      if (!seen.insert(key).second) {
        throw BadInput(StrCat(source_name, ": ", full),
                       StrCat("duplicate key", LineOf(entry.first)));
      }
      RejectDuplicateKeys(entry.second, source_name, full, visited, depth + 1);
    }
  } else if (node.IsSequence()) {
    for (size_t i = 0; i < node.size(); ++i) {
      RejectDuplicateKeys(node[i], source_name, StrCat(path, "[", i, "]"), visited, depth + 1);
    }
  }
}

template <typename T>
struct IsVector : std::false_type {};
template <typename T>
struct IsVector<std::vector<T>> : std::true_type {};

template <typename T>
T Convert(const YAML::Node& node, const std::string& where) {
  if constexpr (IsVector<T>::value) {
    if (!node.IsSequence()) {
      throw BadInput(where, StrCat("expected a list, got ", KindName(node), LineOf(node)));
    }
    T values;
    values.reserve(node.size());
    for (size_t i = 0; i < node.size(); ++i) {
      values.push_back(Convert<typename T::value_type>(node[i], StrCat(where, "[", i, "]")));
    }
    return values;
  } else {
    if (!node.IsScalar()) {
      throw BadInput(where, StrCat("expected ", internal::ValueTypeName<T>(), ", got ",
                                   KindName(node), LineOf(node)));
    }
    const std::string& text = node.Scalar();
    auto fail = [&]() -> Error {
      return BadInput(where, StrCat("expected ", internal::ValueTypeName<T>(), ", got '", text, "'",
                                    LineOf(node)));
    };
    if constexpr (std::is_same_v<T, std::string>) {
      return text;
    } else if constexpr (std::is_same_v<T, bool>) {
      bool value = false;
      if (!YAML::convert<bool>::decode(node, value)) throw fail();
      return value;
    } else if constexpr (std::is_integral_v<T>) {
      T value{};
      const char* begin = text.data();
      const char* end = text.data() + text.size();
      if (begin != end && *begin == '+') ++begin;
      const auto [ptr, ec] = std::from_chars(begin, end, value);
      if (ec != std::errc() || ptr != end || begin == end) throw fail();
      return value;
    } else {
      static_assert(std::is_floating_point_v<T>);
      T value{};
      if (!YAML::convert<T>::decode(node, value) || !std::isfinite(value)) throw fail();
      return value;
    }
  }
}

}  // namespace

ConfigNode::ConfigNode(std::shared_ptr<internal::ConfigState> state,
                       std::shared_ptr<YAML::Node> node, std::string path)
    : state_(std::move(state)), node_(std::move(node)), path_(std::move(path)) {}

std::string ConfigNode::FullKey(std::string_view key) const {
  return path_.empty() ? std::string(key) : StrCat(path_, ".", key);
}

std::string ConfigNode::Where(std::string_view key) const {
  return StrCat(state_->source_name, ": ",
                key.empty() ? (path_.empty() ? "<top level>" : path_) : FullKey(key));
}

std::shared_ptr<YAML::Node> ConfigNode::Lookup(std::string_view key, bool mark_read,
                                               bool recurse) const {
  const std::vector<std::string> parts = StrSplit(key, '.');
  YAML::Node current = *node_;
  std::string full = path_;
  for (size_t i = 0; i < parts.size(); ++i) {
    if (parts[i].empty()) throw Error::Internal(StrCat("config key '", key, "' has an empty part"));
    if (!current.IsDefined() || current.IsNull()) return nullptr;
    if (!current.IsMap()) {
      throw BadInput(StrCat(state_->source_name, ": ", full.empty() ? "<top level>" : full),
                     StrCat("expected a mapping, got ", KindName(current), LineOf(current)));
    }
    full = full.empty() ? parts[i] : StrCat(full, ".", parts[i]);
    const bool last = i + 1 == parts.size();
    YAML::Node next = static_cast<const YAML::Node&>(current)[parts[i]];
    if (!next.IsDefined()) return nullptr;
    if (mark_read) {
      auto& mode = state_->read_keys[full];
      if (!last || recurse) mode = ReadMode::kRecurse;
    }
    current.reset(next);
  }
  return std::make_shared<YAML::Node>(current);
}

template <typename T>
T ConfigNode::Get(std::string_view key, const T& default_value) const {
  const auto node = Lookup(key, /*mark_read=*/true, /*recurse=*/false);
  if (!node) return default_value;
  if (node->IsNull()) throw BadInput(Where(key), StrCat("has no value", LineOf(*node)));
  return Convert<T>(*node, Where(key));
}

template <typename T>
T ConfigNode::Required(std::string_view key) const {
  const auto node = Lookup(key, /*mark_read=*/true, /*recurse=*/false);
  if (!node) throw BadInput(Where(key), "required key is missing");
  if (node->IsNull()) throw BadInput(Where(key), StrCat("has no value", LineOf(*node)));
  return Convert<T>(*node, Where(key));
}

template <typename T>
T ConfigNode::GetInRange(std::string_view key, const T& default_value, const T& min_value,
                         const T& max_value) const {
  const T value = Get<T>(key, default_value);
  if (!(value >= min_value && value <= max_value)) {
    throw BadInput(Where(key),
                   StrCat("must be in [", min_value, ", ", max_value, "], got ", value));
  }
  return value;
}

std::string ConfigNode::GetChoice(std::string_view key, const std::string& default_value,
                                  const std::vector<std::string>& choices) const {
  std::string value = Get<std::string>(key, default_value);
  for (const auto& choice : choices) {
    if (value == choice) return value;
  }
  throw BadInput(Where(key),
                 StrCat("must be one of ", StrJoin(choices, ", "), "; got '", value, "'"));
}

bool ConfigNode::Has(std::string_view key) const {
  return Lookup(key, /*mark_read=*/false, /*recurse=*/false) != nullptr;
}

ConfigNode ConfigNode::Child(std::string_view key) const {
  auto node = Lookup(key, /*mark_read=*/true, /*recurse=*/true);
  if (!node || node->IsNull())
    return ConfigNode(state_, std::make_shared<YAML::Node>(YAML::NodeType::Map), FullKey(key));
  if (!node->IsMap()) {
    throw BadInput(Where(key), StrCat("expected a mapping, got ", KindName(*node), LineOf(*node)));
  }
  return ConfigNode(state_, node, FullKey(key));
}

std::vector<ConfigNode> ConfigNode::Sequence(std::string_view key) const {
  auto node = Lookup(key, /*mark_read=*/true, /*recurse=*/true);
  std::vector<ConfigNode> elements;
  if (!node || node->IsNull()) return elements;
  if (!node->IsSequence()) {
    throw BadInput(Where(key), StrCat("expected a list, got ", KindName(*node), LineOf(*node)));
  }
  for (size_t i = 0; i < node->size(); ++i) {
    elements.emplace_back(ConfigNode(state_, std::make_shared<YAML::Node>((*node)[i]),
                                     StrCat(FullKey(key), "[", i, "]")));
  }
  return elements;
}

std::vector<std::string> ConfigNode::Keys() const {
  std::vector<std::string> keys;
  if (node_->IsMap()) {
    for (const auto& entry : *node_) keys.push_back(entry.first.Scalar());
  }
  return keys;
}

void ConfigNode::RejectUnknownKeys() const {
  if (!node_->IsMap()) return;
  for (const auto& entry : *node_) {
    const std::string key = entry.first.Scalar();
    const std::string full = FullKey(key);
    const auto it = state_->read_keys.find(full);
    if (it == state_->read_keys.end()) {
      throw BadInput(Where(key), StrCat("unknown key", LineOf(entry.first)));
    }
    if (it->second != ReadMode::kRecurse) continue;
    if (entry.second.IsMap()) {
      ConfigNode(state_, std::make_shared<YAML::Node>(entry.second), full).RejectUnknownKeys();
    } else if (entry.second.IsSequence()) {
      for (size_t i = 0; i < entry.second.size(); ++i) {
        ConfigNode(state_, std::make_shared<YAML::Node>(entry.second[i]), StrCat(full, "[", i, "]"))
            .RejectUnknownKeys();
      }
    }
  }
}

ConfigNode ParseYamlConfig(std::string_view text, std::string_view source_name) {
  auto state = std::make_shared<internal::ConfigState>();
  state->source_name = std::string(source_name);
  YAML::Node root;
  try {
    root = YAML::Load(std::string(text));
  } catch (const YAML::Exception& e) {
    throw BadInput(source_name, StrCat("YAML syntax error at line ", e.mark.line + 1, ", column ",
                                       e.mark.column + 1, ": ", e.msg));
  }
  if (root.IsNull() || !root.IsDefined()) {
    root = YAML::Node(YAML::NodeType::Map);
  } else if (!root.IsMap()) {
    throw BadInput(source_name,
                   StrCat("expected a mapping of keys at the top level, got ", KindName(root)));
  }
  int64_t visited = 0;
  RejectDuplicateKeys(root, state->source_name, "", visited, 0);
  return ConfigNode(state, std::make_shared<YAML::Node>(root), "");
}

ConfigNode LoadYamlConfig(const std::filesystem::path& path) {
  return ParseYamlConfig(ReadFileToString(path), path.string());
}

// Explicit instantiations for the supported value types.
#define POSEBENCH_CONFIG_INSTANTIATE(T)                                                            \
  template T ConfigNode::Get<T>(std::string_view, const T&) const;                                 \
  template T ConfigNode::Required<T>(std::string_view) const;                                      \
  template std::vector<T> ConfigNode::Get<std::vector<T>>(std::string_view, const std::vector<T>&) \
      const;                                                                                       \
  template std::vector<T> ConfigNode::Required<std::vector<T>>(std::string_view) const;

POSEBENCH_CONFIG_INSTANTIATE(bool)
POSEBENCH_CONFIG_INSTANTIATE(int)
POSEBENCH_CONFIG_INSTANTIATE(int64_t)
POSEBENCH_CONFIG_INSTANTIATE(uint32_t)
POSEBENCH_CONFIG_INSTANTIATE(uint64_t)
POSEBENCH_CONFIG_INSTANTIATE(float)
POSEBENCH_CONFIG_INSTANTIATE(double)
POSEBENCH_CONFIG_INSTANTIATE(std::string)
#undef POSEBENCH_CONFIG_INSTANTIATE

template int ConfigNode::GetInRange<int>(std::string_view, const int&, const int&,
                                         const int&) const;
template int64_t ConfigNode::GetInRange<int64_t>(std::string_view, const int64_t&, const int64_t&,
                                                 const int64_t&) const;
template uint32_t ConfigNode::GetInRange<uint32_t>(std::string_view, const uint32_t&,
                                                   const uint32_t&, const uint32_t&) const;
template uint64_t ConfigNode::GetInRange<uint64_t>(std::string_view, const uint64_t&,
                                                   const uint64_t&, const uint64_t&) const;
template float ConfigNode::GetInRange<float>(std::string_view, const float&, const float&,
                                             const float&) const;
template double ConfigNode::GetInRange<double>(std::string_view, const double&, const double&,
                                               const double&) const;

}  // namespace posebench::core
