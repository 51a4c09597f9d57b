#include "graspless/regress/outputs.hpp"

#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "graspless/model/atomic_file.hpp"
#include "graspless/report/html_writer.hpp"

namespace graspless::regress {
namespace {

using report::escape_html;
using report::format_number;

// The columns of the per-case table, formatted once for both summary.md and index.html.
struct CaseRow {
  std::string runs;
  std::string planned;
  std::string cpu;
  std::string regrasps;
  std::string validation;
  std::string final_error;
  std::string worst_error;
  std::string status;
  bool failed = false;
};

std::string metric_text(const CaseSummary& c, CaseMetric name, int digits = 3) {
  const auto found = c.metrics.find(name);
  return found == c.metrics.end() ? "-" : format_number(found->second, digits);
}

std::string count_of(int count, int total) {
  return std::to_string(count) + "/" + std::to_string(total);
}

bool case_regressed(const SuiteReport& report, const std::string& name) {
  if (!report.comparison) return false;
  const auto& regressions = report.comparison->regressions;
  return std::any_of(regressions.begin(), regressions.end(),
                     [&](const MetricChange& change) { return change.case_name == name; });
}

std::string case_status(const SuiteReport& report, const CaseSummary& c) {
  std::string status;
  const bool known_hard = c.info.expect == Expectation::kKnownHard;
  if (!c.complete()) {
    status = "incomplete";
  } else if (c.all_passed()) {
    status = known_hard ? "pass (known hard: could expect pass now)" : "pass";
  } else {
    status = known_hard ? "fails (known hard)" : "FAIL";
  }
  if (case_regressed(report, c.info.name)) status += ", REGRESSED";
  return status;
}

CaseRow case_row(const SuiteReport& report, const CaseSummary& c) {
  CaseRow row;
  row.runs = count_of(c.runs, c.runs_expected);
  row.planned = count_of(c.planned, c.runs) +
                (c.invalid_plans > 0 ? " (" + std::to_string(c.invalid_plans) + " invalid)" : "");
  row.cpu =
      metric_text(c, CaseMetric::kCpuTimeP50) + " / " + metric_text(c, CaseMetric::kCpuTimeP90);
  row.regrasps = metric_text(c, CaseMetric::kMeanRegrasps);
  const int passed_validation = static_cast<int>(std::count_if(
      report.summary.runs.begin(), report.summary.runs.end(),
      [&](const RunResult& run) { return run.case_name == c.info.name && run.validation_passed; }));
  row.validation = count_of(passed_validation, c.planned);
  row.final_error = metric_text(c, CaseMetric::kMeanFinalPositionError) + " / " +
                    metric_text(c, CaseMetric::kWorstFinalPositionError);
  row.worst_error = metric_text(c, CaseMetric::kWorstPositionError) + " / " +
                    metric_text(c, CaseMetric::kWorstHeadingErrorDeg) + "°";
  row.status = case_status(report, c);
  row.failed = !c.all_passed() || case_regressed(report, c.info.name);
  return row;
}

std::string run_outcome(const RunResult& run) {
  if (!run.planned) return "no plan (" + run.plan_reason + ")";
  std::string outcome;
  if (!run.plan_valid) outcome += "plan fails check-plan: " + run.check_reason + "; ";
  if (!run.error.empty()) return outcome + run.error;
  if (run.validation_passed) return outcome + "validation passed";
  outcome += "validation failed:";
  for (const std::string& check : run.failed_checks) outcome += " " + check + ";";
  return outcome;
}

std::string header_line(const SuiteReport& report) {
  const RegressSummary& s = report.summary;
  std::string shards;
  for (const std::string& shard : s.shards) shards += (shards.empty() ? "" : ", ") + shard;
  char line[160];
  std::snprintf(line, sizeof line, "%zu of %d runs finished%s; %.1f s wall, --jobs %d",
                s.runs.size(), s.suite.total_runs(), s.interrupted ? " (interrupted)" : "",
                s.wall_time_s, s.jobs);
  return line + std::string("; shards ") + (shards.empty() ? "-" : shards);
}

// The verdict lines, shared by summary.md and index.html (which escapes them).
std::vector<std::string> verdict_lines(const SuiteReport& report) {
  std::vector<std::string> lines;
  if (!report.comparison) {
    lines.push_back("Not compared with the baseline: " + report.not_compared + ".");
    return lines;
  }
  const Comparison& comparison = *report.comparison;
  if (!comparison.regressed()) {
    lines.push_back("No regression against " + report.summary.suite.baseline + ".");
  }
  for (const MetricChange& change : comparison.regressions) {
    lines.push_back("REGRESSION " + change.describe());
  }
  for (const std::string& name : comparison.incomplete_cases) {
    lines.push_back("INCOMPLETE " + name);
  }
  for (const MetricChange& change : comparison.improvements) {
    lines.push_back("improved " + change.describe());
  }
  for (const std::string& name : comparison.cases_without_baseline) {
    lines.push_back("no baseline yet for " + name);
  }
  return lines;
}

std::string markdown_table(const SuiteReport& report) {
  std::string md =
      "| case | expect | runs | planned | CPU p50 / p90 (s) | regrasps | validation passed | "
      "final pos. error mean / worst | worst pos. / heading error | status |\n"
      "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const CaseSummary& c : report.cases) {
    const CaseRow row = case_row(report, c);
    md += "| " + c.info.name + " | " + to_string(c.info.expect) + " | " + row.runs + " | " +
          row.planned + " | " + row.cpu + " | " + row.regrasps + " | " + row.validation + " | " +
          row.final_error + " | " + row.worst_error + " | " + row.status + " |\n";
  }
  return md;
}

std::string markdown_failures(const SuiteReport& report) {
  std::string md;
  for (const RunResult& run : report.summary.runs) {
    if (run.passed()) continue;
    md += "- " + run.case_name + " seed " + std::to_string(run.seed) + ": " + run_outcome(run);
    if (!run.report.empty()) md += " ([report](" + run.report + "))";
    md += "\n";
  }
  return md.empty() ? "None.\n" : md;
}

std::string html_run_links(const SuiteReport& report, const std::string& case_name) {
  std::string html;
  for (const RunResult& run : report.summary.runs) {
    if (run.case_name != case_name) continue;
    const std::string label = "seed " + std::to_string(run.seed) + (run.passed() ? " ✓" : " ✗");
    const std::string title = escape_html(run_outcome(run));
    html += run.report.empty() ? "<span title=\"" + title + "\">" + escape_html(label) + "</span> "
                               : "<a href=\"" + escape_html(run.report) + "\" title=\"" + title +
                                     "\">" + escape_html(label) + "</a> ";
  }
  return html;
}

// The run a case row shows: its first failed run, which is what a reader looks for, or else its
// first run. Nothing when the case has no run.
const RunResult* representative_run(const SuiteReport& report, const std::string& case_name) {
  const RunResult* first = nullptr;
  for (const RunResult& run : report.summary.runs) {
    if (run.case_name != case_name) continue;
    if (!run.passed()) return &run;
    if (first == nullptr) first = &run;
  }
  return first;
}

// A thumbnail of the representative run, linking to its report.
std::string html_snapshot(const SuiteReport& report, const std::string& case_name) {
  const RunResult* run = representative_run(report, case_name);
  if (run == nullptr || run->snapshot.empty()) return "-";
  const std::string image = "<img src=\"" + escape_html(run->snapshot) + "\" alt=\"" +
                            escape_html(case_name) + " seed " + std::to_string(run->seed) +
                            "\" width=\"240\">";
  return run->report.empty() ? image
                             : "<a href=\"" + escape_html(run->report) + "\">" + image + "</a>";
}

std::string html_case_name(const SuiteReport& report, const CaseSummary& c) {
  std::string html = "<b>" + escape_html(c.info.name) + "</b>";
  const RunResult* run = representative_run(report, c.info.name);
  if (run != nullptr && !run->report.empty()) {
    html = "<a href=\"" + escape_html(run->report) + "\">" + html + "</a>";
  }
  html += "<br><small>" + escape_html(c.info.scene) + "</small>";
  if (!c.info.note.empty()) html += "<br><small>" + escape_html(c.info.note) + "</small>";
  return html;
}

std::optional<double> metric_of(const CaseMetrics& metrics, CaseMetric metric) {
  const auto found = metrics.find(metric);
  if (found == metrics.end()) return std::nullopt;
  return found->second;
}

// A rate now against the baseline's: two bars (baseline grey, now green or red where it fell) and
// the numbers, e.g. "0.875 (baseline 1, -0.125)".
std::string trend_cell(std::optional<double> now, std::optional<double> baseline) {
  if (!now && !baseline) return "-";
  const auto bar = [](double y, double value, const char* colour) {
    char text[160];
    std::snprintf(text, sizeof text,
                  "<rect x=\"0\" y=\"%.0f\" width=\"%.1f\" height=\"6\" fill=\"%s\"/>", y,
                  100.0 * std::clamp(value, 0.0, 1.0), colour);
    return std::string(text);
  };
  const bool fell = now && baseline && *now < *baseline - 1e-9;
  const bool rose = now && baseline && *now > *baseline + 1e-9;
  std::string svg = "<svg width=\"100\" height=\"14\" role=\"img\">";
  if (baseline) svg += bar(0, *baseline, "#b8bcc4");
  if (now) svg += bar(8, *now, fell ? "#c0392b" : "#2e8b57");
  svg += "</svg> ";
  std::string text = now ? format_number(*now, 3) : "-";
  if (baseline) {
    text += " (baseline " + format_number(*baseline, 3);
    if (now) {
      text += fell ? ", ▼ " : rose ? ", ▲ +" : ", = ";
      text += fell || rose ? format_number(*now - *baseline, 3) : "";
    }
    text += ")";
  }
  return svg + escape_html(text);
}

std::string html_trends(const SuiteReport& report) {
  if (report.baseline_metrics.empty()) {
    return "<p>No baseline to compare with (" + escape_html(report.not_compared) + ").</p>\n";
  }
  report::HtmlTable table(
      {"case", "planning success", "validation pass rate", "first-try pass rate (physics check)"});
  for (const CaseSummary& c : report.cases) {
    const auto base = report.baseline_metrics.find(c.info.name);
    const CaseMetrics none;
    const CaseMetrics& before = base == report.baseline_metrics.end() ? none : base->second;
    const auto cell = [&](CaseMetric metric) {
      return trend_cell(metric_of(c.metrics, metric), metric_of(before, metric));
    };
    const bool fell = [&] {
      for (const CaseMetric metric :
           {CaseMetric::kPlanningSuccessRate, CaseMetric::kValidationPassRate,
            CaseMetric::kFirstTryPassRate}) {
        const auto now = metric_of(c.metrics, metric);
        const auto then = metric_of(before, metric);
        if (then && (!now || *now < *then - 1e-9)) return true;
      }
      return false;
    }();
    table.add_row({escape_html(c.info.name), cell(CaseMetric::kPlanningSuccessRate),
                   cell(CaseMetric::kValidationPassRate), cell(CaseMetric::kFirstTryPassRate)},
                  fell ? "failed" : "");
  }
  return table.html();
}

// Every run that did not pass, with what went wrong and a link to its report.
std::string html_failures(const SuiteReport& report) {
  std::string html;
  for (const RunResult& run : report.summary.runs) {
    if (run.passed()) continue;
    const std::string name = run.case_name + " seed " + std::to_string(run.seed);
    html += "<li>" +
            (run.report.empty()
                 ? escape_html(name)
                 : "<a href=\"" + escape_html(run.report) + "\">" + escape_html(name) + "</a>") +
            ": " + escape_html(run_outcome(run)) + "</li>\n";
  }
  return html.empty() ? "<p>None.</p>\n" : "<ul>\n" + html + "</ul>\n";
}

constexpr const char* kStyle =
    "body{font-family:sans-serif;margin:1.5em;color:#222}"
    "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:4px 8px;"
    "vertical-align:top;text-align:left}th{background:#eee}tr.failed{background:#fdecea}"
    "li.regression{color:#b00020;font-weight:bold}";

}  // namespace

