#pragma once

#include <atomic>
#include <functional>
#include <optional>
#include <string>

#include "graspless/model/plan.hpp"
#include "graspless/model/scene.hpp"
#include "graspless/motion/trace.hpp"
#include "graspless/physics_check/physics_check.hpp"
#include "graspless/planner/gmrrt.hpp"
#include "graspless/planner/plan_checker.hpp"
#include "graspless/sim/replay.hpp"
#include "graspless/validate/validate.hpp"

// Plan, check, replay and validate one scene: the whole of `graspless verify` and of each
// regression run except the files and the report each writes.
namespace graspless::physics_check {

struct PipelineOptions {
  // planner.cancel is replaced by `cancel` below.
  planner::PlannerOptions planner;
  // 0 plans once and replays that plan. N > 0 plans with the physics check, up to N replays; its
  // last replay is the pipeline's.
  int physics_check_replays = 0;
  sim::ReplayOptions replay;
  validate::Thresholds thresholds;
  // Set from another thread (a signal handler's flag, a pool's stop) to stop planning or replay.
  const std::atomic<bool>* cancel = nullptr;
  sim::ProgressCallback on_replay_progress;
  std::function<void(const PhysicsCheckReplay&)> on_verdict;  // physics check only
  // Called once the plan to replay is known, before its replay (without the physics check; with
  // it the plan is known only after its replays). Its check_plan runs beside the replay, so a
  // plan the check then refuses has been announced too.
  std::function<void(const Plan&)> on_planned;
};

enum class PipelineOutcome {
  kInterruptedPlanning,  // `cancel` was set during the search or the physics check: no plan
  kInterruptedReplay,    // `cancel` was set during the replay of `plan`: no trace
  kNoPlan,               // plan.reason says why; plan.path may hold the last one replayed
  kPlanRejected,         // check_plan refused the planned path (`check`); it was not replayed
  kReplayError,          // the replay or the validation threw: `error`
  kValidated,            // `trace` and `validation` hold the verdict
};

struct PipelineResult {
  PipelineOutcome outcome = PipelineOutcome::kNoPlan;
  Plan plan;
  planner::PlanCheck check;  // of `plan`, when it reached its goal
  std::optional<motion::Trace> trace;
  std::optional<motion::SerializedTrace> trace_file;  // with `trace`: what trace.json holds
  std::optional<validate::Validation> validation;
  std::string error;  // kReplayError: "replay or validation: <what>"

  // A plan that reached its goal, passed check_plan, and whose replay passed validation.
  bool passed() const;
};

PipelineResult plan_replay_validate(const Scene& scene, const PipelineOptions& options);

}  // namespace graspless::physics_check
