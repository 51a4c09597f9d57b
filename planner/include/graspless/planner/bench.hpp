#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "graspless/model/plan.hpp"
#include "graspless/model/scene.hpp"
#include "graspless/planner/gmrrt.hpp"

namespace graspless::planner {

struct TrialResult {
  int index = 0;
  std::uint64_t seed = 0;
  bool reached = false;
  std::string reason;
  PlanStats stats;
  int path_waypoints = 0;
  bool plan_valid = true;  // the returned plan passed check_plan
  std::string check_reason;
  // CPU time of checking the returned path once: the least any planner that checks every step
  // of its answer must spend.
  double check_cpu_s = 0.0;
};

struct BenchOptions {
  int trials = 100;
  // The trials run are first_trial .. first_trial + trials - 1: a shard of a larger bench, whose
  // trials are those the whole bench would run with these indices.
  int first_trial = 0;
  int jobs = 1;
  std::uint64_t seed = 1;
  std::optional<std::string> profile;
  std::optional<double> time_limit_s;
  std::optional<std::int64_t> max_iterations;
  // Called after each finished trial (from worker threads, serialised by the runner).
  std::function<void(int finished, int total)> on_trial;
  const std::atomic<bool>* cancel = nullptr;
  // The planner under test; empty for GMRRT (plan_manipulation with `profile`). Called from the
  // worker threads, once per trial.
  std::function<Plan(const Scene&, const PlannerOptions&)> planner;
};

// Trial i plans with seed derive_seed(options.seed, i), so results do not depend on `jobs` nor on
// how the trials are split into shards.
// Trials not run because of `cancel` are left out of the result.
std::vector<TrialResult> run_bench(const Scene& scene, const BenchOptions& options);

struct BenchSummary {
  int trials = 0;
  int reached = 0;
  int invalid_plans = 0;
  double mean_cpu_s = 0.0;
  // The mean's standard error: the trials' sample standard deviation over the root of their
  // count (0 with fewer than two). A few long trials carry much of the mean, so this says how
  // far another set of seeds could move it.
  double mean_cpu_standard_error_s = 0.0;
  double median_cpu_s = 0.0;
  double p90_cpu_s = 0.0;
  double p95_cpu_s = 0.0;
  double min_cpu_s = 0.0;
  double max_cpu_s = 0.0;
  // Means over the trials that reached the goal.
  double mean_regrasps = 0.0;
  double mean_candidates_per_face = 0.0;
  double mean_samples = 0.0;
  double mean_tree_nodes = 0.0;
  double mean_step_checks = 0.0;
  double mean_lp_solves = 0.0;
  // Per step check of the search, over the reached trials: time and LP solves.
  double step_check_us = 0.0;
  double lp_solves_per_check = 0.0;
  StepOutcomeCounts step_outcomes;  // summed over the reached trials
  // Mean over reached trials of planning CPU time / CPU time of checking the returned path.
  double mean_plan_to_check_ratio = 0.0;
  double median_plan_to_check_ratio = 0.0;
  // The returned paths, over the reached trials: as the search found them and simplified.
  double mean_search_length = 0.0;
  double median_search_length = 0.0;
  double mean_path_length = 0.0;
  double median_path_length = 0.0;
  double mean_search_rotation = 0.0;
  double mean_rotation = 0.0;
  double mean_path_regrasps = 0.0;
  int more_regrasps = 0;  // trials whose simplified path has more regrasps than the search's
  double mean_simplify_cpu_s = 0.0;
  double max_simplify_cpu_s = 0.0;
  // Total simplification CPU time over total search CPU time.
  double simplify_share = 0.0;
};

BenchSummary summarize(const std::vector<TrialResult>& trials);

// The paper's Table 1 row for this scene's start and goal, if it is one of the paper's problems.
struct PaperRow {
  std::string name;
  double mean_cpu_min;
  double min_cpu_min;
  double max_cpu_min;
  double regrasps;
  double candidates_per_face;
  double samples;
};
std::optional<PaperRow> paper_row_for(const Scene& scene);

std::string format_bench_table(const Scene& scene, const std::string& label,
                               const BenchSummary& summary);
// "step checks by outcome: accepted 41.2%, object_collision 3.0%, ...": each outcome's share.
std::string format_step_outcomes(const StepOutcomeCounts& counts);
nlohmann::json bench_to_json(const std::string& label, const BenchSummary& summary,
                             const std::vector<TrialResult>& trials);

// What makes bench runs parts of one bench: the same scene, planner, base seed and budget.
struct BenchIdentity {
  std::string problem;
  std::string planner;
  std::string scene_digest;  // sha256 of the scene's canonical JSON
  std::uint64_t seed = 0;
  std::optional<std::string> profile;
  std::optional<double> time_limit_s;
  std::optional<std::int64_t> max_iterations;
  int first_trial = 0;  // the range this run covers: [first_trial, end_trial)
  int end_trial = 0;

  bool same_bench(const BenchIdentity& other) const;
};
std::string scene_digest(const Scene& scene);
void add_identity(nlohmann::json& run, const BenchIdentity& identity);

// A run read back from bench --json: its identity and trials. Throws InputError naming the
// source and the key.
struct BenchRun {
  BenchIdentity identity;
  std::vector<TrialResult> trials;
};
BenchRun parse_bench_run(const nlohmann::json& json, std::string_view source);

// Shards of one bench into the run the whole bench would have been: trials in index order, the
// summary recomputed. Throws InputError when they belong to different benches, overlap or leave
// a gap.
BenchRun merge_bench_runs(std::vector<BenchRun> shards);

}  // namespace graspless::planner
