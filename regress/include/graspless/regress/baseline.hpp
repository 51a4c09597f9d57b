#pragma once

#include <filesystem>
#include <map>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "graspless/regress/summary.hpp"

namespace graspless::regress {

// The per-case metrics of a run that was accepted as the reference, with the tolerances a new run
// is allowed. Tolerances are looked up case first, then file-wide, then the metric's default.
struct Baseline {
  struct Case {
    CaseMetrics metrics;
    std::map<CaseMetric, Tolerance> tolerances;
  };
  std::string suite;
  std::map<CaseMetric, Tolerance> tolerances;
  std::map<std::string, Case> cases;

  Tolerance tolerance(const std::string& case_name, CaseMetric metric) const;
};

Baseline parse_baseline(const nlohmann::json& json, std::string_view source);
Baseline load_baseline(const std::filesystem::path& path);
nlohmann::json baseline_to_json(const Baseline& baseline);
void save_baseline(const Baseline& baseline, const std::filesystem::path& path);

// A new baseline from complete case summaries, keeping the tolerances of `previous` (tuned by
// hand) and the cases of it that the summary does not have. Without `previous` it writes the
// default tolerances out.
Baseline make_baseline(const std::string& suite, const std::vector<CaseSummary>& cases,
                       const Baseline* previous);

// One metric that moved beyond its tolerance.
struct MetricChange {
  std::string case_name;
  CaseMetric metric = CaseMetric::kPlanningSuccessRate;
  std::optional<double> current;  // absent: nothing to measure any more (no plan reached)
  double baseline = 0.0;
  double by = 0.0;  // how much worse (regression) or better (improvement), in metric units
  Tolerance tolerance;
  double allowed = 0.0;
  std::string describe() const;
};

struct Comparison {
  std::vector<MetricChange> regressions;
  std::vector<MetricChange> improvements;
  std::vector<std::string> cases_without_baseline;
  std::vector<std::string> incomplete_cases;  // runs missing (interrupted or a shard left out)

  bool regressed() const { return !regressions.empty() || !incomplete_cases.empty(); }
};

Comparison compare_with_baseline(const std::vector<CaseSummary>& cases, const Baseline& baseline);

}  // namespace graspless::regress
