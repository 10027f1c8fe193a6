// Reading a dataset config so that the dataset records exactly what produced it. GeneratorConfig
// wraps core's ConfigNode (unknown keys refused, values range-checked, errors naming
// "<file>: <key>") and remembers every parameter it hands out, defaults included, in the order
// read; ResolvedYaml() writes them back as the dataset's config.yaml. Two runs with the same
// resolved config and seed produce byte-identical datasets.
//
//   GeneratorConfig config(core::LoadYamlConfig("scenes/configs/human_depth_quick.yaml"));
//   const int width = config.GetInRange<int>("camera.width", 320, 16, 8192);
//   const auto sensor = config.GetChoice("sensor.model", "kinect_v1", {"ideal", "kinect_v1"});
//   config.Record("sensor.parameters", sensor_object->Parameters());  // read elsewhere
//   config.RejectUnknownKeys();
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/config.h"
#include "core/json.h"

namespace posebench::scenes {

class GeneratorConfig {
 public:
  explicit GeneratorConfig(core::ConfigNode root) : root_(std::move(root)) {}

  template <typename T>
  T Get(std::string_view key, const T& default_value) {
    T value = root_.Get<T>(key, default_value);
    Record(key, core::Json(value));
    return value;
  }
  template <typename T>
  T Required(std::string_view key) {
    T value = root_.Required<T>(key);
    Record(key, core::Json(value));
    return value;
  }
  template <typename T>
  T GetInRange(std::string_view key, const T& default_value, const T& min_value,
               const T& max_value) {
    T value = root_.GetInRange<T>(key, default_value, min_value, max_value);
    Record(key, core::Json(value));
    return value;
  }
  std::string GetChoice(std::string_view key, const std::string& default_value,
                        const std::vector<std::string>& choices) {
    std::string value = root_.GetChoice(key, default_value, choices);
    Record(key, core::Json(value));
    return value;
  }

  // The underlying node, for readers that take one (render::CreateSensor); Record what they read.
  const core::ConfigNode& node() const { return root_; }
  // Records a value under a dotted key; a later Record of the same key replaces the value.
  void Record(std::string_view key, core::Json value);
  // "<file>: <key>", for errors about a value that passed the type and range checks.
  std::string Where(std::string_view key) const { return root_.Where(key); }

  // Throws a bad-input Error naming the first key of the file that was never read.
  void RejectUnknownKeys() const { root_.RejectUnknownKeys(); }

  // The recorded parameters as YAML: nested maps from the dotted keys, in the order first
  // recorded; numbers written so that they read back to the same value; other values as JSON
  // flow (valid YAML).
  std::string ResolvedYaml() const;

 private:
  core::ConfigNode root_;
  std::vector<std::pair<std::string, core::Json>> values_;
};

}  // namespace posebench::scenes
