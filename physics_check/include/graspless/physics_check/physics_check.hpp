#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "graspless/model/plan.hpp"
#include "graspless/model/scene.hpp"
#include "graspless/motion/trace.hpp"
#include "graspless/planner/gmrrt.hpp"
#include "graspless/planner/move_checker.hpp"
#include "graspless/sim/replay.hpp"
#include "graspless/validate/validate.hpp"

// Plans that are returned only after their physics replay passed validation.
//
// The planner's step check is a model; the replay is the physics. With the physics check on, a
// plan the planner finds is replayed and validated before it is returned. Where the replay fails,
// the steps around the first failure are banned (see StepBan), the search tree loses the edges
// they cover and everything grown from them, and the search goes on from what is left of the tree
// (lazy edge validation). Its budget counts replays and planner iterations, not wall time, so a
// seeded run gives the same plan on every machine (the planner's own time_limit_s stays a safety
// net per search round; the suites set it far above what their iteration caps take).
namespace graspless::physics_check {

// One replay of the physics check and its verdict.
struct PhysicsCheckReplay {
  int replay = 0;  // 1 for the first
  bool passed = false;
  std::string failure;  // the first failing check, as PhysicsCheckRecord::failures has it
};

struct PhysicsCheckOptions {
  // Replays allowed, the first included; when all of them fail the result is no plan.
  int max_replays = 6;
  sim::ReplayOptions replay;        // what `replay` uses by default
  validate::Thresholds thresholds;  // what `validate` uses by default
  // Called while replaying (the callback may throw to stop the run) and after each verdict.
  sim::ProgressCallback on_replay_progress;
  std::function<void(const PhysicsCheckReplay&)> on_verdict;
};

struct PhysicsChecked {
  // Reached: its last replay passed validation, and plan.physics_check records it. Not reached:
  // plan.reason says why, and plan.physics_check, when any replay ran, lists what failed. With
  // "physics_check_budget" (every replay allowed failed, or a failure left nothing to ban) the
  // path is the last one replayed, kept for inspection; the planner's reasons come without one.
  Plan plan;
  std::optional<motion::Trace> trace;                 // of the last replay
  std::optional<motion::SerializedTrace> trace_file;  // of `trace`
  std::optional<validate::Validation> validation;
};

// Plans, replays, validates and repairs until a plan passes or the budget is spent. Each search
// round has the scene's planner budget (max_iterations, time_limit_s). A planned path that fails
// check_plan is a broken invariant and throws std::logic_error.
PhysicsChecked plan_with_physics_check(const Scene& scene, const planner::PlannerOptions& planner,
                                       const PhysicsCheckOptions& options = {});

// The steps a failed validation bans: around the first failure (validation.diagnosis) the step
// it happened on and the one before it during a move; every step leaving the pose with the
// fingers that were being placed after a failed settle or regrasp; the last move's last step for
// a failure at the final hold. Each ban's radius is half the planner's step Delta.
std::vector<planner::StepBan> bans_for_failure(const Plan& plan, const motion::Trace& trace,
                                               const validate::Validation& validation);

// "slip (max_slip = 0.31 > 0.25) in segment 3 (move) at t = 4.21 s": the first failing check.
std::string describe_first_failure(const validate::Validation& validation);

}  // namespace graspless::physics_check
