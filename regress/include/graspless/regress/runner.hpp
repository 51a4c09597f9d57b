#pragma once

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "graspless/regress/suite.hpp"

namespace graspless::regress {

// What one run of a case found. Everything the summary, the baseline comparison and a merge of
// shards need, so summary.json alone can be merged.
struct RunResult {
  int index = 0;
  std::string case_name;
  std::uint64_t seed = 0;
  // Planning.
  bool planned = false;
  std::string plan_reason;  // why planning failed ("time_limit", "max_iterations")
  double cpu_time_s = 0.0;
  int regrasps = 0;
  int waypoints = 0;
  bool plan_valid = true;  // check_plan accepted the returned plan
  std::string check_reason;
  // Replay and validation.
  bool validated = false;  // a replay ran and was validated
  bool validation_passed = false;
  std::map<validate::Metric, double> metrics;  // of the validation
  std::vector<std::string> failed_checks;      // one line per failed check, with where it failed
  // A failed validation's diagnosis: the check that failed first, its class (model, execution,
  // threshold) and the evidence; empty otherwise.
  std::string first_failure;
  std::string failure_class;
  std::string failure_evidence;
  std::string error;  // why the replay or validation could not run at all
  // With the physics check (RunOptions::physics_check_replays): replays run, whether the first
  // passed validation, the CPU of replays and repairs together, and of the last replay alone.
  int replays = 0;
  bool first_try_passed = false;
  double physics_check_cpu_s = 0.0;
  double replay_cpu_s = 0.0;
  double wall_time_s = 0.0;
  // Relative to the output folder; empty when not written.
  std::string folder;
  std::string report;
  std::string snapshot;

  bool passed() const { return planned && plan_valid && validated && validation_passed; }
};

struct RunProgress {
  int finished = 0;
  int total = 0;
  int failed = 0;
  const RunResult* last = nullptr;
};

struct RunOptions {
  int jobs = 1;
  bool video = false;
  bool snapshots = true;
  // Above 0: plan with the physics check (plan --physics-check), at most this many replays.
  int physics_check_replays = 0;
  // Shown in the footer of every run's report.
  std::string command_line;
  // Called after each finished run, serialised (never two at once).
  std::function<void(const RunProgress&)> on_run;
  const std::atomic<bool>* cancel = nullptr;
};

// Plans, checks, replays and validates each of `runs`, `jobs` at a time, and writes plan.json,
// validation.json, snapshots and report.html into out/<case>/seed-<n>/. Results come back in the
// order of `runs` and do not depend on `jobs` (apart from measured times). Runs cut short by
// `cancel` are left out; the ones that finished are kept.
std::vector<RunResult> run_suite(const Suite& suite, const std::vector<RunSpec>& runs,
                                 const std::filesystem::path& out, const RunOptions& options);

}  // namespace graspless::regress
