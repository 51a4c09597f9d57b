#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <utility>

#include "cli_support.hpp"
#include "graspless/model/plan.hpp"
#include "graspless/model/scene.hpp"
#include "graspless/planner/gmrrt.hpp"
#include "graspless/planner/plan_checker.hpp"
#include "planning.hpp"

namespace graspless::cli {
namespace {

struct PlanArguments {
  std::string scene;
  std::string output;
  PlannerArguments planner;
  PhysicsCheckArguments physics_check;
};

void print_plan_summary(std::FILE* stream, const Plan& plan) {
  const PlanStats& s = plan.stats;
  if (plan.reached) {
    std::fprintf(stream, "reached the goal: %zu waypoints, %d regrasps\n", plan.path.size(),
                 s.regrasps);
  } else {
    std::fprintf(stream, "no plan found: %s\n", plan.reason.c_str());
  }
  std::fprintf(
      stream,
      "cpu %.3f s, iterations %lld, samples %lld, tree nodes %lld, candidates per face %.2f, "
      "step checks %lld, LP solves %lld (seed %llu, profile %s)\n",
      s.cpu_time_s, static_cast<long long>(s.iterations), static_cast<long long>(s.samples),
      static_cast<long long>(s.tree_nodes), s.candidates_per_face,
      static_cast<long long>(s.step_checks), static_cast<long long>(s.lp_solves),
      static_cast<unsigned long long>(plan.seed), plan.profile.c_str());
}

}  // namespace

void add_plan_command(CLI::App& app, Action& action) {
  auto* command = app.add_subcommand(
      "plan",
      "Plan a graspless manipulation for a scene with GMRRT and write the plan (JSON), with the "
      "SHA-256 digest of its scene and path. A start equal to the goal is a plan without moves. "
      "The candidate fingertip locations per face stop growing at the scene's "
      "planner.max_candidates_per_face (default 2500); stats.candidate_cap_reached says when "
      "that happened. With --physics-check the plan is returned only after its physics replay "
      "passed validation. Exit 0 when the goal was reached, 1 when not (the file then says "
      "why).");
  auto args = std::make_shared<PlanArguments>();
  command->add_option("scene", args->scene, "Scene file (JSON)")->required();
  command->add_option("-o,--output", args->output, "Plan file to write (- for standard output)")
      ->required();
  add_planner_options(*command, args->planner);
  add_physics_check_options(*command, args->physics_check);
  command->callback([args, &action] {
    action = [args] {
      const Scene scene = load_scene(args->scene);
      const OutputFile output(args->output, "--output", {args->scene});
      const planner::PlannerOptions options = args->planner.options();
      const InterruptGuard guard;
      Plan plan;
      if (args->physics_check.enabled) {
        physics_check::PipelineResult run =
            run_pipeline(scene, options, args->physics_check.max_replays, guard, output.messages());
        if (run.outcome == physics_check::PipelineOutcome::kReplayError)
          throw std::runtime_error(run.error);
        plan = std::move(run.plan);
      } else {
        plan = plan_with_progress(scene, options, guard);
      }
      if (guard.interrupted()) {
        print_error("interrupted; no plan written");
        return guard.exit_code();
      }
      output.write(plan_to_json(plan).dump(1) + "\n");
      print_plan_summary(output.messages(), plan);
      print_physics_check(output.messages(), plan, args->physics_check.max_replays);
      std::fprintf(output.messages(), "wrote %s\n", output.name().c_str());
      return plan.reached ? kSuccess : kNegative;
    };
  });
}

void add_check_plan_command(CLI::App& app, Action& action) {
  auto* command = app.add_subcommand(
      "check-plan",
      "Re-verify a plan from the file alone: start and goal, single steps no longer than Delta, "
      "regrasps that keep the pose, collisions, z of every step at the plan's modes and "
      "commands, mode rules and force limits. Exit 0 valid, 1 invalid.");
  auto plan_path = std::make_shared<std::string>();
  command->add_option("plan", *plan_path, "Plan file (JSON)")->required();
  command->callback([plan_path, &action] {
    action = [plan_path] {
      const Plan plan = load_plan(*plan_path);
      if (!plan.recorded_digest.empty() && plan.recorded_digest != plan_digest(plan)) {
        std::printf(
            "note: the plan was edited after %s wrote it (recorded digest %s, content "
            "digest %s)\n",
            plan.written_by.c_str(), plan.recorded_digest.c_str(), plan_digest(plan).c_str());
      }
      const planner::PlanCheck check = planner::check_plan(plan);
      if (!check.valid) {
        std::printf("invalid: waypoint %d: %s\n", check.waypoint, check.reason.c_str());
        return kNegative;
      }
      if (!plan.reached) {
        std::printf("valid, but the plan did not reach the goal (%s): %zu waypoints\n",
                    plan.reason.c_str(), plan.path.size());
        return kNegative;
      }
      std::printf("valid: %zu waypoints, %d regrasps\n", plan.path.size(), plan.stats.regrasps);
      return kSuccess;
    };
  });
}

}  // namespace graspless::cli
