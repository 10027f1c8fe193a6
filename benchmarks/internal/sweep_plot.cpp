#include "benchmarks/internal/sweep_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>
#include <utility>

#include "benchmarks/internal/report_text.h"
#include "benchmarks/tasks.h"
#include "core/strings.h"

namespace posebench::benchmarks::internal {
namespace {

bool IsNumber(const core::Json& value) {
  return value.is_number() && !value.is_boolean();
}

// The shortest round form of a parameter value ("0.01", "16", "1e+03"), for ticks and labels.
std::string Short(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%g", value);
  return buffer;
}

// EntryLabel without a named run's id: the id tells points of a sweep apart, not its lines.
std::string SeriesLabel(const ResultEntry& e) {
  ResultEntry unnamed = e;
  unnamed.run.clear();
  return EntryLabel(unnamed);
}

struct Bucket {
  std::string task, dataset, key, label;
  core::Json fixed;  // The parameters other than `key`.
  SweepSeries series;
  const ResultEntry* first = nullptr;  // Its entry listed first in the results.
};

// Series of one (task, dataset, method, inputs) group: for each numeric key, the entries bucketed
// by all their other parameters; a bucket with enough distinct values of the key is a series.
void GroupSeries(const std::vector<const ResultEntry*>& group, std::vector<Bucket>& out) {
  std::set<std::string> keys;
  for (const ResultEntry* e : group)
    for (const auto& [key, value] : e->params.items())
      if (IsNumber(value)) keys.insert(key);
  for (const std::string& key : keys) {
    std::map<std::string, std::pair<core::Json, std::vector<const ResultEntry*>>> buckets;
    std::vector<std::string> order;
    for (const ResultEntry* e : group) {
      const auto it = e->params.find(key);
      if (it == e->params.end() || !IsNumber(*it)) continue;
      core::Json fixed = e->params;
      fixed.erase(key);
      const std::string id = fixed.dump();
      if (!buckets.contains(id)) order.push_back(id);
      auto& bucket = buckets[id];
      bucket.first = std::move(fixed);
      bucket.second.push_back(e);
    }
    for (const std::string& id : order) {
      std::vector<std::pair<double, const ResultEntry*>> points;
      const auto& [fixed, entries] = buckets.at(id);
      for (const ResultEntry* e : entries) {
        const double x = e->params.at(key).get<double>();
        const bool seen =
            std::any_of(points.begin(), points.end(), [&](const auto& p) { return p.first == x; });
        if (!seen && std::isfinite(x)) points.emplace_back(x, e);
      }
      if (points.size() < kMinSweepPoints) continue;
      std::stable_sort(points.begin(), points.end(),
                       [](const auto& a, const auto& b) { return a.first < b.first; });
      Bucket bucket{
          group.front()->task, group.front()->dataset, key, SeriesLabel(*group.front()), fixed, {},
          entries.front()};
      for (const auto& [x, e] : points) {
        bucket.series.x.push_back(x);
        bucket.series.entries.push_back(e);
      }
      out.push_back(std::move(bucket));
    }
  }
}

// The fixed parameters whose values differ between `a` and any of `others` ("clusters=16").
std::string Distinguishing(const core::Json& a, const std::vector<const core::Json*>& others) {
  std::vector<std::string> parts;
  for (const auto& [key, value] : a.items()) {
    const bool differs = std::any_of(others.begin(), others.end(), [&](const core::Json* o) {
      return !o->contains(key) || o->at(key) != value;
    });
    if (differs)
      parts.push_back(
          core::StrCat(key, "=", IsNumber(value) ? Short(value.get<double>()) : value.dump()));
  }
  return core::StrJoin(parts, ", ");
}

const metrics::Estimate* Find(const ResultEntry& e, const std::string& metric) {
  const auto it = e.metrics.find(metric);
  return it == e.metrics.end() ? nullptr : &it->second;
}

}  // namespace

std::string SvgOpening(double w, double h, double left, const std::string& title) {
  std::ostringstream svg;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << w << "\" height=\"" << h
      << "\" viewBox=\"0 0 " << w << " " << h << "\" role=\"img\">\n";
  svg << "<title>" << EscapeHtml(title) << "</title>\n";
  svg << "<rect x=\"0\" y=\"0\" width=\"" << w << "\" height=\"" << h << "\" fill=\"#fff\"/>\n";
  svg << "<text x=\"" << left << "\" y=\"18\" font-size=\"14\" font-weight=\"bold\">"
      << EscapeHtml(title) << "</text>\n";
  return svg.str();
}

const char* SeriesColour(size_t k) {
  constexpr const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                                      "#9467bd", "#8c564b", "#e377c2", "#17becf"};
  return kColours[k % std::size(kColours)];
}

