#include "planning.hpp"

#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "graspless/planner/plan_checker.hpp"

namespace graspless::cli {
namespace {

std::function<void(const planner::PlannerProgress&)> planner_progress(ProgressLine& progress,
                                                                      const Scene& scene) {
  return [&progress, &scene](const planner::PlannerProgress& p) {
    char line[160];
    std::snprintf(line, sizeof line,
                  "planning: %.1f/%.0f s, %lld iterations, %lld nodes, nearest d to goal %.2f",
                  p.elapsed_s, scene.planner.time_limit_s, static_cast<long long>(p.iterations),
                  static_cast<long long>(p.tree_nodes), p.best_distance);
    progress.update(line);
  };
}

sim::ProgressCallback replay_progress(ProgressLine& progress) {
  return [&progress](const sim::ReplayProgress& p) {
    char line[160];
    std::snprintf(line, sizeof line, "replay: %.1f/%.1f s simulated, segment %d/%d, %.1f s wall",
                  p.sim_time, p.duration, p.segment + 1, p.segment_count, p.wall_time_s);
    progress.update(line);
  };
}

}  // namespace

Plan plan_with_progress(const Scene& scene, planner::PlannerOptions options,
                        const InterruptGuard& guard) {
  ProgressLine progress;
  options.cancel = &guard.flag();
  options.on_progress = planner_progress(progress, scene);
  return planner::plan_manipulation(scene, options);
}

motion::Trace replay_with_progress(const Plan& plan, const InterruptGuard& guard) {
  ProgressLine progress;
  sim::ReplayOptions options;
  options.progress_interval_s = 0.25;
  const sim::ProgressCallback show = replay_progress(progress);
  return sim::replay_plan(plan, options, [&show, &guard](const sim::ReplayProgress& p) {
    if (guard.interrupted()) throw ReplayInterrupted{};
    show(p);
  });
}

physics_check::PipelineResult run_pipeline(const Scene& scene, planner::PlannerOptions options,
                                           int physics_check_replays, const InterruptGuard& guard,
                                           std::FILE* messages,
                                           const std::function<void(const Plan&)>& on_planned) {
  ProgressLine progress;
  options.on_progress = planner_progress(progress, scene);
  physics_check::PipelineOptions pipeline;
  pipeline.planner = std::move(options);
  pipeline.physics_check_replays = physics_check_replays;
  pipeline.replay.progress_interval_s = 0.25;
  pipeline.cancel = &guard.flag();
  pipeline.on_replay_progress = replay_progress(progress);
  pipeline.on_verdict = [&progress, messages,
                         physics_check_replays](const physics_check::PhysicsCheckReplay& verdict) {
    progress.clear();
    if (verdict.passed) {
      std::fprintf(messages, "physics check: replay %d/%d passed validation\n", verdict.replay,
                   physics_check_replays);
    } else {
      std::fprintf(messages, "physics check: replay %d/%d failed: %s\n", verdict.replay,
                   physics_check_replays, verdict.failure.c_str());
    }
  };
  // The progress line ends before the caller prints what the plan is.
  pipeline.on_planned = [&progress, &on_planned](const Plan& plan) {
    progress.clear();
    if (on_planned) on_planned(plan);
  };
  return physics_check::plan_replay_validate(scene, pipeline);
}

void require_checked_plan(const Plan& plan, const std::string& path,
                          const std::string& how_to_override) {
  const planner::PlanCheck check = planner::check_plan(plan);
  if (!check.valid) {
    throw InputError(path + ": check-plan rejects the plan: waypoint " +
                     std::to_string(check.waypoint) + ": " + check.reason +
                     (how_to_override.empty() ? "" : " (" + how_to_override + ")"));
  }
}

void print_physics_check(std::FILE* stream, const Plan& plan, int max_replays) {
  if (!plan.physics_check) return;
  const PhysicsCheckRecord& record = *plan.physics_check;
  if (record.passed) {
    std::fprintf(stream,
                 "physics check: passed on replay %d of at most %d (%s), %lld repair iterations, "
                 "%.2f s CPU for replays and repairs\n",
                 record.replays, max_replays,
                 record.replays == 1 ? "first try" : "first try failed",
                 static_cast<long long>(record.repair_iterations), record.cpu_time_s);
  } else {
    std::fprintf(stream, "physics check: no plan passed; %d replays failed (last: %s)\n",
                 record.replays, record.failures.empty() ? "?" : record.failures.back().c_str());
  }
}

planner::PlannerOptions PlannerArguments::options() const {
  planner::PlannerOptions options;
  options.seed = seed;
  options.profile = profile;
  options.time_limit_s = time_limit;
  options.max_iterations = max_iterations;
  return options;
}

void add_planner_options(CLI::App& command, PlannerArguments& args, SeedOption seed) {
  if (seed == SeedOption::kDeclare) {
    command.add_option("--seed", args.seed, "Random seed (default: the scene's planner.seed)")
        ->check(CLI::NonNegativeNumber);
  }
  command
      .add_option("--profile", args.profile,
                  "Planner profile: fast (the default) or paper (the published algorithm)")
      ->check(CLI::IsMember(
          std::vector<std::string>(kPlannerProfiles.begin(), kPlannerProfiles.end())));
  command
      .add_option("--time-limit", args.time_limit,
                  "Wall-clock budget of each planning run in seconds (default: the scene's "
                  "planner.time_limit_s)")
      ->check(finite_positive_seconds());
  command
      .add_option("--max-iterations", args.max_iterations,
                  "Iteration cap of each planning run (default: the scene's "
                  "planner.max_iterations)")
      ->check(CLI::PositiveNumber);
}

void add_physics_check_options(CLI::App& command, PhysicsCheckArguments& args) {
  auto* flag = command.add_flag(
      "--physics-check", args.enabled,
      "Replay and validate the plan before returning it; where the replay fails, ban the steps "
      "around the failure and search on from the tree. The plan file records the passing "
      "replay's trace digest. Exit 1 (reason physics_check_budget) when no plan passed within "
      "--max-replays");
  command
      .add_option("--max-replays", args.max_replays,
                  "Replays the physics check may run, the first included (default " +
                      std::to_string(args.max_replays) + ")")
      ->check(CLI::Range(1, 1000))
      ->needs(flag);
}

}  // namespace graspless::cli
