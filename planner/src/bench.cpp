#include "graspless/planner/bench.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <nlohmann/json.hpp>
#include <numeric>
#include <thread>

#include "graspless/model/thread_cpu_time.hpp"
#include "graspless/model/worker_pool.hpp"
#include "graspless/planner/gmrrt.hpp"
#include "graspless/planner/move_checker.hpp"
#include "graspless/planner/path_simplifier.hpp"
#include "graspless/planner/plan_checker.hpp"
#include "graspless/planner/random.hpp"

namespace graspless::planner {
namespace {

TrialResult run_trial(const Scene& scene, const BenchOptions& options, int index) {
  PlannerOptions planner;
  planner.seed = derive_seed(options.seed, static_cast<std::uint64_t>(index));  // global index
  planner.profile = options.profile;
  planner.time_limit_s = options.time_limit_s;
  planner.max_iterations = options.max_iterations;
  planner.cancel = options.cancel;
  const Plan plan =
      options.planner ? options.planner(scene, planner) : plan_manipulation(scene, planner);
  TrialResult result;
  result.index = index;
  result.seed = *planner.seed;
  result.reached = plan.reached;
  result.reason = plan.reason;
  result.stats = plan.stats;
  if (plan.reached && plan.stats.path_length == 0.0 && plan.stats.search_path_length == 0.0) {
    // A planner without a simplifier returns the path its search found.
    const PathMeasure path = measure_path(plan.path, plan.scene.planner.weights);
    result.stats.search_path_length = result.stats.path_length = path.length;
    result.stats.search_rotation = result.stats.rotation = path.rotation;
    result.stats.path_regrasps = path.regrasps;
  }
  result.path_waypoints = static_cast<int>(plan.path.size());
  if (plan.reached) {
    const double check_start = thread_cpu_seconds();
    const PlanCheck check = check_plan(plan);
    result.check_cpu_s = thread_cpu_seconds() - check_start;
    result.plan_valid = check.valid;
    if (!check.valid) {
      result.check_reason = "waypoint " + std::to_string(check.waypoint) + ": " + check.reason;
    }
  }
  return result;
}

// Linear interpolation between closest ranks.
double percentile(std::vector<double> values, double fraction) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double rank = fraction * static_cast<double>(values.size() - 1);
  const auto lower = static_cast<std::size_t>(std::floor(rank));
  const std::size_t upper = std::min(lower + 1, values.size() - 1);
  return values[lower] + (rank - static_cast<double>(lower)) * (values[upper] - values[lower]);
}

double mean(const std::vector<double>& values) {
  if (values.empty()) return 0.0;
  return std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
}

// The sample standard deviation over the root of the count; 0 with fewer than two values.
double standard_error(const std::vector<double>& values, double mean_value) {
  if (values.size() < 2) return 0.0;
  double squares = 0.0;
  for (const double v : values) squares += (v - mean_value) * (v - mean_value);
  const auto n = static_cast<double>(values.size());
  return std::sqrt(squares / (n - 1.0) / n);
}

void summarize_paths(const std::vector<TrialResult>& trials, BenchSummary& summary) {
  std::vector<double> search_length, length, search_rotation, rotation, regrasps, simplify;
  double search_cpu = 0.0;
  for (const TrialResult& trial : trials) {
    if (!trial.reached) continue;
    const PlanStats& s = trial.stats;
    search_length.push_back(s.search_path_length);
    length.push_back(s.path_length);
    search_rotation.push_back(s.search_rotation);
    rotation.push_back(s.rotation);
    regrasps.push_back(s.path_regrasps);
    simplify.push_back(s.simplify_cpu_s);
    search_cpu += s.cpu_time_s;
    if (s.path_regrasps > s.regrasps) ++summary.more_regrasps;
  }
  summary.mean_search_length = mean(search_length);
  summary.median_search_length = percentile(search_length, 0.5);
  summary.mean_path_length = mean(length);
  summary.median_path_length = percentile(length, 0.5);
  summary.mean_search_rotation = mean(search_rotation);
  summary.mean_rotation = mean(rotation);
  summary.mean_path_regrasps = mean(regrasps);
  summary.mean_simplify_cpu_s = mean(simplify);
  summary.max_simplify_cpu_s =
      simplify.empty() ? 0.0 : *std::max_element(simplify.begin(), simplify.end());
  const double simplify_cpu = std::accumulate(simplify.begin(), simplify.end(), 0.0);
  summary.simplify_share = search_cpu > 0.0 ? simplify_cpu / search_cpu : 0.0;
}

}  // namespace

