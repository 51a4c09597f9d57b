#include "graspless/regress/runner.hpp"

#include <algorithm>
#include <chrono>
#include <exception>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include "graspless/model/plan.hpp"
#include "graspless/model/worker_pool.hpp"
#include "graspless/physics_check/physics_check.hpp"
#include "graspless/planner/gmrrt.hpp"
#include "graspless/planner/plan_checker.hpp"
#include "graspless/report/bundle.hpp"
#include "graspless/sim/replay.hpp"
#include "graspless/validate/validate.hpp"

namespace graspless::regress {
namespace {

namespace fs = std::filesystem;

// Thrown from the replay's progress callback when the run is cancelled; the Bullet world is an
// RAII object, so unwinding releases it.
struct ReplayCancelled {};

// Snapshots are for a glance from index.html, so they are smaller and less antialiased than the
// report's defaults: software rendering is a real share of a run's time.
constexpr int kSnapshotWidth = 640;
constexpr int kSnapshotHeight = 360;
constexpr int kSnapshotSamples = 2;

bool cancelled(const RunOptions& options) {
  return options.cancel != nullptr && options.cancel->load();
}

PlannerOptions planner_options(const RegressCase& regress_case, std::uint64_t seed,
                               const RunOptions& options) {
  PlannerOptions planner{};
  planner.seed = seed;
  planner.profile.emplace(regress_case.profile);
  planner.max_iterations = regress_case.max_iterations;
  planner.time_limit_s = regress_case.time_limit_s;
  planner.cancel = options.cancel;
  return planner;
}

sim::ReplayOptions replay_options(const RegressCase& regress_case) {
  sim::ReplayOptions replay;
  replay.max_wall_time_s = regress_case.replay_time_limit_s;
  return replay;
}

void record_physics_check(const PhysicsChecked& checked, RunResult& result) {
  const auto& record = checked.plan.physics_check;
  if (!record) return;
  result.replays = record->replays;
  result.first_try_passed = record->failures.empty() && record->passed;
  result.physics_check_cpu_s = record->cpu_time_s;
  if (checked.trace) result.replay_cpu_s = checked.trace->stats.cpu_time_s;
}

void record_plan(const Plan& plan, RunResult& result) {
  result.planned = plan.reached;
  result.plan_reason = plan.reason;
  result.cpu_time_s = plan.stats.cpu_time_s;
  result.regrasps = plan.stats.regrasps;
  result.waypoints = static_cast<int>(plan.path.size());
  if (!plan.reached) return;
  const PlanCheck check = check_plan(plan);
  result.plan_valid = check.valid;
  if (!check.valid) {
    result.check_reason = "waypoint " + std::to_string(check.waypoint) + ": " + check.reason;
  }
}

void record_validation(const validate::Validation& validation, RunResult& result) {
  result.validated = true;
  result.validation_passed = validation.passed;
  result.metrics = validation.metrics;
  std::istringstream lines(validate::describe_failures(validation));
  for (std::string line; std::getline(lines, line);) result.failed_checks.push_back(line);
  if (validation.diagnosis) {
    result.first_failure = validation.diagnosis->check;
    result.failure_class = validate::to_string(validation.diagnosis->classification);
    result.failure_evidence = validation.diagnosis->evidence;
  }
}

std::string relative_to(const fs::path& path, const fs::path& out) {
  return path.lexically_relative(out).generic_string();
}

// Runs one case and seed. Returns nothing when cancelled before it finished.
class RunExecutor {
 public:
  RunExecutor(const Suite& suite, const fs::path& out, const RunOptions& options,
              std::mutex& render_mutex)
      : suite_(suite), out_(out), options_(options), render_mutex_(render_mutex) {}

  std::optional<RunResult> run(const RunSpec& spec) const {
    const auto start = std::chrono::steady_clock::now();
    const RegressCase& regress_case = suite_.cases[static_cast<std::size_t>(spec.case_index)];
    RunResult result;
    result.index = spec.index;
    result.case_name = regress_case.name;
    result.seed = spec.seed;
    const fs::path folder = out_ / regress_case.name / ("seed-" + std::to_string(spec.seed));
    fs::create_directories(folder);
    result.folder = relative_to(folder, out_);
    if (options_.physics_check_replays > 0) {
      if (!run_physics_checked(regress_case, spec.seed, folder, result)) return std::nullopt;
    } else {
      const Plan plan =
          plan_manipulation(regress_case.scene, planner_options(regress_case, spec.seed, options_));
      if (plan.reason == "interrupted") return std::nullopt;
      save_plan(plan, folder / "plan.json");
      record_plan(plan, result);
      if (plan.reached && !replay_and_report(regress_case, plan, folder, result)) {
        return std::nullopt;
      }
    }
    result.wall_time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return result;
  }

