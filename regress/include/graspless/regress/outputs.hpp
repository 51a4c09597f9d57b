#pragma once

#include <filesystem>
#include <map>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "graspless/regress/baseline.hpp"
#include "graspless/regress/summary.hpp"

namespace graspless::regress {

// Everything the output files show: the runs, their case summaries and, when the run covered the
// whole suite, the comparison with the baseline (`not_compared` says why there is none).
struct SuiteReport {
  RegressSummary summary;
  std::vector<CaseSummary> cases;
  std::optional<Comparison> comparison;
  std::string not_compared;
  // The baseline's metrics per case, for the trends in index.html; empty without a baseline.
  std::map<std::string, CaseMetrics> baseline_metrics;
};

SuiteReport make_report(RegressSummary summary, const Baseline* baseline,
                        std::string not_compared = "");

nlohmann::json report_to_json(const SuiteReport& report);
std::string report_markdown(const SuiteReport& report);
std::string report_index_html(const SuiteReport& report);

// Writes summary.json, summary.md and index.html into `out`, each atomically.
void write_report_files(const SuiteReport& report, const std::filesystem::path& out);

}  // namespace graspless::regress
