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
struct MetricDefinition {
  std::string_view name;
  Better better;
  Tolerance tolerance;  // the default; a baseline may override it
  std::string_view meaning;
};
const std::vector<MetricDefinition>& case_metrics();
const MetricDefinition* find_metric(std::string_view name);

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
  std::map<std::string, double> metrics;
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
