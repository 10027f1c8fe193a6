// Parameters read from a JSON object (a method's resolved parameters, as a model file keeps them)
// with core::ConfigNode's checks and messages, so JSON parameters are read directly instead of
// being printed as YAML and parsed again: dotted keys reach into objects, a value of the wrong
// type or out of range is a bad-input Error naming "<source>: <key>", and RejectUnknownKeys names
// the first key that was never read.
#pragma once

#include <set>
#include <string>
#include <string_view>

#include "core/json.h"

namespace posebench::core {

class JsonParams {
 public:
  // `params` must outlive the reader; null reads as an empty object (every key at its default).
  JsonParams(const Json& params, std::string_view source_name);

  // Supported T: bool, int, uint64_t, double and std::vector<double>. Integers must be JSON
  // integers; a double accepts any finite number.
  template <typename T>
  T Get(std::string_view key, const T& default_value) const;
  // Like Get, and the value must lie in [min_value, max_value] (NaN never does).
  template <typename T>
  T GetInRange(std::string_view key, const T& default_value, const T& min_value,
               const T& max_value) const;

  // "<source>: <key>", the prefix of every error about `key`.
  std::string Where(std::string_view key) const;
  // Throws a bad-input Error naming the first key (in key order) that no Get read.
  void RejectUnknownKeys() const;

 private:
  // The value at the dotted `key`, recorded as read; nullptr when absent.
  const Json* Lookup(std::string_view key) const;
  void RejectUnknownKeys(const Json& object, const std::string& path) const;

  const Json& params_;
  std::string source_name_;
  mutable std::set<std::string, std::less<>> read_;     // Keys read, dotted.
  mutable std::set<std::string, std::less<>> parents_;  // Objects on the way to a read key.
};

}  // namespace posebench::core