std::vector<TrialResult> run_bench(const Scene& scene, const BenchOptions& options) {
  std::vector<std::optional<TrialResult>> slots(static_cast<std::size_t>(options.trials));
  std::mutex report_mutex;
  int finished = 0;
  run_in_parallel(
      options.trials, options.jobs,
      [&](int slot) {
        TrialResult result = run_trial(scene, options, options.first_trial + slot);
        if (result.reason == "interrupted") return false;
        const std::lock_guard<std::mutex> lock(report_mutex);
        slots[static_cast<std::size_t>(slot)] = std::move(result);
        ++finished;
        if (options.on_trial) options.on_trial(finished, options.trials);
        return true;
      },
      options.cancel);
  std::vector<TrialResult> results;
  for (auto& slot : slots) {
    if (slot) results.push_back(std::move(*slot));
  }
  return results;
}

BenchSummary summarize(const std::vector<TrialResult>& trials) {
  BenchSummary summary;
  summary.trials = static_cast<int>(trials.size());
  std::vector<double> cpu;
  std::vector<double> ratios;
  for (const TrialResult& trial : trials) {
    cpu.push_back(trial.stats.cpu_time_s);
    if (!trial.plan_valid) ++summary.invalid_plans;
    if (!trial.reached) continue;
    ++summary.reached;
    if (trial.check_cpu_s > 0.0) ratios.push_back(trial.stats.cpu_time_s / trial.check_cpu_s);
    summary.mean_regrasps += trial.stats.regrasps;
    summary.mean_candidates_per_face += trial.stats.candidates_per_face;
    summary.mean_samples += static_cast<double>(trial.stats.samples);
    summary.mean_tree_nodes += static_cast<double>(trial.stats.tree_nodes);
    summary.mean_step_checks += static_cast<double>(trial.stats.step_checks);
    summary.mean_lp_solves += static_cast<double>(trial.stats.lp_solves);
    summary.step_outcomes += trial.stats.step_outcomes;
  }
  if (summary.reached > 0) {
    const double n = summary.reached;
    summary.mean_regrasps /= n;
    summary.mean_candidates_per_face /= n;
    summary.mean_samples /= n;
    summary.mean_tree_nodes /= n;
    summary.mean_step_checks /= n;
    summary.mean_lp_solves /= n;
  }
  double check_seconds = 0.0;
  for (const TrialResult& trial : trials) {
    if (trial.reached) check_seconds += trial.stats.step_check_s;
  }
  if (summary.mean_step_checks > 0.0) {
    const double checks = summary.mean_step_checks * summary.reached;
    summary.step_check_us = 1e6 * check_seconds / checks;
    summary.lp_solves_per_check = summary.mean_lp_solves / summary.mean_step_checks;
  }
  summarize_paths(trials, summary);
  if (!ratios.empty()) {
    summary.mean_plan_to_check_ratio =
        std::accumulate(ratios.begin(), ratios.end(), 0.0) / static_cast<double>(ratios.size());
    summary.median_plan_to_check_ratio = percentile(ratios, 0.5);
  }
  if (!cpu.empty()) {
    summary.mean_cpu_s = mean(cpu);
    summary.mean_cpu_standard_error_s = standard_error(cpu, summary.mean_cpu_s);
    summary.median_cpu_s = percentile(cpu, 0.5);
    summary.p90_cpu_s = percentile(cpu, 0.9);
    summary.p95_cpu_s = percentile(cpu, 0.95);
    summary.min_cpu_s = *std::min_element(cpu.begin(), cpu.end());
    summary.max_cpu_s = *std::max_element(cpu.begin(), cpu.end());
  }
  return summary;
}

