#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "cli_support.hpp"
#include "graspless/model/plan.hpp"
#include "graspless/model/scene.hpp"
#include "graspless/physics_check/pipeline.hpp"
#include "graspless/planner/gmrrt.hpp"
#include "graspless/sim/replay.hpp"

// Planning and replaying with a progress line and the interrupt flag; `plan` and `verify` share
// them.
namespace graspless::cli {

// Thrown from a replay's progress callback to stop it on SIGINT/SIGTERM; the Bullet world is an
// RAII object, so unwinding releases it.
struct ReplayInterrupted {};

Plan plan_with_progress(const Scene& scene, planner::PlannerOptions options,
                        const InterruptGuard& guard);
motion::Trace replay_with_progress(const Plan& plan, const InterruptGuard& guard);

// verify, and plan --physics-check: the plan-replay-validate pipeline with a progress line and
// each physics-check verdict printed on `messages`. The guard's flag cancels it. `on_planned` is
// PipelineOptions::on_planned.
physics_check::PipelineResult run_pipeline(const Scene& scene, planner::PlannerOptions options,
                                           int physics_check_replays, const InterruptGuard& guard,
                                           std::FILE* messages,
                                           const std::function<void(const Plan&)>& on_planned = {});

// A plan the checker rejects is refused (InputError naming `path`) before it is replayed or
// exported: running it would test something other than a valid plan.
void require_checked_plan(const Plan& plan, const std::string& path,
                          const std::string& how_to_override = "");

// "physics check: passed on replay 2 of at most 6 (first try failed: ...)" and the like.
void print_physics_check(std::FILE* stream, const Plan& plan, int max_replays);

// --seed, --profile, --time-limit and --max-iterations, declared once for plan, verify and bench.
// Each left out keeps the scene's value. bench declares its own --seed (the base of the trials'
// seeds), so it asks for these without one.
struct PlannerArguments {
  std::optional<std::uint64_t> seed;
  std::optional<std::string> profile;
  std::optional<double> time_limit;
  std::optional<std::int64_t> max_iterations;

  planner::PlannerOptions options() const;
};
enum class SeedOption { kDeclare, kLeaveOut };
void add_planner_options(CLI::App& command, PlannerArguments& args,
                         SeedOption seed = SeedOption::kDeclare);

// The --physics-check and --max-replays options of `plan` and `verify`.
struct PhysicsCheckArguments {
  bool enabled = false;
  int max_replays = physics_check::PhysicsCheckOptions{}.max_replays;
};
void add_physics_check_options(CLI::App& command, PhysicsCheckArguments& args);

}  // namespace graspless::cli
