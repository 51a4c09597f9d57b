#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "graspless/regress/runner.hpp"
#include "graspless/regress/suite.hpp"

namespace graspless::regress {

// The part of a suite that a summary carries, so shard outputs can be checked against each other
// and merged without the suite file.
struct CaseInfo {
  std::string name;
  std::string scene;
  std::string profile;
  std::vector<std::uint64_t> seeds;
  Expectation expect = Expectation::kPass;
  std::string note;

  friend bool operator==(const CaseInfo&, const CaseInfo&) = default;
};

struct SuiteInfo {
  std::string name;
  std::string path;      // the suite file, absolute
  std::string baseline;  // the baseline file, absolute
  std::vector<CaseInfo> cases;

  int total_runs() const;
};
SuiteInfo describe_suite(const Suite& suite);

// The runs of one invocation (or of several merged shards).
struct RegressSummary {
  SuiteInfo suite;
  std::vector<std::string> shards;  // "K/N" of every shard included
  std::vector<RunResult> runs;      // by run index
  bool interrupted = false;
  double wall_time_s = 0.0;  // summed over shards when merged
  int jobs = 1;

  bool complete() const { return static_cast<int>(runs.size()) == suite.total_runs(); }
};

// Per-case metrics compared with the baseline; `better` says which way is an improvement.
enum class Better { kHigher, kLower };
struct Tolerance {
  double absolute = 0.0;
  double relative = 0.0;  // of the baseline value
  double allowed(double baseline) const;

  friend bool operator==(const Tolerance&, const Tolerance&) = default;
};
// Every number a case summary and a baseline hold. They are written under their names
// (case_metric_name) and read back by name with an error for an unknown one; nothing in the code
// names a metric by a string.
enum class CaseMetric {
  kPlanningSuccessRate,
  kInvalidPlans,
  kValidationPassRate,
  kCpuTimeP50,
  kCpuTimeP90,
  kMeanRegrasps,
  kMeanFinalPositionError,
  kWorstFinalPositionError,
  kWorstFinalHeadingErrorDeg,
  kWorstPositionError,
  kWorstHeadingErrorDeg,
  // Only with regress --physics-check.
  kFirstTryPassRate,
  kMeanReplays,
  kPhysicsCheckOverheadP50,
  kPhysicsCheckOverheadMax,
};
using CaseMetrics = std::map<CaseMetric, double>;

struct MetricDefinition {
  CaseMetric metric;
  std::string_view name;  // e.g. "planning_success_rate"
  Better better;
  Tolerance tolerance;  // the default; a baseline may override it
  std::string_view meaning;
};
// In the order of CaseMetric, one entry each.
const std::vector<MetricDefinition>& case_metrics();
const MetricDefinition& definition_of(CaseMetric metric);
std::string_view case_metric_name(CaseMetric metric);
// Nothing for a name no metric has.
const MetricDefinition* find_metric(std::string_view name);
// {name: value, ...}.
nlohmann::json case_metrics_to_json(const CaseMetrics& metrics);

struct CaseSummary {
  CaseInfo info;
  int runs_expected = 0;
  int runs = 0;
  int planned = 0;
  int invalid_plans = 0;
  int validated = 0;
  int passed = 0;
  int errors = 0;
  // Metrics of case_metrics(); a metric with nothing to measure (no plan reached) is absent.
  CaseMetrics metrics;
  // The most frequent failed check names, e.g. "max_tilt_deg (2)", and planning failure reasons.
  std::vector<std::string> failure_causes;

  bool complete() const { return runs == runs_expected; }
  bool all_passed() const { return complete() && passed == runs; }
};

std::vector<CaseSummary> summarize_cases(const RegressSummary& summary);

// summary.json holds the suite description, the shards and every run, plus (derived, for
// readers) the case summaries and the comparison with the baseline.
nlohmann::json runs_to_json(const RegressSummary& summary);
RegressSummary parse_summary(const nlohmann::json& json, std::string_view source);
RegressSummary load_summary(const std::filesystem::path& path);

// Merges shard outputs, each with the folder its summary.json came from. The shards must come
// from the same suite and must not share runs. Run folders, reports and snapshots are rewritten to
// be relative to `out`, where the merged summary goes.
RegressSummary merge_summaries(
    const std::vector<std::pair<RegressSummary, std::filesystem::path>>& shards,
    const std::filesystem::path& out);

}  // namespace graspless::regress