std::optional<PaperRow> paper_row_for(const Scene& scene) {
  const auto same = [](const Pose& a, const Pose& b) {
    return std::abs(a.x - b.x) < 1e-9 && std::abs(a.y - b.y) < 1e-9 &&
           std::abs(a.theta - b.theta) < 1e-9;
  };
  if (same(scene.start, {10, 10, 0}) && same(scene.goal, {50, 50, kPi / 2}) &&
      scene.obstacles.empty()) {
    return PaperRow{"Plan A (paper)", 13.0, 0.180, 78.8, 1.50, 4.08, 25.8};
  }
  if (same(scene.start, {50, 10, 0}) && same(scene.goal, {50, 60, 0}) &&
      scene.obstacles.size() == 1) {
    return PaperRow{"Plan B (paper)", 15.1, 0.936, 57.0, 2.31, 5.62, 47.1};
  }
  return std::nullopt;
}

namespace {

std::string format_path_line(const Scene& scene, const BenchSummary& s) {
  const double straight = pose_distance(scene.planner.weights, scene.start, scene.goal);
  const auto ratio = [straight](double length) { return straight > 0.0 ? length / straight : 0.0; };
  char line[640];
  std::snprintf(
      line, sizeof line,
      "path length d (straight line %.2f): search mean %.2f, median %.2f (%.2fx); "
      "simplified mean %.2f, median %.2f (%.2fx), median %.0f%% shorter; rotation "
      "%.2f -> %.2f rad; regrasps %.2f -> %.2f (%d trials with more); simplification "
      "CPU mean %.4fs, max %.4fs, %.1f%% of the search's\n",
      straight, s.mean_search_length, s.median_search_length, ratio(s.median_search_length),
      s.mean_path_length, s.median_path_length, ratio(s.median_path_length),
      s.median_search_length > 0.0 ? 100.0 * (1.0 - s.median_path_length / s.median_search_length)
                                   : 0.0,
      s.mean_search_rotation, s.mean_rotation, s.mean_regrasps, s.mean_path_regrasps,
      s.more_regrasps, s.mean_simplify_cpu_s, s.max_simplify_cpu_s, 100.0 * s.simplify_share);
  return line;
}

}  // namespace

std::string format_bench_table(const Scene& scene, const std::string& label,
                               const BenchSummary& s) {
  std::string out;
  char line[512];
  std::snprintf(line, sizeof line, "%-22s %9s %9s %9s %9s %9s %9s %9s %9s %8s %10s %8s\n",
                "problem", "success", "mean CPU", "median", "p90", "p95", "min", "max", "regrasps",
                "cand/face", "samples", "nodes");
  out += line;
  const double rate = s.trials == 0 ? 0.0 : 100.0 * s.reached / s.trials;
  std::snprintf(
      line, sizeof line,
      "%-22s %8.1f%% %8.4fs %8.4fs %8.4fs %8.4fs %8.4fs %8.4fs %9.2f %9.2f %10.1f %8.1f\n",
      label.c_str(), rate, s.mean_cpu_s, s.median_cpu_s, s.p90_cpu_s, s.p95_cpu_s, s.min_cpu_s,
      s.max_cpu_s, s.mean_regrasps, s.mean_candidates_per_face, s.mean_samples, s.mean_tree_nodes);
  out += line;
  if (const auto paper = paper_row_for(scene)) {
    std::snprintf(line, sizeof line,
                  "%-22s %9s %7.1fmin %9s %9s %9s %6.3fmin %6.1fmin %9.2f %9.2f %10.1f %8s\n",
                  paper->name.c_str(), "100 runs", paper->mean_cpu_min, "-", "-", "-",
                  paper->min_cpu_min, paper->max_cpu_min, paper->regrasps,
                  paper->candidates_per_face, paper->samples, "-");
    out += line;
    if (s.mean_cpu_s > 0.0) {
      std::snprintf(line, sizeof line,
                    "mean CPU time %.0fx below the paper's (a Pentium 4 then, this machine now)\n",
                    paper->mean_cpu_min * 60.0 / s.mean_cpu_s);
      out += line;
    }
  }
  if (s.trials >= 2) {
    // The normal approximation of the mean's interval needs some trials (Student's t for two is
    // 12.7, not 2).
    std::snprintf(line, sizeof line, "mean CPU %.4fs, standard error %.4fs%s\n", s.mean_cpu_s,
                  s.mean_cpu_standard_error_s,
                  s.trials >= 30 ? " (over other seeds, a 95 % interval for the mean is about "
                                   "twice that either side)"
                                 : "");
    out += line;
  }
  std::snprintf(line, sizeof line,
                "trials %d, reached %d, plans failing check-plan %d; mean step checks %.0f, LP "
                "solves %.0f (per step check %.1f us, %.1f LP solves); planning / checking the "
                "returned path: median %.1fx, mean %.1fx\n",
                s.trials, s.reached, s.invalid_plans, s.mean_step_checks, s.mean_lp_solves,
                s.step_check_us, s.lp_solves_per_check, s.median_plan_to_check_ratio,
                s.mean_plan_to_check_ratio);
  out += line;
  out += format_path_line(scene, s);
  out += format_step_outcomes(s.step_outcomes) + "\n";
  return out;
}

