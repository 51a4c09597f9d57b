#include "graspless/physics_check/pipeline.hpp"

#include <atomic>
#include <exception>
#include <future>
#include <utility>

#include "checked_trace.hpp"

namespace graspless::physics_check {
namespace {

// Thrown from the replay's progress callback when `cancel` is set; the Bullet world is an RAII
// object, so unwinding releases it.
struct ReplayCancelled {};

bool cancelled(const PipelineOptions& options) {
  return options.cancel != nullptr && options.cancel->load();
}

sim::ProgressCallback cancellable(const PipelineOptions& options) {
  return [&options](const sim::ReplayProgress& progress) {
    if (cancelled(options)) throw ReplayCancelled{};
    if (options.on_replay_progress) options.on_replay_progress(progress);
  };
}

planner::PlannerOptions planner_options(const PipelineOptions& options) {
  planner::PlannerOptions planner = options.planner;
  planner.cancel = options.cancel;
  return planner;
}

// The physics check has replayed and validated its last plan already.
PipelineResult physics_checked(const Scene& scene, const PipelineOptions& options) {
  PhysicsCheckOptions check;
  check.max_replays = options.physics_check_replays;
  check.replay = options.replay;
  check.thresholds = options.thresholds;
  check.on_replay_progress = cancellable(options);
  check.on_verdict = options.on_verdict;
  PipelineResult result;
  try {
    PhysicsChecked checked = plan_with_physics_check(scene, planner_options(options), check);
    result.plan = std::move(checked.plan);
    result.trace = std::move(checked.trace);
    result.trace_file = std::move(checked.trace_file);
    result.validation = std::move(checked.validation);
  } catch (const ReplayCancelled&) {
    result.outcome = PipelineOutcome::kInterruptedPlanning;
    return result;
  } catch (const std::exception& error) {
    result.outcome = PipelineOutcome::kReplayError;
    result.error = std::string("replay or validation: ") + error.what();
    return result;
  }
  if (result.plan.reason == "interrupted") {
    result.outcome = PipelineOutcome::kInterruptedPlanning;
  } else if (result.plan.reached) {
    // plan_with_physics_check throws for a plan check_plan rejects, so `check` stays valid.
    result.outcome = PipelineOutcome::kValidated;
  } else {
    result.outcome = result.validation ? PipelineOutcome::kValidated : PipelineOutcome::kNoPlan;
  }
  return result;
}

PipelineResult planned_then_replayed(const Scene& scene, const PipelineOptions& options) {
  PipelineResult result;
  result.plan = planner::plan_manipulation(scene, planner_options(options));
  if (result.plan.reason == "interrupted") {
    result.outcome = PipelineOutcome::kInterruptedPlanning;
    return result;
  }
  if (!result.plan.reached) {
    result.outcome = PipelineOutcome::kNoPlan;
    return result;
  }
  // A replay of a plan the checker refuses would test something other than a valid plan, and
  // its passing would be a false green. The check runs on another core beside the replay, which
  // stops as soon as the check refuses and is then thrown away.
  std::atomic<bool> refused{false};
  std::future<planner::PlanCheck> check =
      std::async(std::launch::async, [&plan = result.plan, &refused] {
        planner::PlanCheck verdict = planner::check_plan(plan);
        refused = !verdict.valid;
        return verdict;
      });
  if (options.on_planned) options.on_planned(result.plan);
  const sim::ProgressCallback on_progress = cancellable(options);
  const auto stop_when = [&on_progress, &refused](const sim::ReplayProgress& progress) {
    if (refused) throw ReplayCancelled{};
    on_progress(progress);
  };
  try {
    result.trace = sim::replay_plan(result.plan, options.replay, stop_when);
    result.check = check.get();
    if (!result.check.valid) throw ReplayCancelled{};
    CheckedTrace checked = validate_and_serialize(result.plan, *result.trace, options.thresholds);
    result.trace_file = std::move(checked.file);
    result.validation = std::move(checked.validation);
    result.outcome = PipelineOutcome::kValidated;
  } catch (const ReplayCancelled&) {
    result.trace.reset();
    result.outcome = PipelineOutcome::kInterruptedReplay;
  } catch (const std::exception& error) {
    result.outcome = PipelineOutcome::kReplayError;
    result.error = std::string("replay or validation: ") + error.what();
  }
  if (check.valid()) result.check = check.get();
  if (!result.check.valid) {
    result.trace.reset();
    result.trace_file.reset();
    result.validation.reset();
    result.error.clear();
    result.outcome = PipelineOutcome::kPlanRejected;
  }
  return result;
}

}  // namespace

bool PipelineResult::passed() const {
  return outcome == PipelineOutcome::kValidated && plan.reached && check.valid && validation &&
         validation->passed;
}

PipelineResult plan_replay_validate(const Scene& scene, const PipelineOptions& options) {
  return options.physics_check_replays > 0 ? physics_checked(scene, options)
                                           : planned_then_replayed(scene, options);
}

}  // namespace graspless::physics_check