std::vector<Sweep> FindSweeps(const SuiteResults& results) {
  // Groups in the order of their first entries; the inputs are part of a group's identity (a
  // corrector on one estimator's output is not a point of its sweep on another's).
  std::vector<std::vector<const ResultEntry*>> groups;
  std::map<std::string, size_t> group_of;
  for (const ResultEntry& e : results.entries) {
    if (!e.params.is_object()) continue;
    const std::string id = core::Json::array({e.task, e.dataset, e.method, e.inputs}).dump();
    const auto [it, added] = group_of.emplace(id, groups.size());
    if (added) groups.emplace_back();
    groups[it->second].push_back(&e);
  }
  std::vector<Bucket> buckets;
  for (const auto& group : groups) GroupSeries(group, buckets);
  // Series of one task, test set and key share a plot, in the order of their first entries.
  std::stable_sort(buckets.begin(), buckets.end(),
                   [](const Bucket& a, const Bucket& b) { return a.first < b.first; });
  std::vector<Sweep> sweeps;
  std::vector<std::vector<const Bucket*>> members;
  for (const Bucket& b : buckets) {
    auto it = std::find_if(sweeps.begin(), sweeps.end(), [&](const Sweep& s) {
      return s.task == b.task && s.dataset == b.dataset && s.key == b.key;
    });
    if (it == sweeps.end()) {
      sweeps.push_back({b.task, b.dataset, b.key, {}});
      members.emplace_back();
      it = sweeps.end() - 1;
    }
    members[static_cast<size_t>(it - sweeps.begin())].push_back(&b);
  }
  for (size_t s = 0; s < sweeps.size(); ++s) {
    for (const Bucket* b : members[s]) {
      std::vector<const core::Json*> namesakes;
      for (const Bucket* o : members[s])
        if (o != b && o->label == b->label) namesakes.push_back(&o->fixed);
      SweepSeries series = b->series;
      series.label = namesakes.empty()
                         ? b->label
                         : core::StrCat(b->label, " (", Distinguishing(b->fixed, namesakes), ")");
      sweeps[s].series.push_back(std::move(series));
    }
  }
  return sweeps;
}

std::vector<std::string> SweepMetrics(const Sweep& sweep) {
  std::set<std::string> present;
  for (const SweepSeries& series : sweep.series)
    for (const ResultEntry* e : series.entries)
      for (const auto& [name, estimate] : e->metrics) present.insert(name);
  const auto& tasks = Tasks();
  if (std::find(tasks.begin(), tasks.end(), sweep.task) == tasks.end())
    return {present.begin(), present.end()};
  std::vector<std::string> metrics;
  for (const std::string& name : TaskMetricNames(sweep.task))
    if (present.contains(name)) metrics.push_back(name);
  return metrics;
}

