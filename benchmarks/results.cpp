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
  if (const auto date = json.find("date"); date != json.end()) {
    if (!date->is_string())
      throw core::Error::BadInput(core::StrCat(where, ": date"), "must be a string");
    results.date = date->get<std::string>();
  }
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
    if (const auto run = e.find("run"); run != e.end()) {
      if (!run->is_string())
        throw core::Error::BadInput(core::StrCat(entry_where, ".run"), "must be a string");
      entry.run = run->get<std::string>();
    }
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
    if (const auto curves = e.find("curves"); curves != e.end()) {
      if (!curves->is_object())
        throw core::Error::BadInput(core::StrCat(entry_where, ".curves"), "must be an object");
      for (const auto& [name, value] : curves->items())
        entry.curves[name] = CurveFromJson(value, core::StrCat(entry_where, ".curves.", name));
    }
    for (auto [key, member] :
         {std::pair{"split", &entry.split}, std::pair{"leakage", &entry.leakage},
          std::pair{"params", &entry.params}, std::pair{"inputs", &entry.inputs}}) {
      const auto it = e.find(key);
      if (it == e.end() || it->is_null()) continue;
      if (!it->is_object())
        throw core::Error::BadInput(core::StrCat(entry_where, ".", key), "must be an object");
      *member = *it;
    }
    results.entries.push_back(std::move(entry));
  }
  return results;
}

std::string EntryLabel(const ResultEntry& entry) {
  if (!entry.inputs.is_object() || entry.inputs.empty())
    return entry.run.empty() ? entry.method : core::StrCat(entry.method, " [", entry.run, "]");
  std::vector<std::string> upstream;
  for (const auto& [name, input] : entry.inputs.items())
    upstream.push_back(input.is_object() ? input.value("run", name) : name);
  return core::StrCat(entry.method, " \u2190 ", core::StrJoin(upstream, ", "));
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
    core::Json json = {{"task", entry.task},
                       {"method", entry.method},
                       {"dataset", entry.dataset},
                       {"metrics", metrics},
                       {"timings", timings}};
    if (!entry.curves.empty()) {
      core::Json curves = core::Json::object();
      for (const auto& [name, curve] : entry.curves) curves[name] = CurveToJson(curve);
      json["curves"] = curves;
    }
    if (!entry.split.is_null()) {
      json["split"] = entry.split;
      json["leakage"] = entry.leakage;  // null: no training set known.
    }
    if (!entry.params.is_null()) json["params"] = entry.params;
    if (!entry.run.empty()) json["run"] = entry.run;
    if (!entry.inputs.is_null()) json["inputs"] = entry.inputs;
    entries.push_back(std::move(json));
  }
  core::Json json = {{"suite", results.suite},
                     {"commit", results.commit},
                     {"machine", results.machine},
                     {"entries", entries}};
  if (!results.date.empty()) json["date"] = results.date;
  return json;
}

core::Json CurveToJson(const Curve& curve) {
  core::Json x = core::Json::array(), y = core::Json::array();
  for (double v : curve.x) x.push_back(NumberJson(v));
  for (double v : curve.y) y.push_back(NumberJson(v));
  core::Json json = {{"x_label", curve.x_label}, {"y_label", curve.y_label}, {"x", x}, {"y", y}};
  if (!curve.x_names.empty()) json["x_names"] = curve.x_names;
  return json;
}

Curve CurveFromJson(const core::Json& json, std::string_view where) {
  if (!json.is_object()) throw core::Error::BadInput(where, "must be an object");
  Curve curve;
  curve.x_label = StringMember(json, "x_label", where);
  curve.y_label = StringMember(json, "y_label", where);
  const auto numbers = [&](const char* key) {
    const core::Json& list = Member(json, key, where);
    if (!list.is_array())
      throw core::Error::BadInput(core::StrCat(where, ".", key), "must be a list");
    std::vector<double> values;
    for (const core::Json& v : list) {
      if (v.is_null()) {
        values.push_back(std::nan(""));
      } else if (v.is_number()) {
        values.push_back(v.get<double>());
      } else {
        throw core::Error::BadInput(core::StrCat(where, ".", key), "must hold numbers");
      }
    }
    return values;
  };
  curve.x = numbers("x");
  curve.y = numbers("y");
  if (curve.x.size() != curve.y.size())
    throw core::Error::BadInput(where, "x and y must have the same length");
  if (const auto names = json.find("x_names"); names != json.end()) {
    if (!names->is_array())
      throw core::Error::BadInput(core::StrCat(where, ".x_names"), "must be a list");
    for (const core::Json& n : *names) {
      if (!n.is_string())
        throw core::Error::BadInput(core::StrCat(where, ".x_names"), "must hold strings");
      curve.x_names.push_back(n.get<std::string>());
    }
  }
  return curve;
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
  if (name == "msJE" || contains("error") || contains("violation") ||
      (name.size() > 2 && name.substr(name.size() - 2) == "_m")) {
    return MetricDirection::kLowerIsBetter;
  }
  if (contains("acc") || name == "regularity" || starts("mAP") || starts("AP") ||
      contains("f_measure") || contains("precision") || contains("recall") || starts("add@") ||
      starts("adi@") || contains("5cm5deg")) {
    return MetricDirection::kHigherIsBetter;
  }
  return MetricDirection::kUnknown;
}

}  // namespace posebench::benchmarks