SuiteReport make_report(RegressSummary summary, const Baseline* baseline,
                        std::string not_compared) {
  SuiteReport report;
  report.summary = std::move(summary);
  report.cases = summarize_cases(report.summary);
  if (baseline != nullptr) {
    report.comparison = compare_with_baseline(report.cases, *baseline);
    for (const auto& [name, entry] : baseline->cases) report.baseline_metrics[name] = entry.metrics;
  } else {
    report.not_compared = not_compared.empty() ? "no baseline given" : std::move(not_compared);
  }
  return report;
}

nlohmann::json report_to_json(const SuiteReport& report) {
  nlohmann::json json = runs_to_json(report.summary);
  nlohmann::json cases = nlohmann::json::array();
  for (const CaseSummary& c : report.cases) {
    cases.push_back({{"name", c.info.name},
                     {"expect", to_string(c.info.expect)},
                     {"status", case_status(report, c)},
                     {"runs", c.runs},
                     {"runs_expected", c.runs_expected},
                     {"planned", c.planned},
                     {"validated", c.validated},
                     {"passed", c.passed},
                     {"errors", c.errors},
                     {"metrics", case_metrics_to_json(c.metrics)},
                     {"failure_causes", c.failure_causes}});
  }
  json["cases"] = cases;
  nlohmann::json comparison = {{"compared", report.comparison.has_value()}};
  if (report.comparison) {
    const auto changes = [](const std::vector<MetricChange>& list) {
      nlohmann::json rows = nlohmann::json::array();
      for (const MetricChange& change : list) {
        rows.push_back({{"case", change.case_name},
                        {"metric", case_metric_name(change.metric)},
                        {"current", change.current ? nlohmann::json(*change.current) : nullptr},
                        {"baseline", change.baseline},
                        {"by", change.by},
                        {"allowed", change.allowed},
                        {"message", change.describe()}});
      }
      return rows;
    };
    comparison["regressed"] = report.comparison->regressed();
    comparison["regressions"] = changes(report.comparison->regressions);
    comparison["improvements"] = changes(report.comparison->improvements);
    comparison["incomplete_cases"] = report.comparison->incomplete_cases;
    comparison["cases_without_baseline"] = report.comparison->cases_without_baseline;
  } else {
    comparison["reason"] = report.not_compared;
  }
  json["comparison"] = comparison;
  return json;
}