std::string SweepSvg(const Sweep& sweep, const std::string& metric) {
  double x_min = sweep.series.front().x.front(), x_max = x_min;
  double y_min = 0.0, y_max = 0.0;
  bool any_y = false;
  for (const SweepSeries& series : sweep.series) {
    x_min = std::min(x_min, series.x.front());
    x_max = std::max(x_max, series.x.back());
    for (const ResultEntry* e : series.entries) {
      const metrics::Estimate* m = Find(*e, metric);
      if (m == nullptr) continue;
      for (const double y : {m->value, m->ci_low, m->ci_high}) {
        if (!std::isfinite(y)) continue;
        y_min = any_y ? std::min(y_min, y) : y;
        y_max = any_y ? std::max(y_max, y) : y;
        any_y = true;
      }
    }
  }
  if (!any_y) return "";
  const double pad =
      y_max > y_min ? 0.05 * (y_max - y_min) : std::max(1e-3, 0.05 * std::abs(y_min));
  y_min -= pad;
  y_max += pad;
  const bool log_x = x_min > 0.0 && x_max >= 100.0 * x_min;
  const auto sx = [&](double x) { return log_x ? std::log10(x) : x; };
  const double s_min = sx(x_min), s_span = std::max(sx(x_max) - s_min, 1e-12);

  const size_t lines = sweep.series.size();
  const double w = 520, left = 64, right = 24, top = 30, ph = 220, pw = w - left - right;
  const double h = top + ph + 44 + 16.0 * static_cast<double>(lines);
  // Points sit 5% inside the frame, so that end markers and error bars are not cut.
  const auto px = [&](double x) { return left + pw * (0.05 + 0.9 * (sx(x) - s_min) / s_span); };
  const auto py = [&](double y) { return top + ph - (y - y_min) / (y_max - y_min) * ph; };
  const auto f = [](double v) { return FormatNumber(v, 1); };

  const std::string title = core::StrCat(metric, " against ", sweep.key);
  std::ostringstream svg;
  svg << SvgOpening(w, h, left, title);
  for (int k = 0; k <= 4; ++k) {
    const double y = y_min + (y_max - y_min) * k / 4.0;
    svg << "<line x1=\"" << left << "\" x2=\"" << left + pw << "\" y1=\"" << f(py(y)) << "\" y2=\""
        << f(py(y)) << "\" stroke=\"#ddd\"/>\n";
    svg << "<text x=\"" << left - 6 << "\" y=\"" << f(py(y) + 4)
        << "\" font-size=\"11\" text-anchor=\"end\">" << FormatNumber(y, 3) << "</text>\n";
  }
  svg << "<rect x=\"" << left << "\" y=\"" << top << "\" width=\"" << pw << "\" height=\"" << ph
      << "\" fill=\"none\" stroke=\"#333\"/>\n";
  // x ticks at the swept values themselves: a sweep has few, and they are what was run.
  std::set<double> ticks;
  for (const SweepSeries& series : sweep.series) ticks.insert(series.x.begin(), series.x.end());
  for (const double x : ticks)
    svg << "<text x=\"" << f(px(x)) << "\" y=\"" << top + ph + 16
        << "\" font-size=\"11\" text-anchor=\"middle\">" << Short(x) << "</text>\n";
  svg << "<text x=\"" << left + pw / 2 << "\" y=\"" << top + ph + 34
      << "\" font-size=\"12\" text-anchor=\"middle\">" << EscapeHtml(sweep.key)
      << (log_x ? " (log scale)" : "") << "</text>\n";
  for (size_t k = 0; k < lines; ++k) {
    const SweepSeries& series = sweep.series[k];
    const char* colour = SeriesColour(k);
    // Lines are shifted 3 px apart sideways, so that intervals at one value do not hide each other.
    const double dodge = 3.0 * (static_cast<double>(k) - 0.5 * static_cast<double>(lines - 1));
    std::ostringstream points;
    for (size_t i = 0; i < series.x.size(); ++i) {
      const metrics::Estimate* m = Find(*series.entries[i], metric);
      if (m == nullptr || !std::isfinite(m->value)) continue;
      const double x = px(series.x[i]) + dodge;
      const std::string cx = f(x), cy = f(py(m->value));
      points << cx << "," << cy << " ";
      if (std::isfinite(m->ci_low) && std::isfinite(m->ci_high) && m->ci_high > m->ci_low) {
        const std::string lo = f(py(m->ci_low)), hi = f(py(m->ci_high));
        svg << "<path d=\"M" << cx << " " << lo << "V" << hi << "M" << f(x - 4) << " " << lo
            << "h8M" << f(x - 4) << " " << hi << "h8\" stroke=\"" << colour
            << "\" fill=\"none\"/>\n";
      }
      svg << "<circle cx=\"" << cx << "\" cy=\"" << cy << "\" r=\"3\" fill=\"" << colour
          << "\"><title>" << EscapeHtml(series.label) << ", " << EscapeHtml(sweep.key) << " "
          << Short(series.x[i]) << ": " << EscapeHtml(FormatEstimate(*m)) << "</title></circle>\n";
    }
    svg << "<polyline fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"2\" points=\""
        << points.str() << "\"/>\n";
    const double ly = top + ph + 52 + 16.0 * static_cast<double>(k);
    svg << "<rect x=\"" << left << "\" y=\"" << ly - 9 << "\" width=\"12\" height=\"12\" fill=\""
        << colour << "\"/>\n";
    svg << "<text x=\"" << left + 18 << "\" y=\"" << ly + 1 << "\" font-size=\"11\">"
        << EscapeHtml(series.label) << "</text>\n";
  }
  svg << "</svg>\n";
  return svg.str();
}

std::string SweepMarkdown(const Sweep& sweep) {
  const std::vector<std::string> metrics = SweepMetrics(sweep);
  std::ostringstream md;
  md << "| method | " << sweep.key << " |";
  for (const std::string& m : metrics) md << " " << m << " |";
  md << "\n|---|---|";
  for (size_t i = 0; i < metrics.size(); ++i) md << "---|";
  md << "\n";
  for (const SweepSeries& series : sweep.series)
    for (size_t i = 0; i < series.x.size(); ++i) {
      md << "| " << series.label << " | " << Short(series.x[i]) << " |";
      for (const std::string& m : metrics) {
        const metrics::Estimate* e = Find(*series.entries[i], m);
        md << " " << (e == nullptr ? "" : FormatEstimate(*e)) << " |";
      }
      md << "\n";
    }
  return md.str();
}

}  // namespace posebench::benchmarks::internal
