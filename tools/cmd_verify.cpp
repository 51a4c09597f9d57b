#include <cstdio>
#include <filesystem>
#include <iostream>

#include "cli_support.hpp"
#include "graspless/model/plan.hpp"
#include "graspless/model/scene.hpp"
#include "graspless/planner/gmrrt.hpp"
#include "graspless/report/bundle.hpp"
#include "graspless/sim/replay.hpp"
#include "graspless/validate/validate.hpp"

namespace graspless::cli {

Plan plan_with_progress(const Scene& scene, PlannerOptions options, const InterruptGuard& guard);

namespace {

// Thrown from the replay's progress callback to stop a replay on SIGINT/SIGTERM; the Bullet world
// is an RAII object, so unwinding releases it.
struct ReplayInterrupted {};

sim::Trace replay_with_progress(const Plan& plan, const InterruptGuard& guard) {
  ProgressLine progress;
  sim::ReplayOptions options;
  options.progress_interval_s = 0.25;
  const sim::Trace trace = sim::replay_plan(plan, options, [&](const sim::ReplayProgress& p) {
    if (guard.interrupted()) throw ReplayInterrupted{};
    char line[160];
    std::snprintf(line, sizeof line, "replay: %.1f/%.1f s simulated, segment %d/%d, %.1f s wall",
                  p.sim_time, p.duration, p.segment + 1, p.segment_count, p.wall_time_s);
    progress.update(line);
  });
  return trace;
}

void print_replay_summary(const sim::Trace& trace) {
  std::printf("replayed %.2f s in %.2f s wall, %.2f s CPU (%.0fx real time per CPU second)%s\n",
              trace.stats.sim_time_s, trace.stats.wall_time_s, trace.stats.cpu_time_s,
              trace.stats.cpu_speed(),
              trace.completed ? "" : (", stopped early: " + trace.stop_reason).c_str());
}

int report_validation(const validate::Validation& validation) {
  const auto metric = [&](const char* name) {
    const auto found = validation.metrics.find(name);
    return found == validation.metrics.end() ? 0.0 : found->second;
  };
  std::printf(
      "validation %s: final position error %.4f, final heading error %.3f deg, max position error "
      "%.4f, max heading error %.3f deg, max tilt %.3f deg, max slip %.4f\n",
      validation.passed ? "passed" : "FAILED", metric("final_position_error"),
      metric("final_heading_error_deg"), metric("max_position_error"),
      metric("max_heading_error_deg"), metric("max_tilt_deg"), metric("max_slip"));
  if (!validation.passed) std::printf("%s", validate::describe_failures(validation).c_str());
  return validation.passed ? kSuccess : kNegative;
}

// The report folder: snapshots, replay.mp4 and report.html. A missing ffmpeg is a warning.
void write_report(const Plan& plan, const sim::Trace& trace, const validate::Validation& validation,
                  const std::filesystem::path& out, const std::string& scene_path,
                  const InterruptGuard& guard) {
  ProgressLine progress;
  report::BundleOptions options;
  options.video_path = "replay.mp4";
  options.title = "graspless: " + std::filesystem::path(scene_path).filename().string();
  options.inputs = {{"scene", scene_path},
                    {"plan", "plan.json"},
                    {"trace", "trace.json"},
                    {"validation", "validation.json"}};
  options.cancel = &guard.flag();
  options.on_progress = [&progress](const report::BundleProgress& p) {
    progress.update("report: " + p.stage + " " + std::to_string(p.done) + "/" +
                    std::to_string(p.total));
  };
  const report::BundleResult result =
      report::write_report_bundle(plan, &trace, &validation, out, options);
  progress.clear();
  for (const std::string& warning : result.warnings) print_error("warning: " + warning);
  std::printf("wrote %zu snapshots%s%s\n", result.snapshots.size(),
              result.video ? (", " + result.video->string()).c_str() : "",
              result.report ? (", " + result.report->string()).c_str() : "");
}

void add_replay_command(CLI::App& app, Action& action) {
  auto* command = app.add_subcommand(
      "replay",
      "Replay a plan in Bullet (real contacts and Coulomb friction) and write the trace.");
  struct Arguments {
    std::string plan;
    std::string output;
  };
  auto args = std::make_shared<Arguments>();
  command->add_option("plan", args->plan, "Plan file (JSON)")->required();
  command->add_option("-o,--output", args->output, "Trace file to write (JSON)")->required();
  command->callback([args, &action] {
    action = [args] {
      const Plan plan = load_plan(args->plan);
      if (!plan.reached || plan.path.empty()) {
        throw InputError(args->plan +
                         ": key 'status': expected a plan that reached its goal, "
                         "got \"failed\" (" +
                         plan.reason + ")");
      }
      prepare_output_path(args->output, "--output");
      const InterruptGuard guard;
      try {
        const sim::Trace trace = replay_with_progress(plan, guard);
        sim::save_trace(trace, args->output);
        print_replay_summary(trace);
        std::printf("wrote %s\n", args->output.c_str());
      } catch (const ReplayInterrupted&) {
        print_error("interrupted; no trace written");
        return guard.exit_code();
      }
      return kSuccess;
    };
  });
}

void add_validate_command(CLI::App& app, Action& action) {
  auto* command = app.add_subcommand(
      "validate",
      "Compare a replay trace with its plan (SPEC section 7) and write validation.json. Exit 0 "
      "when every check passes, 1 otherwise (each failed check is listed with where it failed).");
  struct Arguments {
    std::string plan;
    std::string trace;
    std::string output;
  };
  auto args = std::make_shared<Arguments>();
  command->add_option("plan", args->plan, "Plan file (JSON)")->required();
  command->add_option("trace", args->trace, "Trace file from `graspless replay`")->required();
  command->add_option("-o,--output", args->output, "Validation file to write (JSON)")->required();
  command->callback([args, &action] {
    action = [args] {
      const Plan plan = load_plan(args->plan);
      const sim::Trace trace = sim::load_trace(args->trace);
      prepare_output_path(args->output, "--output");
      const validate::Validation validation = validate::validate_trace(plan, trace);
      validate::save_validation(validation, args->output);
      const int code = report_validation(validation);
      std::printf("wrote %s\n", args->output.c_str());
      return code;
    };
  });
}

void add_verify_command(CLI::App& app, Action& action) {
  auto* command = app.add_subcommand(
      "verify",
      "Plan, replay and validate in one go, writing plan.json, trace.json, validation.json, PNG "
      "snapshots, replay.mp4 and report.html into the output folder. Exit 0 only when a plan was "
      "found and its replay passed validation, 1 "
      "otherwise (with the reason).");
  struct Arguments {
    std::string scene;
    std::string out;
    std::optional<std::uint64_t> seed;
    std::optional<std::string> profile;
    std::optional<double> time_limit;
  };
  auto args = std::make_shared<Arguments>();
  command->add_option("scene", args->scene, "Scene file (JSON)")->required();
  command->add_option("--out", args->out, "Output folder")->required();
  command->add_option("--seed", args->seed, "Random seed (default: the scene's planner.seed)")
      ->check(CLI::NonNegativeNumber);
  command
      ->add_option("--profile", args->profile,
                   "Planner profile: fast (the default) or paper (the published algorithm)")
      ->check(CLI::IsMember({"fast", "paper"}));
  command->add_option("--time-limit", args->time_limit, "Planning budget in seconds")
      ->check(finite_positive_seconds());
  command->callback([args, &action] {
    action = [args] {
      const Scene scene = load_scene(args->scene);
      const std::filesystem::path out(args->out);
      prepare_output_path(out / "plan.json", "--out");
      const InterruptGuard guard;
      PlannerOptions options;
      options.seed = args->seed;
      options.profile = args->profile;
      options.time_limit_s = args->time_limit;
      const Plan plan = plan_with_progress(scene, options, guard);
      if (guard.interrupted()) {
        print_error("interrupted while planning; nothing written");
        return guard.exit_code();
      }
      save_plan(plan, out / "plan.json");
      if (!plan.reached) {
        std::printf("no plan found (%s); wrote %s\n", plan.reason.c_str(),
                    (out / "plan.json").c_str());
        return kNegative;
      }
      std::printf("planned: %zu waypoints, %d regrasps, %.3f s CPU\n", plan.path.size(),
                  plan.stats.regrasps, plan.stats.cpu_time_s);
      try {
        const sim::Trace trace = replay_with_progress(plan, guard);
        sim::save_trace(trace, out / "trace.json");
        print_replay_summary(trace);
        const validate::Validation validation = validate::validate_trace(plan, trace);
        validate::save_validation(validation, out / "validation.json");
        const int code = report_validation(validation);
        std::printf("wrote %s/{plan,trace,validation}.json\n", out.c_str());
        write_report(plan, trace, validation, out, args->scene, guard);
        if (guard.interrupted()) return guard.exit_code();
        return code;
      } catch (const ReplayInterrupted&) {
        print_error("interrupted while replaying; plan.json kept, no trace written");
        return guard.exit_code();
      }
    };
  });
}

}  // namespace

void add_replay_commands(CLI::App& app, Action& action) {
  add_replay_command(app, action);
  add_validate_command(app, action);
  add_verify_command(app, action);
}

}  // namespace graspless::cli
