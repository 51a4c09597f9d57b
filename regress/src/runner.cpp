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
#include "graspless/physics_check/pipeline.hpp"
#include "graspless/report/bundle.hpp"
#include "graspless/validate/validate.hpp"

namespace graspless::regress {
namespace {

namespace fs = std::filesystem;

// Snapshots are for a glance from index.html, so they are smaller and less antialiased than the
// report's defaults: software rendering is a real share of a run's time.
constexpr int kSnapshotWidth = 640;
constexpr int kSnapshotHeight = 360;
constexpr int kSnapshotSamples = 2;

physics_check::PipelineOptions pipeline_options(const RegressCase& regress_case, std::uint64_t seed,
                                                const RunOptions& options) {
  physics_check::PipelineOptions pipeline;
  pipeline.planner.seed = seed;
  pipeline.planner.profile.emplace(regress_case.profile);
  pipeline.planner.max_iterations = regress_case.max_iterations;
  pipeline.planner.time_limit_s = regress_case.time_limit_s;
  pipeline.physics_check_replays = options.physics_check_replays;
  pipeline.replay.max_wall_time_s = regress_case.replay_time_limit_s;
  pipeline.thresholds = regress_case.thresholds;
  pipeline.cancel = options.cancel;
  return pipeline;
}

void record_physics_check(const physics_check::PipelineResult& run, RunResult& result) {
  const auto& record = run.plan.physics_check;
  if (!record) return;
  result.replays = record->replays;
  result.first_try_passed = record->failures.empty() && record->passed;
  result.physics_check_cpu_s = record->cpu_time_s;
  if (run.trace) result.replay_cpu_s = run.trace->stats.cpu_time_s;
}

void record_plan(const physics_check::PipelineResult& run, RunResult& result) {
  const Plan& plan = run.plan;
  result.planned = plan.reached;
  result.plan_reason = plan.reason;
  result.cpu_time_s = plan.stats.cpu_time_s;
  result.regrasps = plan.stats.regrasps;
  result.waypoints = static_cast<int>(plan.path.size());
  if (!plan.reached) return;
  result.plan_valid = run.check.valid;
  if (!run.check.valid) {
    result.check_reason =
        "waypoint " + std::to_string(run.check.waypoint) + ": " + run.check.reason;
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
    physics_check::PipelineResult run = physics_check::plan_replay_validate(
        regress_case.scene, pipeline_options(regress_case, spec.seed, options_));
    if (run.outcome == physics_check::PipelineOutcome::kInterruptedPlanning ||
        run.outcome == physics_check::PipelineOutcome::kInterruptedReplay) {
      return std::nullopt;
    }
    const Plan& plan = run.plan;
    // A replay that threw inside the physics check leaves no plan to keep.
    if (!plan.path.empty() || run.outcome != physics_check::PipelineOutcome::kReplayError) {
      save_plan(plan, folder / "plan.json");
    }
    record_plan(run, result);
    record_physics_check(run, result);
    result.error = run.error;
    if (run.validation) {
      validate::save_validation(*run.validation, folder / "validation.json");
      record_validation(*run.validation, result);
    }
    if (!plan.path.empty()) {
      write_report(regress_case, plan, run.trace ? &*run.trace : nullptr,
                   run.validation ? &*run.validation : nullptr, folder, result);
    }
    result.wall_time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return result;
  }

 private:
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
