#include "graspless/regress/summary.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <nlohmann/json.hpp>
#include <set>

#include "graspless/model/scene.hpp"
#include "graspless/planner/bench.hpp"

namespace graspless::regress {
namespace {

namespace fs = std::filesystem;

std::string absolute_path(const fs::path& path) {
  return fs::absolute(path).lexically_normal().generic_string();
}

// Planner CPU times through the bench statistics, so percentiles mean the same in both tools.
planner::BenchSummary planning_statistics(const std::vector<const RunResult*>& runs) {
  std::vector<planner::TrialResult> trials;
  for (const RunResult* run : runs) {
    planner::TrialResult trial;
    trial.index = run->index;
    trial.seed = run->seed;
    trial.reached = run->planned;
    trial.stats.cpu_time_s = run->cpu_time_s;
    trial.stats.regrasps = run->regrasps;
    trial.plan_valid = run->plan_valid;
    trials.push_back(trial);
  }
  return summarize(trials);
}

// Mean and worst of a validation metric over the validated runs; nothing when none.
struct Spread {
  int count = 0;
  double sum = 0.0;
  double worst = 0.0;
};
Spread spread_of(const std::vector<const RunResult*>& runs, validate::Metric metric) {
  Spread spread;
  for (const RunResult* run : runs) {
    const auto found = run->metrics.find(metric);
    if (!run->validated || found == run->metrics.end()) continue;
    spread.worst = spread.count == 0 ? found->second : std::max(spread.worst, found->second);
    spread.sum += found->second;
    ++spread.count;
  }
  return spread;
}

void add_error_metrics(const std::vector<const RunResult*>& runs, CaseSummary& summary) {
  const Spread final_position = spread_of(runs, validate::Metric::kFinalPositionError);
  if (final_position.count > 0) {
    summary.metrics[CaseMetric::kMeanFinalPositionError] =
        final_position.sum / final_position.count;
    summary.metrics[CaseMetric::kWorstFinalPositionError] = final_position.worst;
  }
  const std::pair<validate::Metric, CaseMetric> worst_of[] = {
      {validate::Metric::kFinalHeadingErrorDeg, CaseMetric::kWorstFinalHeadingErrorDeg},
      {validate::Metric::kMaxPositionError, CaseMetric::kWorstPositionError},
      {validate::Metric::kMaxHeadingErrorDeg, CaseMetric::kWorstHeadingErrorDeg},
  };
  for (const auto& [source, target] : worst_of) {
    const Spread spread = spread_of(runs, source);
    if (spread.count > 0) summary.metrics[target] = spread.worst;
  }
}

// With the physics check: how often the first replay passed, how many replays a run took, and
// what replays and repairs cost in units of one replay of the returned plan.
void add_physics_check_metrics(const std::vector<const RunResult*>& runs, CaseSummary& summary) {
  std::vector<double> overheads;
  int checked = 0;
  int first_try = 0;
  int replays = 0;
  for (const RunResult* run : runs) {
    if (run->replays == 0) continue;
    ++checked;
    first_try += run->first_try_passed ? 1 : 0;
    replays += run->replays;
    if (run->planned && run->replay_cpu_s > 0.0) {
      overheads.push_back(run->physics_check_cpu_s / run->replay_cpu_s);
    }
  }
  if (checked == 0) return;
  summary.metrics[CaseMetric::kFirstTryPassRate] = static_cast<double>(first_try) / summary.runs;
  summary.metrics[CaseMetric::kMeanReplays] = static_cast<double>(replays) / checked;
  if (overheads.empty()) return;
  std::sort(overheads.begin(), overheads.end());
  summary.metrics[CaseMetric::kPhysicsCheckOverheadP50] = overheads[(overheads.size() - 1) / 2];
  summary.metrics[CaseMetric::kPhysicsCheckOverheadMax] = overheads.back();
}

// Why runs failed, most frequent first: planning reasons, plan check failures, failed checks.
std::vector<std::string> failure_causes(const std::vector<const RunResult*>& runs) {
  std::map<std::string, int> counts;
  for (const RunResult* run : runs) {
    if (!run->planned) ++counts["no plan (" + run->plan_reason + ")"];
    if (!run->plan_valid) ++counts["plan fails check-plan"];
    if (!run->error.empty()) ++counts["replay error"];
    if (!run->first_failure.empty()) {
      // The check that failed first, with its diagnosis: what a person fixes first.
      ++counts[run->failure_class + ": " + run->first_failure];
      continue;
    }
    std::set<std::string> names;  // a check counts once per run
    for (const std::string& line : run->failed_checks) names.insert(line.substr(0, line.find(' ')));
    for (const std::string& name : names) ++counts[name];
  }
  std::vector<std::pair<std::string, int>> sorted(counts.begin(), counts.end());
  std::stable_sort(sorted.begin(), sorted.end(),
                   [](const auto& a, const auto& b) { return a.second > b.second; });
  std::vector<std::string> causes;
  for (const auto& [cause, count] : sorted)
    causes.push_back(cause + " (" + std::to_string(count) + ")");
  return causes;
}

CaseSummary summarize_case(const CaseInfo& info, const std::vector<RunResult>& all_runs) {
  CaseSummary summary;
  summary.info = info;
  summary.runs_expected = static_cast<int>(info.seeds.size());
  std::vector<const RunResult*> runs;
  for (const RunResult& run : all_runs) {
    if (run.case_name == info.name) runs.push_back(&run);
  }
  summary.runs = static_cast<int>(runs.size());
  for (const RunResult* run : runs) {
    summary.planned += run->planned ? 1 : 0;
    summary.invalid_plans += run->plan_valid ? 0 : 1;
    summary.validated += run->validated ? 1 : 0;
    summary.passed += run->passed() ? 1 : 0;
    summary.errors += run->error.empty() ? 0 : 1;
  }
  summary.failure_causes = failure_causes(runs);
  if (runs.empty()) return summary;
  const planner::BenchSummary planning = planning_statistics(runs);
  summary.metrics[CaseMetric::kPlanningSuccessRate] =
      static_cast<double>(summary.planned) / summary.runs;
  summary.metrics[CaseMetric::kInvalidPlans] = summary.invalid_plans;
  summary.metrics[CaseMetric::kCpuTimeP50] = planning.median_cpu_s;
  summary.metrics[CaseMetric::kCpuTimeP90] = planning.p90_cpu_s;
  if (summary.planned > 0) {
    summary.metrics[CaseMetric::kMeanRegrasps] = planning.mean_regrasps;
    const auto passed_validation = std::count_if(
        runs.begin(), runs.end(), [](const RunResult* r) { return r->validation_passed; });
    summary.metrics[CaseMetric::kValidationPassRate] =
        static_cast<double>(passed_validation) / summary.planned;
  }
  add_error_metrics(runs, summary);
  add_physics_check_metrics(runs, summary);
  return summary;
}

}  // namespace

int SuiteInfo::total_runs() const {
  int total = 0;
  for (const CaseInfo& info : cases) total += static_cast<int>(info.seeds.size());
  return total;
}

SuiteInfo describe_suite(const Suite& suite) {
  SuiteInfo info;
  info.name = suite.name;
  info.path = absolute_path(suite.path);
  info.baseline = absolute_path(suite.baseline_path);
  for (const RegressCase& c : suite.cases) {
    // Shown relative to the suite file, as the suite names it; absolute when it cannot be.
    std::string scene = c.scene_path.lexically_relative(suite.path.parent_path()).string();
    if (scene.empty()) scene = absolute_path(c.scene_path);
    info.cases.push_back({c.name, scene, c.profile, c.seeds, c.expect, c.note});
  }
  return info;
}

double Tolerance::allowed(double baseline) const {
  return absolute + relative * std::abs(baseline);
}

const std::vector<MetricDefinition>& case_metrics() {
  // Rates and plan validity are deterministic for a given seed (the planner stops on its
  // iteration cap long before its wall-clock budget), so any drop is news. CPU times measure a
  // shared machine and get a factor of two; pose errors move with every physics tweak and get
  // half their value plus a floor.
  static const std::vector<MetricDefinition> metrics = {
      {CaseMetric::kPlanningSuccessRate,
       "planning_success_rate",
       Better::kHigher,
       {0.0, 0.0},
       "runs that reached the goal"},
      {CaseMetric::kInvalidPlans,
       "invalid_plans",
       Better::kLower,
       {0.0, 0.0},
       "returned plans failing check-plan"},
      {CaseMetric::kValidationPassRate,
       "validation_pass_rate",
       Better::kHigher,
       {0.0, 0.0},
       "planned runs passing validation"},
      {CaseMetric::kCpuTimeP50,
       "cpu_time_p50_s",
       Better::kLower,
       {1.0, 1.0},
       "median planning CPU time"},
      {CaseMetric::kCpuTimeP90,
       "cpu_time_p90_s",
       Better::kLower,
       {1.0, 1.0},
       "90th percentile planning CPU time"},
      {CaseMetric::kMeanRegrasps,
       "mean_regrasps",
       Better::kLower,
       {0.5, 0.25},
       "regrasps on the returned paths"},
      {CaseMetric::kMeanFinalPositionError,
       "mean_final_position_error",
       Better::kLower,
       {0.05, 0.5},
       "final position error"},
      {CaseMetric::kWorstFinalPositionError,
       "worst_final_position_error",
       Better::kLower,
       {0.05, 0.5},
       "worst final position error"},
      {CaseMetric::kWorstFinalHeadingErrorDeg,
       "worst_final_heading_error_deg",
       Better::kLower,
       {0.25, 0.5},
       "worst final heading error"},
      {CaseMetric::kWorstPositionError,
       "worst_position_error",
       Better::kLower,
       {0.05, 0.5},
       "worst position error on the way"},
      {CaseMetric::kWorstHeadingErrorDeg,
       "worst_heading_error_deg",
       Better::kLower,
       {0.25, 0.5},
       "worst heading error on the way"},
      // Only with regress --physics-check.
      {CaseMetric::kFirstTryPassRate,
       "first_try_pass_rate",
       Better::kHigher,
       {0.0, 0.0},
       "runs whose first replay passed"},
      {CaseMetric::kMeanReplays,
       "mean_replays",
       Better::kLower,
       {0.5, 0.25},
       "replays per run of the physics check"},
      {CaseMetric::kPhysicsCheckOverheadP50,
       "physics_check_overhead_p50",
       Better::kLower,
       {1.0, 1.0},
       "median CPU of replays and repairs, in replays of the returned plan"},
      {CaseMetric::kPhysicsCheckOverheadMax,
       "physics_check_overhead_max",
       Better::kLower,
       {1.0, 1.0},
       "worst CPU of replays and repairs, in replays of the returned plan"},
  };
  return metrics;
}

const MetricDefinition& definition_of(CaseMetric metric) {
  const MetricDefinition& definition = case_metrics()[static_cast<std::size_t>(metric)];
  assert(definition.metric == metric);
  return definition;
}

std::string_view case_metric_name(CaseMetric metric) { return definition_of(metric).name; }

nlohmann::json case_metrics_to_json(const CaseMetrics& metrics) {
  nlohmann::json json = nlohmann::json::object();
  for (const auto& [metric, value] : metrics) json[std::string(case_metric_name(metric))] = value;
  return json;
}

const MetricDefinition* find_metric(std::string_view name) {
  for (const MetricDefinition& metric : case_metrics()) {
    if (metric.name == name) return &metric;
  }
  return nullptr;
}

std::vector<CaseSummary> summarize_cases(const RegressSummary& summary) {
  std::vector<CaseSummary> cases;
  for (const CaseInfo& info : summary.suite.cases)
    cases.push_back(summarize_case(info, summary.runs));
  return cases;
}

}  // namespace graspless::regress
