#include "benchmarks/results.h"

#include <cmath>

#include "core/error.h"

namespace posebench::benchmarks {
namespace {

const core::Json& Member(const core::Json& object, const char* key, std::string_view where) {
  const auto it = object.find(key);
  if (it == object.end())
    throw core::Error::BadInput(where, core::StrCat("missing key '", key, "'"));
  return *it;
}

std::string StringMember(const core::Json& object, const char* key, std::string_view where) {
  const core::Json& value = Member(object, key, where);
  if (!value.is_string())
    throw core::Error::BadInput(core::StrCat(where, ".", key), "must be a string");
  return value.get<std::string>();
}

double NumberMember(const core::Json& object, const char* key, std::string_view where) {
  const core::Json& value = Member(object, key, where);
  if (value.is_null()) return std::nan("");  // NaN is written as null (JSON has no NaN).
  if (!value.is_number())
    throw core::Error::BadInput(core::StrCat(where, ".", key), "must be a number");
  return value.get<double>();
}

core::Json NumberJson(double value) {
  return std::isfinite(value) ? core::Json(value) : core::Json(nullptr);
}

}  // namespace

SuiteResults SuiteResultsFromJson(const core::Json& json, std::string_view where) {
  if (!json.is_object()) throw core::Error::BadInput(where, "results must be a JSON object");
  SuiteResults results;
  results.suite = StringMember(json, "suite", where);
  results.commit = StringMember(json, "commit", where);
  results.machine = Member(json, "machine", where);
  const core::Json& entries = Member(json, "entries", where);
  if (!entries.is_array())
    throw core::Error::BadInput(core::StrCat(where, ": entries"), "must be a list");
  for (size_t i = 0; i < entries.size(); ++i) {
    const std::string entry_where = core::StrCat(where, ": entries[", i, "]");
    const core::Json& e = entries[i];
    if (!e.is_object()) throw core::Error::BadInput(entry_where, "must be an object");
    ResultEntry entry;
    entry.task = StringMember(e, "task", entry_where);
    entry.method = StringMember(e, "method", entry_where);
    entry.dataset = StringMember(e, "dataset", entry_where);
    const core::Json& metrics = Member(e, "metrics", entry_where);
    if (!metrics.is_object())
      throw core::Error::BadInput(core::StrCat(entry_where, ".metrics"), "must be an object");
    for (const auto& [name, value] : metrics.items()) {
      const std::string metric_where = core::StrCat(entry_where, ".metrics.", name);
      if (!value.is_object())
        throw core::Error::BadInput(metric_where, "must be {value, ci_low, ci_high}");
      entry.metrics[name] = {NumberMember(value, "value", metric_where),
                             NumberMember(value, "ci_low", metric_where),
                             NumberMember(value, "ci_high", metric_where)};
    }
    if (const auto timings = e.find("timings"); timings != e.end() && timings->is_object()) {
      for (const auto& [name, value] : timings->items()) {
        if (value.is_number()) entry.timings_s[name] = value.get<double>();
      }
    }
    results.entries.push_back(std::move(entry));
  }
  return results;
}

SuiteResults ReadSuiteResults(const std::filesystem::path& path) {
  return SuiteResultsFromJson(core::ReadJsonFile(path), path.string());
}

core::Json SuiteResultsToJson(const SuiteResults& results) {
  core::Json entries = core::Json::array();
  for (const auto& entry : results.entries) {
    core::Json metrics = core::Json::object();
    for (const auto& [name, estimate] : entry.metrics) {
      metrics[name] = {{"value", NumberJson(estimate.value)},
                       {"ci_low", NumberJson(estimate.ci_low)},
                       {"ci_high", NumberJson(estimate.ci_high)}};
    }
    core::Json timings = core::Json::object();
    for (const auto& [name, seconds] : entry.timings_s) timings[name] = seconds;
    entries.push_back({{"task", entry.task},
                       {"method", entry.method},
                       {"dataset", entry.dataset},
                       {"metrics", metrics},
                       {"timings", timings}});
  }
  return {{"suite", results.suite},
          {"commit", results.commit},
          {"machine", results.machine},
          {"entries", entries}};
}

void WriteSuiteResults(const std::filesystem::path& path, const SuiteResults& results) {
  core::WriteJsonFile(path, SuiteResultsToJson(results));
}

MetricDirection DirectionOf(std::string_view name) {
  const auto starts = [&](std::string_view prefix) {
    return name.substr(0, prefix.size()) == prefix;
  };
  const auto contains = [&](std::string_view part) {
    return name.find(part) != std::string_view::npos;
  };
  if (name == "msJE" || contains("error") ||
      (name.size() > 2 && name.substr(name.size() - 2) == "_m")) {
    return MetricDirection::kLowerIsBetter;
  }
  if (contains("acc") || starts("mAP") || starts("AP") || contains("f_measure") ||
      contains("precision") || contains("recall") || starts("add@") || starts("adi@") ||
      contains("5cm5deg")) {
    return MetricDirection::kHigherIsBetter;
  }
  return MetricDirection::kUnknown;
}

}  // namespace posebench::benchmarks
