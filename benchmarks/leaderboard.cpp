#include "benchmarks/leaderboard.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>

#include "benchmarks/internal/report_text.h"
#include "benchmarks/internal/sweep_plot.h"
#include "benchmarks/split.h"
#include "core/file.h"
#include "core/strings.h"

namespace posebench::benchmarks {
namespace {

// Published figures shown beside our numbers, for context only (different data and scale).
struct PaperFigure {
  const char* method;
  const char* text;
};
constexpr PaperFigure kPaperFigures[] = {
    {"shotton_parts",
     "Shotton et al. 2011 report mAP of about 0.73 at 0.1 m on their synthetic test set "
     "(3 trees of depth 20 trained on hundreds of thousands of images; a figure from that paper, "
     "which is not one of the four this project reproduces). Our training scale is tiny in "
     "comparison. Correspondences: the MSIG paper "
     "(Fig. 8) plots the correspondence accuracy of PARTS and MSIG forests of depth 17-20 trained "
     "on "
     "5,000 images per tree; its text gives no values, only that errors below 0.15 m are useful "
     "and MSIG is consistently more accurate. Ours come from part probabilities through part "
     "medoids (docs/methods.md), a weaker route than the paper's leaf modes."},
    {"mean_pose",
     "Baseline without appearance: a lower bound. The pose-correction paper's weakest baseline "
     "(nearest neighbour) has msJE 2.07 m on its own data."},
};

using internal::EscapeHtml;

std::string Format(double v, int digits = 3) {
  return internal::FormatNumber(v, digits);
}

std::vector<std::string> Tasks(const SuiteResults& results) {
  std::vector<std::string> tasks;
  for (const auto& e : results.entries)
    if (std::find(tasks.begin(), tasks.end(), e.task) == tasks.end()) tasks.push_back(e.task);
  return tasks;
}

std::vector<std::string> MetricNames(const SuiteResults& results, const std::string& task) {
  std::set<std::string> names;
  for (const auto& e : results.entries)
    if (e.task == task)
      for (const auto& [name, value] : e.metrics) names.insert(name);
  return {names.begin(), names.end()};
}

std::vector<std::string> TimingNames(const SuiteResults& results, const std::string& task) {
  std::set<std::string> names;
  for (const auto& e : results.entries)
    if (e.task == task)
      for (const auto& [name, value] : e.timings_s) names.insert(name);
  return {names.begin(), names.end()};
}

std::string Cell(const ResultEntry& e, const std::string& metric) {
  const auto it = e.metrics.find(metric);
  if (it == e.metrics.end()) return "";
  return internal::FormatEstimate(it->second);
}

std::string Timing(const ResultEntry& e, const std::string& name) {
  const auto it = e.timings_s.find(name);
  return it == e.timings_s.end() ? "" : Format(it->second, 1);
}

bool Flagged(const ResultEntry& e) {
  return e.leakage.is_object() && e.leakage.value("flagged", false);
}

// The method cell: flagged runs (test poses within 1 cm of training poses) are marked.
std::string MethodCell(const ResultEntry& e) {
  return Flagged(e) ? core::StrCat(EntryLabel(e), " (LEAKAGE)") : EntryLabel(e);
}

// One line per entry of the protocol section: split, leakage, resolved parameters.
std::string ProtocolLine(const ResultEntry& e) {
  std::string split = "split not recorded";
  if (e.split.is_object()) {
    const bool disjoint = e.split.value("disjoint", false);
    split = core::StrCat("trained on ", e.split.value("train", "?"), ", tested on ",
                         e.split.value("test", "?"), ": ",
                         disjoint ? "disjoint split" : "NOT a disjoint split",
                         e.split.value("declared", false) ? " (declared test_of)" : "");
  }
  std::string inputs;
  if (e.inputs.is_object())
    for (const auto& [name, input] : e.inputs.items())
      inputs += core::StrCat("; input ", name, ": ", input.value("predictions", "?"), " (",
                             input.value("method", "?"), " trained on ",
                             input.value("upstream_train", "?"), ")");
  return core::StrCat(EntryLabel(e), " ", e.task, ": ", split, "; ", LeakageLine(e.leakage), inputs,
                      e.params.is_null() ? "" : core::StrCat("; params ", e.params.dump()));
}

bool HasProtocol(const SuiteResults& results) {
  for (const auto& e : results.entries)
    if (!e.split.is_null() || !e.leakage.is_null() || !e.params.is_null()) return true;
  return false;
}

// The sweeps of the results (benchmarks/internal/sweep_plot.h): a Markdown table each.
void SweepsMarkdown(const SuiteResults& results, std::ostringstream& md) {
  const std::vector<internal::Sweep> sweeps = internal::FindSweeps(results);
  if (sweeps.empty()) return;
  md << "## Parameter sweeps\n\nRuns of one method on one task and test set whose resolved "
        "parameters differ in one numeric key only, by that key (plots in "
        "`leaderboard.html`).\n\n";
  for (const internal::Sweep& sweep : sweeps)
    md << "### " << sweep.key << ": " << sweep.task << " on " << sweep.dataset << "\n\n"
       << internal::SweepMarkdown(sweep) << "\n";
}

// The same as plots: every metric of the task against the key, per sweep.
void SweepsHtml(const SuiteResults& results, std::ostringstream& html) {
  const std::vector<internal::Sweep> sweeps = internal::FindSweeps(results);
  if (sweeps.empty()) return;
  html << "<h2>Parameter sweeps</h2>\n<p class=\"note\">Runs of one method on one task and test "
          "set whose resolved parameters differ in one numeric key only: each metric against "
          "that key, with its 95% interval.</p>\n";
  for (const internal::Sweep& sweep : sweeps) {
    html << "<h3>" << EscapeHtml(sweep.key) << ": " << EscapeHtml(sweep.task) << " on "
         << EscapeHtml(sweep.dataset) << "</h3>\n<div class=\"plots\">\n";
    for (const std::string& metric : internal::SweepMetrics(sweep))
      html << internal::SweepSvg(sweep, metric);
    html << "</div>\n";
  }
}

}  // namespace

std::string LeaderboardMarkdown(const SuiteResults& results) {
  std::ostringstream md;
  md << "# Leaderboard: suite `" << results.suite << "`\n\n";
  md << "Commit `" << results.commit << "`";
  if (results.machine.contains("cpu")) md << ", " << results.machine["cpu"].get<std::string>();
  if (results.machine.contains("threads")) md << ", " << results.machine["threads"] << " thread(s)";
  md << ". Every metric: value [95% bootstrap interval over frames]. Higher is better except "
        "msJE and corr_mean_error_m (metres, lower is better). Timings in seconds (not "
        "compared).\n\n";
  for (const std::string& task : Tasks(results)) {
    md << "## " << task << "\n\n";
    const auto metrics = MetricNames(results, task);
    const auto timings = TimingNames(results, task);
    const auto table = [&](const std::vector<std::string>& columns, bool timing) {
      md << "| method | dataset |";
      for (const auto& c : columns) md << " " << c << " |";
      md << "\n|---|---|";
      for (size_t i = 0; i < columns.size(); ++i) md << "---|";
      md << "\n";
      for (const auto& e : results.entries) {
        if (e.task != task) continue;
        md << "| " << MethodCell(e) << " | " << e.dataset << " |";
        for (const auto& c : columns) md << " " << (timing ? Timing(e, c) : Cell(e, c)) << " |";
        md << "\n";
      }
      md << "\n";
    };
    table(metrics, false);
    md << "Timings (seconds; not compared):\n\n";
    table(timings, true);
  }
  SweepsMarkdown(results, md);
  if (HasProtocol(results)) {
    md << "## Protocol\n\nPer run: the split, the distribution of each test frame's nearest "
          "training pose (mean joint distance in the world frame after aligning the hip centre; "
          "docs/benchmarks.md) and the resolved method parameters. (LEAKAGE) marks a run whose "
          "test poses come within 1 cm of a training pose.\n\n";
    for (const auto& e : results.entries) md << "- " << ProtocolLine(e) << "\n";
    md << "\n";
  }
  std::set<std::string> methods;
  for (const auto& e : results.entries) methods.insert(e.method);
  bool header = false;
  for (const PaperFigure& figure : kPaperFigures) {
    if (!methods.contains(figure.method)) continue;
    if (!header) md << "## Paper figures, for context\n\n";
    header = true;
    md << "- `" << figure.method << "`: " << figure.text << "\n";
  }
  if (header) md << "\n";
  md << "The plots (worst-joint accuracy curve, accuracy and AP per joint, the correspondence "
        "error curve, accuracy per part) are in `leaderboard.html`.\n";
  return md.str();
}

std::string CurveSvg(const SuiteResults& results, const std::string& curve_name,
                     const std::string& title) {
  std::vector<const ResultEntry*> entries;
  for (const auto& e : results.entries)
    if (e.curves.contains(curve_name)) entries.push_back(&e);
  if (entries.empty()) return "";
  const Curve& first = entries.front()->curves.at(curve_name);
  const bool categorical = !first.x_names.empty();
  double x_min = 0.0, x_max = 0.0, y_max = 0.0;
  bool init = false;
  for (const ResultEntry* e : entries) {
    const Curve& c = e->curves.at(curve_name);
    for (size_t i = 0; i < c.x.size(); ++i) {
      if (!init) x_min = x_max = c.x[i];
      init = true;
      x_min = std::min(x_min, c.x[i]);
      x_max = std::max(x_max, c.x[i]);
      if (std::isfinite(c.y[i])) y_max = std::max(y_max, c.y[i]);
    }
  }
  const bool unit_y = y_max <= 1.0;
  if (unit_y) y_max = 1.0;
  if (y_max <= 0.0) y_max = 1.0;
  if (x_max <= x_min) x_max = x_min + 1.0;
  const double w = 520, h = categorical ? 330 : 300, left = 56, right = 48, top = 30;
  const double bottom = categorical ? 100 : 44;
  const double pw = w - left - right, ph = h - top - bottom;
  const auto px = [&](double x) { return left + (x - x_min) / (x_max - x_min) * pw; };
  const auto py = [&](double y) { return top + ph - std::clamp(y / y_max, 0.0, 1.0) * ph; };
  std::ostringstream svg;
  svg << internal::SvgOpening(w, h, left, title);
  // Grid and y ticks.
  for (int k = 0; k <= 5; ++k) {
    const double y = y_max * k / 5.0;
    svg << "<line x1=\"" << left << "\" x2=\"" << left + pw << "\" y1=\"" << py(y) << "\" y2=\""
        << py(y) << "\" stroke=\"#ddd\"/>\n";
    svg << "<text x=\"" << left - 6 << "\" y=\"" << py(y) + 4
        << "\" font-size=\"11\" text-anchor=\"end\">" << Format(y, 2) << "</text>\n";
  }
  svg << "<rect x=\"" << left << "\" y=\"" << top << "\" width=\"" << pw << "\" height=\"" << ph
      << "\" fill=\"none\" stroke=\"#333\"/>\n";
  // x ticks.
  if (categorical) {
    for (size_t i = 0; i < first.x.size() && i < first.x_names.size(); ++i) {
      const double x = px(first.x[i]);
      svg << "<text transform=\"translate(" << x + 4 << "," << top + ph + 8
          << ") rotate(60)\" font-size=\"10\">" << EscapeHtml(first.x_names[i]) << "</text>\n";
    }
  } else {
    for (int k = 0; k <= 6; ++k) {
      const double x = x_min + (x_max - x_min) * k / 6.0;
      svg << "<text x=\"" << px(x) << "\" y=\"" << top + ph + 16
          << "\" font-size=\"11\" text-anchor=\"middle\">" << Format(x, 2) << "</text>\n";
    }
    svg << "<text x=\"" << left + pw / 2 << "\" y=\"" << h - 8
        << "\" font-size=\"12\" text-anchor=\"middle\">" << EscapeHtml(first.x_label)
        << "</text>\n";
  }
  // One polyline (and markers) per entry; non-finite points break the line.
  for (size_t k = 0; k < entries.size(); ++k) {
    const Curve& c = entries[k]->curves.at(curve_name);
    const char* colour = internal::SeriesColour(k);
    std::ostringstream points;
    for (size_t i = 0; i < c.x.size(); ++i) {
      if (!std::isfinite(c.y[i])) continue;
      points << Format(px(c.x[i]), 1) << "," << Format(py(c.y[i]), 1) << " ";
      if (categorical)
        svg << "<circle cx=\"" << Format(px(c.x[i]), 1) << "\" cy=\"" << Format(py(c.y[i]), 1)
            << "\" r=\"3\" fill=\"" << colour << "\"/>\n";
    }
    svg << "<polyline fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"2\" points=\""
        << points.str() << "\"/>\n";
    const double ly = top + 14 + 16.0 * static_cast<double>(k);
    svg << "<rect x=\"" << left + 8 << "\" y=\"" << ly - 9
        << "\" width=\"12\" height=\"12\" fill=\"" << colour << "\"/>\n";
    svg << "<text x=\"" << left + 26 << "\" y=\"" << ly + 1 << "\" font-size=\"11\">"
        << EscapeHtml(EntryLabel(*entries[k])) << "</text>\n";
  }
  svg << "</svg>\n";
  return svg.str();
}

std::string LeaderboardHtml(const SuiteResults& results) {
  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
       << "<title>posebench leaderboard: " << EscapeHtml(results.suite) << "</title>\n"
       << "<style>\nbody{font-family:sans-serif;margin:24px;color:#222;max-width:1100px}\n"
       << "table{border-collapse:collapse;margin:12px 0}td,th{border:1px solid #bbb;"
          "padding:4px 8px;font-size:13px;text-align:right;white-space:nowrap}th{background:#eee}"
          "td:first-child,td:nth-child(2){text-align:left}\n"
       << ".plots{display:flex;flex-wrap:wrap;gap:16px}\n.note{color:#555;font-size:13px}\n"
       << "li{overflow-wrap:anywhere}\n"  // The protocol lines' parameter JSON has no spaces.
       << "</style>\n</head>\n<body>\n";
  html << "<h1>posebench leaderboard: suite <code>" << EscapeHtml(results.suite)
       << "</code></h1>\n";
  html << "<p class=\"note\">Commit <code>" << EscapeHtml(results.commit) << "</code>";
  if (results.machine.contains("cpu"))
    html << ", " << EscapeHtml(results.machine["cpu"].get<std::string>());
  html << ". Value [95% bootstrap interval over frames]; higher is better except msJE (sum of "
          "the 20 joint errors, metres) and corr_mean_error_m (metres). Timings in seconds.</p>\n";
  for (const std::string& task : Tasks(results)) {
    html << "<h2>" << EscapeHtml(task) << "</h2>\n<table>\n<tr><th>method</th><th>dataset</th>";
    const auto metrics = MetricNames(results, task);
    const auto timings = TimingNames(results, task);
    for (const auto& m : metrics) html << "<th>" << EscapeHtml(m) << "</th>";
    html << "</tr>\n";
    for (const auto& e : results.entries) {
      if (e.task != task) continue;
      html << "<tr><td>" << EscapeHtml(MethodCell(e)) << "</td><td>" << EscapeHtml(e.dataset)
           << "</td>";
      for (const auto& m : metrics) html << "<td>" << EscapeHtml(Cell(e, m)) << "</td>";
      html << "</tr>\n";
    }
    html << "</table>\n<p class=\"note\">Timings (seconds; not compared):</p>\n<table>\n"
         << "<tr><th>method</th><th>dataset</th>";
    for (const auto& t : timings) html << "<th>" << EscapeHtml(t) << "</th>";
    html << "</tr>\n";
    for (const auto& e : results.entries) {
      if (e.task != task) continue;
      html << "<tr><td>" << EscapeHtml(EntryLabel(e)) << "</td><td>" << EscapeHtml(e.dataset)
           << "</td>";
      for (const auto& t : timings) html << "<td>" << Timing(e, t) << "</td>";
      html << "</tr>\n";
    }
    html << "</table>\n";
  }
  if (HasProtocol(results)) {
    html << "<h2>Protocol</h2>\n<p class=\"note\">Per run: the split, the distribution of each "
            "test frame's nearest training pose (mean joint distance in the world frame after "
            "aligning the hip centre) and the resolved method parameters. (LEAKAGE) marks a run "
            "whose test poses come within 1 cm of a training pose.</p>\n<ul>\n";
    for (const auto& e : results.entries)
      html << "<li" << (Flagged(e) ? " style=\"color:#b00\"" : "") << ">"
           << EscapeHtml(ProtocolLine(e)) << "</li>\n";
    html << "</ul>\n";
  }
  std::set<std::string> methods;
  for (const auto& e : results.entries) methods.insert(e.method);
  html << "<h2>Paper figures, for context</h2>\n<ul>\n";
  for (const PaperFigure& figure : kPaperFigures)
    if (methods.contains(figure.method))
      html << "<li><code>" << figure.method << "</code>: " << EscapeHtml(figure.text) << "</li>\n";
  html << "</ul>\n<h2>Curves</h2>\n<div class=\"plots\">\n";
  html << CurveSvg(results, "worst_joint",
                   "Worst-joint accuracy (fraction of frames, max error <= D)");
  html << CurveSvg(results, "joint_acc@0.10", "Accuracy per joint within 0.10 m");
  html << CurveSvg(results, "AP@0.10", "Average precision per joint at 0.10 m");
  html << CurveSvg(results, "median_error_m", "Median error per joint (m)");
  html << CurveSvg(results, "correspondence", "Correspondences within geodesic error d");
  html << CurveSvg(results, "part_class_acc", "Per-pixel accuracy per body part");
  html << "</div>\n";
  SweepsHtml(results, html);
  html << "</body>\n</html>\n";
  return html.str();
}

void WriteLeaderboardMarkdown(const std::filesystem::path& path, const SuiteResults& results) {
  core::WriteFileAtomically(path, LeaderboardMarkdown(results));
}

void WriteLeaderboardHtml(const std::filesystem::path& path, const SuiteResults& results) {
  core::WriteFileAtomically(path, LeaderboardHtml(results));
}

}  // namespace posebench::benchmarks
