#include "scenes/generator_config.h"

#include <algorithm>

#include "core/strings.h"

namespace posebench::scenes {

void GeneratorConfig::Record(std::string_view key, core::Json value) {
  for (auto& [k, v] : values_) {
    if (k == key) {
      v = std::move(value);
      return;
    }
  }
  values_.emplace_back(std::string(key), std::move(value));
}

namespace {

// Ordered tree of the dotted keys.
struct Node {
  std::string name;
  const core::Json* value = nullptr;
  std::vector<Node> children;

  Node& Child(const std::string& child_name) {
    for (auto& child : children) {
      if (child.name == child_name) return child;
    }
    children.push_back(Node{child_name, nullptr, {}});
    return children.back();
  }
};

void Emit(const Node& node, int indent, std::string& out) {
  for (const auto& child : node.children) {
    out.append(static_cast<size_t>(indent), ' ');
    out += child.name;
    out += ':';
    if (child.value != nullptr && child.children.empty()) {
      out += ' ';
      // nlohmann's dump writes doubles with the shortest text that reads back exactly, strings as
      // JSON (YAML's double-quoted style) and arrays/objects as flow collections.
      out += child.value->dump();
      out += '\n';
    } else {
      out += '\n';
      Emit(child, indent + 2, out);
    }
  }
}

}  // namespace

std::string GeneratorConfig::ResolvedYaml() const {
  Node root;
  for (const auto& [key, value] : values_) {
    Node* node = &root;
    for (const auto& part : core::StrSplit(key, '.')) node = &node->Child(part);
    node->value = &value;
  }
  std::string out;
  Emit(root, 0, out);
  return out;
}

}  // namespace posebench::scenes
