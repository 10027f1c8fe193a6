// YAML configuration files whose reader refuses what it does not understand. A ConfigNode records
// every key the program reads; RejectUnknownKeys() then fails naming the first key that was never
// read, with its line, so a typo ("widht: 640") is an error instead of a silently ignored setting.
// Duplicate keys are refused when the file is loaded. Every error names "<file>: <key.path>".
//
//   ConfigNode config = LoadYamlConfig("scene.yaml");
//   int width = config.Get<int>("camera.width", 320);           // dotted paths reach into maps
//   double fx = config.Child("camera").Required<double>("fx");
//   double d = config.GetInRange<double>("distance_m", 3.0, 0.5, 50.0);
//   config.RejectUnknownKeys();                                  // after everything is read
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"

namespace YAML {
class Node;
}

namespace posebench::core {

namespace internal {
struct ConfigState;
}

class ConfigNode {
 public:
  // Supported T: bool, int, int64_t, uint32_t, uint64_t, float, double, std::string, and
  // std::vector of those.
  template <typename T>
  T Get(std::string_view key, const T& default_value) const;
  template <typename T>
  T Required(std::string_view key) const;
  // Like Get, and the value must lie in [min_value, max_value] (NaN never does).
  template <typename T>
  T GetInRange(std::string_view key, const T& default_value, const T& min_value,
               const T& max_value) const;
  // The value must be one of `choices`.
  std::string GetChoice(std::string_view key, const std::string& default_value,
                        const std::vector<std::string>& choices) const;

  bool Has(std::string_view key) const;
  // The map under `key`; an absent key gives an empty node whose Get calls return their defaults.
  ConfigNode Child(std::string_view key) const;
  // The elements of the sequence under `key` (empty when absent), each a node of its own.
  std::vector<ConfigNode> Sequence(std::string_view key) const;
  // Keys of this node's map, in file order.
  std::vector<std::string> Keys() const;

  // Throws a bad-input Error naming the first key (in file order) under this node that was never
  // read, recursing into children that were read with Child or Sequence.
  void RejectUnknownKeys() const;

  // Dotted path of this node from the root ("" for the root), e.g. "camera" or "objects[2]".
  const std::string& path() const { return path_; }
  // "<file>: <path.key>", the prefix of every error about `key`.
  std::string Where(std::string_view key) const;

 private:
  friend ConfigNode ParseYamlConfig(std::string_view, std::string_view);
  ConfigNode(std::shared_ptr<internal::ConfigState> state, std::shared_ptr<YAML::Node> node,
             std::string path);

  // The node at `key` (which may be dotted), marking it read; nullptr when absent.
  std::shared_ptr<YAML::Node> Lookup(std::string_view key, bool mark_read, bool recurse) const;
  std::string FullKey(std::string_view key) const;

  std::shared_ptr<internal::ConfigState> state_;
  std::shared_ptr<YAML::Node> node_;
  std::string path_;
};

// Loads and parses a YAML file; syntax errors and duplicate keys name the file and line.
ConfigNode LoadYamlConfig(const std::filesystem::path& path);
// Parses YAML text; errors name `source_name`.
ConfigNode ParseYamlConfig(std::string_view text, std::string_view source_name);

}  // namespace posebench::core