 private:
  // The physics check replays as it plans; its last replay is the run's. False when cancelled.
  bool run_physics_checked(const RegressCase& regress_case, std::uint64_t seed,
                           const fs::path& folder, RunResult& result) const {
    PhysicsCheckOptions check;
    check.max_replays = options_.physics_check_replays;
    check.replay = replay_options(regress_case);
    check.thresholds = regress_case.thresholds;
    check.on_replay_progress = [this](const sim::ReplayProgress&) {
      if (cancelled(options_)) throw ReplayCancelled{};
    };
    std::optional<PhysicsChecked> checked;
    try {
      checked = plan_with_physics_check(regress_case.scene,
                                        planner_options(regress_case, seed, options_), check);
    } catch (const ReplayCancelled&) {
      return false;
    }
    const Plan& plan = checked->plan;
    if (plan.reason == "interrupted") return false;
    save_plan(plan, folder / "plan.json");
    record_plan(plan, result);
    record_physics_check(*checked, result);
    if (checked->validation) {
      validate::save_validation(*checked->validation, folder / "validation.json");
      record_validation(*checked->validation, result);
    }
    if (!plan.path.empty()) {
      write_report(regress_case, plan, checked->trace ? &*checked->trace : nullptr,
                   checked->validation ? &*checked->validation : nullptr, folder, result);
    }
    return true;
  }

  // False when cancelled mid-replay.
  bool replay_and_report(const RegressCase& regress_case, const Plan& plan, const fs::path& folder,
                         RunResult& result) const {
    std::optional<motion::Trace> trace;
    std::optional<validate::Validation> validation;
    try {
      trace =
          sim::replay_plan(plan, replay_options(regress_case), [this](const sim::ReplayProgress&) {
            if (cancelled(options_)) throw ReplayCancelled{};
          });
      validation = validate::validate_trace(plan, *trace, regress_case.thresholds);
      validate::save_validation(*validation, folder / "validation.json");
      record_validation(*validation, result);
    } catch (const ReplayCancelled&) {
      return false;
    } catch (const std::exception& error) {
      result.error = std::string("replay or validation: ") + error.what();
    }
    write_report(regress_case, plan, trace ? &*trace : nullptr, validation ? &*validation : nullptr,
                 folder, result);
    return true;
  }

  // The report is a convenience: failing to draw it is recorded, never fatal to the run.
  void write_report(const RegressCase& regress_case, const Plan& plan, const motion::Trace* trace,
                    const validate::Validation* validation, const fs::path& folder,
                    RunResult& result) const {
    report::BundleOptions bundle;
    bundle.width = kSnapshotWidth;
    bundle.height = kSnapshotHeight;
    bundle.samples = kSnapshotSamples;
    bundle.snapshots = options_.snapshots;
    bundle.video = options_.video;
    bundle.video_path = "replay.mp4";
    bundle.command_line = options_.command_line;
    bundle.title = suite_.name + ": " + regress_case.name + ", seed " + std::to_string(plan.seed);
    bundle.inputs = {{"scene", regress_case.scene_path.string()},
                     {"plan", "plan.json"},
                     {"validation", validation ? "validation.json" : "(none)"}};
    bundle.cancel = options_.cancel;
    try {
      // The off-screen renderer is not known to be safe with two contexts at once.
      const std::lock_guard<std::mutex> lock(render_mutex_);
      const report::BundleResult written =
          report::write_report_bundle(plan, trace, validation, folder, bundle);
      if (written.report) result.report = relative_to(*written.report, out_);
      // The last snapshot is the top view at the goal, which shows the planned and the
      // simulated path: the most telling thumbnail.
      if (!written.snapshots.empty()) result.snapshot = relative_to(written.snapshots.back(), out_);
    } catch (const std::exception& error) {
      if (result.error.empty()) result.error = std::string("report: ") + error.what();
    }
  }

  const Suite& suite_;
  fs::path out_;
  const RunOptions& options_;
  std::mutex& render_mutex_;
};

}  // namespace

std::vector<RunResult> run_suite(const Suite& suite, const std::vector<RunSpec>& runs,
                                 const fs::path& out, const RunOptions& options) {
  std::vector<std::optional<RunResult>> slots(runs.size());
  std::mutex render_mutex;
  std::mutex report_mutex;
  RunProgress progress;
  progress.total = static_cast<int>(runs.size());
  const RunExecutor executor(suite, out, options, render_mutex);
  // An I/O failure in a run stops the pool and comes back here as its exception.
  run_in_parallel(
      static_cast<int>(runs.size()), options.jobs,
      [&](int index) {
        const auto slot = static_cast<std::size_t>(index);
        std::optional<RunResult> result = executor.run(runs[slot]);
        if (!result) return false;
        const std::lock_guard<std::mutex> lock(report_mutex);
        slots[slot] = std::move(result);
        ++progress.finished;
        if (!slots[slot]->passed()) ++progress.failed;
        progress.last = &*slots[slot];
        if (options.on_run) options.on_run(progress);
        return true;
      },
      options.cancel);
  std::vector<RunResult> results;
  for (std::optional<RunResult>& slot : slots) {
    if (slot) results.push_back(std::move(*slot));
  }
  return results;
}

}  // namespace graspless::regress
