// Each sensor's options are listed once, in a specialisation of OptionTable next to the sensor's
// model; ReadOptions (the YAML reader of CreateSensor) and RecordOptions (Parameters(), recorded
// in meta.json and dataset manifests) both walk that list, so every key is spelt in one place.
#pragma once

#include <string>
#include <string_view>

#include "core/config.h"
#include "core/json.h"

namespace posebench::render::internal {

// Specialised for each sensor's Options struct:
//
//   template <> struct OptionTable<TofOptions> {
//     template <typename O, typename F>  // O: TofOptions or const TofOptions
//     static void ForEach(O& o, F&& f) {
//       f("pixel_shift_px", o.pixel_shift_px);  // key, member
//       ...
//     }
//   };
//
// An option that Parameters() records in another form passes RecordedAs as a third argument.
// Keys are listed in the order the YAML reader reads them; Parameters() is a JSON object, whose
// keys nlohmann::json keeps sorted whatever the order.
template <typename Options>
struct OptionTable;

// An option that Parameters() records under `key` as convert(value) instead of under its own key
// as its value (stereo's three_way is recorded as OpenCV's mode name).
template <typename T>
struct RecordedAs {
  std::string_view key;
  core::Json (*convert)(const T& value);
};

// The options that `config` sets, the others at their defaults. A value of the wrong type is a
// bad-input Error naming "<file>: <key>" (ConfigNode::Get); marks every listed key read, so that
// RejectUnknownKeys afterwards names only keys that are not options.
template <typename Options>
Options ReadOptions(const core::ConfigNode& config) {
  Options options;
  OptionTable<Options>::ForEach(options,
                                [&](std::string_view key, auto& member, const auto&... /*record*/) {
                                  member = config.Get(key, member);
                                });
  return options;
}

// Every option as Parameters() records it: key -> value (bool, integer or floating point as the
// member's type), or RecordedAs's key -> converted value.
template <typename Options>
core::Json RecordOptions(const Options& options) {
  core::Json json = core::Json::object();
  OptionTable<Options>::ForEach(
      options, [&](std::string_view key, const auto& value, const auto&... recorded_as) {
        if constexpr (sizeof...(recorded_as) == 0) {
          json[std::string(key)] = value;
        } else {
          ((json[std::string(recorded_as.key)] = recorded_as.convert(value)), ...);
        }
      });
  return json;
}

}  // namespace posebench::render::internal