std::string report_markdown(const SuiteReport& report) {
  std::string md = "# Regression suite `" + report.summary.suite.name + "`\n\n";
  md += header_line(report) + ".\n\n## Verdict\n\n";
  for (const std::string& line : verdict_lines(report)) md += "- " + line + "\n";
  md += "\n## Cases\n\n" + markdown_table(report);
  md +=
      "\nErrors are in scene units and degrees; CPU is planning time. Open `index.html` for "
      "snapshots and per-run reports.\n\n## Failed runs\n\n" +
      markdown_failures(report);
  return md;
}

std::string report_index_html(const SuiteReport& report) {
  const std::string title = "graspless regression: " + report.summary.suite.name;
  std::string html = "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" +
                     escape_html(title) + "</title><style>" + kStyle + "</style></head><body>\n";
  html += "<h1>" + escape_html(title) + "</h1>\n<p>" + escape_html(header_line(report)) + "</p>\n";
  html += "<h2>Verdict</h2>\n<ul>\n";
  for (const std::string& line : verdict_lines(report)) {
    const bool bad = line.rfind("REGRESSION", 0) == 0 || line.rfind("INCOMPLETE", 0) == 0;
    html += std::string(bad ? "<li class=\"regression\">" : "<li>") + escape_html(line) + "</li>\n";
  }
  html += "</ul>\n<h2>Cases</h2>\n";
  report::HtmlTable table({"snapshot", "case", "expect", "runs", "planned", "CPU p50 / p90 (s)",
                           "regrasps", "validation passed", "final pos. error mean / worst",
                           "worst pos. / heading error", "status", "runs (reports)"});
  for (const CaseSummary& c : report.cases) {
    const CaseRow row = case_row(report, c);
    table.add_row(
        {html_snapshot(report, c.info.name), html_case_name(report, c),
         escape_html(to_string(c.info.expect)), row.runs, escape_html(row.planned), row.cpu,
         row.regrasps, row.validation, row.final_error, escape_html(row.worst_error),
         escape_html(row.status), html_run_links(report, c.info.name)},
        row.failed ? "failed" : "");
  }
  html += table.html();
  html += "<p>Hover over a seed for its outcome; a seed links to its report.</p>\n";
  html += "<h2>Pass rates against the baseline</h2>\n" + html_trends(report);
  html += "<h2>Failed runs</h2>\n" + html_failures(report);
  html += "</body></html>\n";
  return html;
}

void write_report_files(const SuiteReport& report, const std::filesystem::path& out) {
  write_file_atomically(out / "summary.json", report_to_json(report).dump(1) + "\n");
  write_file_atomically(out / "summary.md", report_markdown(report));
  write_file_atomically(out / "index.html", report_index_html(report));
}

}  // namespace graspless::regress