std::string format_step_outcomes(const StepOutcomeCounts& counts) {
  const std::int64_t total = counts.total();
  std::string out = "step checks by outcome:";
  char part[96];
  for (int i = 0; i < kStepOutcomeCount; ++i) {
    const auto outcome = static_cast<StepOutcome>(i);
    const double share = total == 0 ? 0.0 : 100.0 * static_cast<double>(counts[outcome]) / total;
    std::snprintf(part, sizeof part, "%s %s %.1f%%", i == 0 ? "" : ",",
                  std::string(to_string(outcome)).c_str(), share);
    out += part;
  }
  return out;
}

nlohmann::json bench_to_json(const std::string& label, const BenchSummary& s,
                             const std::vector<TrialResult>& trials) {
  nlohmann::json rows = nlohmann::json::array();
  for (const TrialResult& t : trials) {
    nlohmann::json row = plan_stats_to_json(t.stats);
    row.update({{"index", t.index},
                {"seed", t.seed},
                {"reached", t.reached},
                {"reason", t.reason},
                {"path_waypoints", t.path_waypoints},
                {"plan_valid", t.plan_valid},
                {"check_reason", t.check_reason},
                {"check_cpu_s", t.check_cpu_s}});
    rows.push_back(std::move(row));
  }
  return {{"problem", label},
          {"summary",
           {{"trials", s.trials},
            {"reached", s.reached},
            {"invalid_plans", s.invalid_plans},
            {"mean_cpu_s", s.mean_cpu_s},
            {"mean_cpu_standard_error_s", s.mean_cpu_standard_error_s},
            {"median_cpu_s", s.median_cpu_s},
            {"p90_cpu_s", s.p90_cpu_s},
            {"p95_cpu_s", s.p95_cpu_s},
            {"min_cpu_s", s.min_cpu_s},
            {"max_cpu_s", s.max_cpu_s},
            {"mean_regrasps", s.mean_regrasps},
            {"mean_candidates_per_face", s.mean_candidates_per_face},
            {"mean_samples", s.mean_samples},
            {"mean_tree_nodes", s.mean_tree_nodes},
            {"step_check_us", s.step_check_us},
            {"lp_solves_per_check", s.lp_solves_per_check},
            {"mean_plan_to_check_ratio", s.mean_plan_to_check_ratio},
            {"median_plan_to_check_ratio", s.median_plan_to_check_ratio},
            {"step_outcomes", step_outcomes_to_json(s.step_outcomes)},
            {"mean_search_path_length", s.mean_search_length},
            {"median_search_path_length", s.median_search_length},
            {"mean_path_length", s.mean_path_length},
            {"median_path_length", s.median_path_length},
            {"mean_search_rotation", s.mean_search_rotation},
            {"mean_rotation", s.mean_rotation},
            {"mean_path_regrasps", s.mean_path_regrasps},
            {"more_regrasps", s.more_regrasps},
            {"mean_simplify_cpu_s", s.mean_simplify_cpu_s},
            {"max_simplify_cpu_s", s.max_simplify_cpu_s},
            {"simplify_share", s.simplify_share}}},
          {"trials", rows}};
}

}  // namespace graspless::planner
