#include "benchmarks/results_index.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <system_error>

#include "benchmarks/internal/report_text.h"
#include "benchmarks/tasks.h"
#include "core/error.h"
#include "core/file.h"
#include "core/strings.h"

namespace posebench::benchmarks {
namespace {

namespace fs = std::filesystem;
using internal::EscapeHtml;
using internal::FormatEstimate;

constexpr std::string_view kNoDate = "—";

// Distinct values in order of first appearance.
template <typename Get>
std::vector<std::string> Distinct(const SuiteResults& results, Get get) {
  std::vector<std::string> values;
  for (const ResultEntry& e : results.entries)
    if (std::find(values.begin(), values.end(), get(e)) == values.end()) values.push_back(get(e));
  return values;
}

std::string ShortCommit(const std::string& commit) {
  return commit.substr(0, 12);
}

// "AMD EPYC, 2 threads" from the machine record's cpu and threads (either may be missing).
std::string MachineText(const core::Json& machine) {
  std::vector<std::string> parts;
  if (const auto cpu = machine.find("cpu"); cpu != machine.end() && cpu->is_string())
    parts.push_back(cpu->get<std::string>());
  if (const auto threads = machine.find("threads");
      threads != machine.end() && threads->is_number_integer()) {
    const auto n = threads->get<long long>();
    parts.push_back(core::StrCat(n, n == 1 ? " thread" : " threads"));
  }
  return parts.empty() ? std::string("?") : core::StrJoin(parts, ", ");
}

// Whether every entry was scored on a split disjoint from its training set (split.disjoint).
std::string SplitText(const SuiteResults& results) {
  size_t disjoint = 0, overlapping = 0, unrecorded = 0;
  for (const ResultEntry& e : results.entries) {
    if (!e.split.is_object()) {
      ++unrecorded;
    } else if (e.split.value("disjoint", false)) {
      ++disjoint;
    } else {
      ++overlapping;
    }
  }
  const size_t n = results.entries.size();
  if (n == 0 || unrecorded == n) return "no split recorded";
  if (disjoint == n) return "disjoint";
  std::vector<std::string> parts;
  if (disjoint > 0) parts.push_back(core::StrCat(disjoint, " disjoint"));
  if (overlapping > 0) parts.push_back(core::StrCat(overlapping, " NOT disjoint"));
  if (unrecorded > 0) parts.push_back(core::StrCat(unrecorded, " no split recorded"));
  return core::StrJoin(parts, ", ");
}

// The best entry of a task by its headline metric: TaskHeadlineMetric(task) for a task posebench
// scores, else the first metric in name order whose direction DirectionOf knows;
// ties go to the entry listed first. `best` is null when no entry has a finite value of it.
struct Headline {
  std::string task;
  std::string metric;  // Empty: no metric of the task has a known direction.
  MetricDirection direction = MetricDirection::kUnknown;
  const ResultEntry* best = nullptr;
  bool several_datasets = false;  // Then the dataset is named: methods differ by test set too.
};

Headline HeadlineOf(const SuiteResults& results, const std::string& task) {
  Headline headline;
  headline.task = task;
  std::set<std::string> metric_names, datasets;
  for (const ResultEntry& e : results.entries) {
    if (e.task != task) continue;
    datasets.insert(e.dataset);
    for (const auto& [name, estimate] : e.metrics) metric_names.insert(name);
  }
  headline.several_datasets = datasets.size() > 1;
  // A known task's headline metric first (TaskHeadlineMetric); otherwise the first name in order.
  std::vector<std::string> candidates;
  if (std::find(Tasks().begin(), Tasks().end(), task) != Tasks().end() &&
      metric_names.contains(TaskHeadlineMetric(task)))
    candidates.push_back(TaskHeadlineMetric(task));
  candidates.insert(candidates.end(), metric_names.begin(), metric_names.end());
  for (const std::string& name : candidates) {
    if (DirectionOf(name) == MetricDirection::kUnknown) continue;
    headline.metric = name;
    headline.direction = DirectionOf(name);
    break;
  }
  if (headline.metric.empty()) return headline;
  const bool higher = headline.direction == MetricDirection::kHigherIsBetter;
  for (const ResultEntry& e : results.entries) {
    if (e.task != task) continue;
    const auto it = e.metrics.find(headline.metric);
    if (it == e.metrics.end() || !std::isfinite(it->second.value)) continue;
    const double value = it->second.value;
    const double best =
        headline.best == nullptr ? 0.0 : headline.best->metrics.at(headline.metric).value;
    if (headline.best == nullptr || (higher ? value > best : value < best)) headline.best = &e;
  }
  return headline;
}

// A headline as plain text in three parts (escape them for the page they go on): the task, who
// is best (its EntryLabel, "shotton_parts" or "identity ← parts", with " on test_set" when the
// task has several test sets and " (LEAKAGE)" when flagged; empty when nobody is) and the
// score ("joint_acc@0.10 ↑ 0.268 [0.239, 0.295]", or why there is none).
struct HeadlineParts {
  std::string task, best, score;
};

HeadlineParts PartsOf(const Headline& h) {
  if (h.metric.empty()) return {h.task, "", "no metric with a known direction"};
  const char* arrow = h.direction == MetricDirection::kHigherIsBetter ? " ↑ " : " ↓ ";
  if (h.best == nullptr) return {h.task, "", core::StrCat(h.metric, arrow, "n/a")};
  const bool flagged = h.best->leakage.is_object() && h.best->leakage.value("flagged", false);
  return {h.task,
          core::StrCat(EntryLabel(*h.best),
                       h.several_datasets ? core::StrCat(" on ", h.best->dataset) : "",
                       flagged ? " (LEAKAGE)" : ""),
          core::StrCat(h.metric, arrow, FormatEstimate(h.best->metrics.at(h.metric)))};
}

std::vector<HeadlineParts> Headlines(const SuiteResults& results) {
  std::vector<HeadlineParts> headlines;
  for (const std::string& task : Distinct(results, [](const ResultEntry& e) { return e.task; }))
    headlines.push_back(PartsOf(HeadlineOf(results, task)));
  return headlines;
}

// The columns of a row, as plain text (escaped by each page).
struct Row {
  std::string date, commit, machine, entries, methods, split;
  std::vector<HeadlineParts> headlines;
};

Row RowOf(const SuiteResults& r) {
  return {
      .date = r.date.empty() ? std::string(kNoDate) : r.date,
      .commit = ShortCommit(r.commit),
      .machine = MachineText(r.machine),
      .entries = std::to_string(r.entries.size()),
      .methods = core::StrJoin(Distinct(r, [](const ResultEntry& e) { return e.method; }), ", "),
      .split = SplitText(r),
      .headlines = Headlines(r)};
}

// A markdown table cell: a literal | would end the cell.
std::string MarkdownCell(std::string_view text) {
  std::string out;
  for (const char c : text) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

constexpr std::string_view kIntro =
    "Every suite with committed results, newest first (suites without a recorded date last). "
    "Each links to its leaderboard. Best per task: the best method by the task's first metric "
    "(in name order) whose direction is known (↑ higher is better, ↓ lower is better), with its "
    "value [95% bootstrap interval over frames]; the leaderboards have every metric. Split: "
    "whether every entry was tested on a split disjoint from its training set.";

std::string Markdown(const std::vector<IndexedSuite>& suites) {
  std::ostringstream md;
  md << "# Results index\n\n" << kIntro << "\n\n";
  md << "Written by `posebench bench --index DIR` from every `DIR/*/results.json`.\n\n";
  if (suites.empty()) {
    md << "No suite results found.\n";
    return md.str();
  }
  md << "| suite | date (UTC) | commit | machine | entries | methods | split | best per task |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  for (const IndexedSuite& s : suites) {
    const Row row = RowOf(s.results);
    std::vector<std::string> headlines;
    for (const HeadlineParts& h : row.headlines)
      headlines.push_back(
          MarkdownCell(core::StrCat(h.task, ": ", h.best, h.best.empty() ? "" : ", ", h.score)));
    md << "| [" << MarkdownCell(s.results.suite) << "](" << s.folder << "/leaderboard.md) | "
       << row.date << " | `" << row.commit << "` | " << MarkdownCell(row.machine) << " | "
       << row.entries << " | " << MarkdownCell(row.methods) << " | " << row.split << " | "
       << core::StrJoin(headlines, "<br>") << " |\n";
  }
  return md.str();
}

// A date that may break after its "T" (and nowhere else) in a narrow column.
std::string DateHtml(const std::string& date) {
  const size_t t = date.find('T');
  if (t == std::string::npos)
    return core::StrCat("<span class=\"nowrap\">", EscapeHtml(date), "</span>");
  return core::StrCat("<span class=\"nowrap\">", EscapeHtml(date.substr(0, t + 1)),
                      "</span><wbr><span class=\"nowrap\">", EscapeHtml(date.substr(t + 1)),
                      "</span>");
}

// One table row per task, the suite's own cells spanning its rows, so that the best methods and
// scores of all suites line up in columns.
std::string Html(const std::vector<IndexedSuite>& suites) {
  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
       << "<title>posebench results index</title>\n"
       << "<style>\nbody{font-family:sans-serif;margin:24px;color:#222}\n"
       << "table{border-collapse:collapse;margin:12px 0}td,th{border:1px solid #bbb;"
          "padding:3px 6px;font-size:12px;text-align:left;vertical-align:top}th{background:#eee}"
          "td.n{text-align:right}.nowrap{white-space:nowrap}tr.first td{border-top:2px solid #888}"
          "\n.note{color:#555;font-size:13px;max-width:1100px}.bad{color:#b00}\n"
       << "</style>\n</head>\n<body>\n<h1>posebench results index</h1>\n"
       << "<p class=\"note\">" << EscapeHtml(kIntro) << "</p>\n";
  if (suites.empty()) {
    html << "<p>No suite results found.</p>\n</body>\n</html>\n";
    return html.str();
  }
  html << "<table>\n<tr><th>suite</th><th>date (UTC)</th><th>commit</th><th>machine</th>"
          "<th>entries</th><th>methods</th><th>split</th><th>task</th><th>best</th>"
          "<th>first metric, value [95% CI]</th></tr>\n";
  for (const IndexedSuite& s : suites) {
    const Row row = RowOf(s.results);
    const size_t rows = std::max<size_t>(1, row.headlines.size());
    const std::string span = rows > 1 ? core::StrCat(" rowspan=\"", rows, "\"") : "";
    html << "<tr class=\"first\"><td class=\"nowrap\"" << span << "><a href=\""
         << EscapeHtml(s.folder) << "/leaderboard.html\">" << EscapeHtml(s.results.suite)
         << "</a></td><td" << span << ">" << DateHtml(row.date) << "</td><td" << span << "><code>"
         << EscapeHtml(row.commit) << "</code></td><td" << span << ">" << EscapeHtml(row.machine)
         << "</td><td class=\"n\"" << span << ">" << row.entries << "</td><td" << span << ">"
         << EscapeHtml(row.methods) << "</td><td"
         << (row.split == "disjoint" ? "" : " class=\"bad\"") << span << ">"
         << EscapeHtml(row.split) << "</td>";
    if (row.headlines.empty()) html << "<td></td><td></td><td></td></tr>\n";
    for (size_t i = 0; i < row.headlines.size(); ++i) {
      const HeadlineParts& h = row.headlines[i];
      if (i > 0) html << "<tr>";
      html << "<td class=\"nowrap\">" << EscapeHtml(h.task) << "</td><td>" << EscapeHtml(h.best)
           << "</td><td class=\"nowrap\">" << EscapeHtml(h.score) << "</td></tr>\n";
    }
  }
  html << "</table>\n</body>\n</html>\n";
  return html.str();
}

}  // namespace

std::vector<IndexedSuite> ReadResultsIndex(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw core::Error::BadInput(dir.string(), "not a folder");
  std::vector<IndexedSuite> suites;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string folder = it->path().filename().string();
    std::error_code entry_ec;  // An unreadable entry is skipped, not the end of the listing.
    if (folder.starts_with(".") || !it->is_directory(entry_ec)) continue;
    const fs::path file = it->path() / "results.json";
    if (!fs::is_regular_file(file, entry_ec)) continue;
    suites.push_back({folder, ReadSuiteResults(file)});
  }
  if (ec) throw core::Error::BadInput(dir.string(), core::StrCat("cannot list: ", ec.message()));
  std::sort(suites.begin(), suites.end(), [](const IndexedSuite& a, const IndexedSuite& b) {
    const std::string &da = a.results.date, &db = b.results.date;
    if (da.empty() != db.empty()) return db.empty();
    if (da != db) return da > db;
    if (a.results.suite != b.results.suite) return a.results.suite < b.results.suite;
    return a.folder < b.folder;
  });
  return suites;
}

std::string ResultsIndexMarkdown(const fs::path& dir) {
  return Markdown(ReadResultsIndex(dir));
}

std::string ResultsIndexHtml(const fs::path& dir) {
  return Html(ReadResultsIndex(dir));
}

ResultsIndexSummary WriteResultsIndex(const fs::path& dir) {
  const std::vector<IndexedSuite> suites = ReadResultsIndex(dir);
  ResultsIndexSummary summary{dir / "index.md", dir / "index.html", suites.size()};
  core::WriteFileAtomically(summary.markdown_path, Markdown(suites));
  core::WriteFileAtomically(summary.html_path, Html(suites));
  return summary;
}

}  // namespace posebench::benchmarks
