#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>

#include "cli_support.hpp"
#include "graspless/model/plan.hpp"
#include "graspless/model/scene.hpp"
#include "graspless/planner/plan_checker.hpp"
#include "graspless/report/bundle.hpp"
#include "graspless/sim/replay.hpp"
#include "graspless/validate/validate.hpp"
#include "planning.hpp"

namespace graspless::cli {
namespace {

void print_replay_summary(std::FILE* stream, const motion::Trace& trace) {
  std::fprintf(stream,
               "replayed %.2f s in %.2f s wall, %.2f s CPU (%.0fx real time per CPU second)%s\n",
               trace.stats.sim_time_s, trace.stats.wall_time_s, trace.stats.cpu_time_s,
               trace.stats.cpu_speed(),
               trace.completed ? "" : (", stopped early: " + trace.stop_reason).c_str());
}

int report_validation(std::FILE* stream, const validate::Validation& validation) {
  using validate::Metric;
  // Every validation measures these; a trace that stopped early may leave some unmeasured (NaN).
  const auto metric = [&](Metric m) {
    const auto found = validation.metrics.find(m);
    return found == validation.metrics.end() ? std::nan("") : found->second;
  };
  std::fprintf(
      stream,
      "validation %s: final position error %.4f, final heading error %.3f deg, max position error "
      "%.4f, max heading error %.3f deg, max tilt %.3f deg, max slip %.4f\n",
      validation.passed ? "passed" : "FAILED", metric(Metric::kFinalPositionError),
      metric(Metric::kFinalHeadingErrorDeg), metric(Metric::kMaxPositionError),
      metric(Metric::kMaxHeadingErrorDeg), metric(Metric::kMaxTiltDeg), metric(Metric::kMaxSlip));
  if (!validation.passed) {
    std::fprintf(stream, "%s", validate::describe_failures(validation).c_str());
  }
  return validation.passed ? kSuccess : kNegative;
}

struct VideoChoice {
  bool enabled = true;
  VideoArguments options;
};

// The report folder: snapshots, replay.mp4 and report.html. A missing ffmpeg is a warning.
// Returns how many snapshots were written (all of them unless interrupted).
std::size_t write_report(const Plan& plan, const motion::Trace& trace,
                         const validate::Validation& validation, const std::filesystem::path& out,
                         const std::string& scene_path, const std::string& command_line,
                         const VideoChoice& video, const InterruptGuard& guard) {
  ProgressLine progress;
  report::BundleOptions options;
  options.command_line = command_line;
  options.video = video.enabled;
  apply_video_arguments(video.options, options);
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
  if (result.cancelled) return result.snapshots.size();
  std::printf("wrote %zu snapshots%s%s\n", result.snapshots.size(),
              result.video ? (", " + result.video->string()).c_str() : "",
              result.report ? (", " + result.report->string()).c_str() : "");
  return result.snapshots.size();
}

// replay_plan refuses what it cannot replay faithfully (a command outside the force range); the
// message then names the file.
motion::Trace replay_named(const Plan& plan, const std::string& path, const InterruptGuard& guard,
                           bool unchecked) {
  try {
    motion::Trace trace = replay_with_progress(plan, guard);
    trace.unchecked = unchecked;
    return trace;
  } catch (const InputError& error) {
    throw InputError(path + ": " + error.what());
  }
}

void print_early_stop(std::FILE* stream, const motion::Trace& trace) {
  std::fprintf(stream, "the replay stopped early at t = %.3f s", trace.stats.sim_time_s);
  if (trace.blow_up) {
    std::fprintf(stream, " (segment %d): blow-up: %s\n", trace.blow_up->segment,
                 trace.blow_up->reason.c_str());
  } else {
    std::fprintf(stream, ": %s\n", trace.stop_reason.c_str());
  }
}

void add_replay_command(CLI::App& app, Action& action) {
  auto* command = app.add_subcommand(
      "replay",
      "Replay a plan in Bullet (real contacts and Coulomb friction) and write the trace. The plan "
      "must pass check-plan first (exit 2 with its reason otherwise). Exit 0 when the replay ran "
      "to the end, 1 when it stopped early (a blow-up; the trace is written and says why).");
  struct Arguments {
    std::string plan;
    std::string output;
    bool unchecked = false;
  };
  auto args = std::make_shared<Arguments>();
  command->add_option("plan", args->plan, "Plan file (JSON)")->required();
  command
      ->add_option("-o,--output", args->output, "Trace file to write (JSON; - for standard output)")
      ->required();
  command->add_flag("--unchecked", args->unchecked,
                    "Replay a plan that check-plan rejects, for experiments; the trace records "
                    "it, and its validation never passes");
  command->callback([args, &action] {
    action = [args] {
      const Plan plan = load_plan(args->plan);
      if (!plan.reached || plan.path.empty()) {
        throw InputError(args->plan +
                         ": key 'status': expected a plan that reached its goal, "
                         "got \"failed\" (" +
                         plan.reason + ")");
      }
      if (!args->unchecked) {
        require_checked_plan(plan, args->plan,
                             "replay --unchecked replays it anyway, for experiments");
      }
      const OutputFile output(args->output, "--output", {args->plan});
      const InterruptGuard guard;
      try {
        const motion::Trace trace = replay_named(plan, args->plan, guard, args->unchecked);
        output.write(motion::trace_to_json(trace).dump() + "\n");
        std::FILE* messages = output.messages();
        print_replay_summary(messages, trace);
        std::fprintf(messages, "wrote %s\n", output.name().c_str());
        if (!trace.completed) {
          print_early_stop(stderr, trace);
          return kNegative;
        }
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
      "Compare a replay trace with its plan and write validation.json. Exit 0 when every check "
      "passes, 1 otherwise (each failed check is listed with where it failed: an incomplete or "
      "physically impossible trace fails), 2 when the trace is malformed or was replayed from "
      "another plan (their digests differ).");
  struct Arguments {
    std::string plan;
    std::string trace;
    std::string output;
  };
  auto args = std::make_shared<Arguments>();
  command->add_option("plan", args->plan, "Plan file (JSON)")->required();
  command->add_option("trace", args->trace, "Trace file from `graspless replay`")->required();
  command
      ->add_option("-o,--output", args->output,
                   "Validation file to write (JSON; - for standard output)")
      ->required();
  command->callback([args, &action] {
    action = [args] {
      const Plan plan = load_plan(args->plan);
      const motion::Trace trace = motion::load_trace(args->trace);
      const OutputFile output(args->output, "--output", {args->plan, args->trace});
      const validate::Validation validation = [&] {
        try {
          return validate::validate_trace(plan, trace);
        } catch (const InputError& error) {
          throw InputError(args->trace + ": " + error.what());
        }
      }();
      output.write(validate::validation_to_json(validation).dump(2) + "\n");
      const int code = report_validation(output.messages(), validation);
      std::fprintf(output.messages(), "wrote %s\n", output.name().c_str());
      return code;
    };
  });
}

void add_verify_command(CLI::App& app, Action& action, const std::string& command_line) {
  auto* command = app.add_subcommand(
      "verify",
      "Plan, replay and validate in one go, writing plan.json, trace.json, validation.json, PNG "
      "snapshots, replay.mp4 (unless --no-video) and report.html into the output folder. Exit 0 "
      "only when a plan was "
      "found and its replay passed validation, 1 "
      "otherwise (with the reason). With --physics-check the files are those of the last "
      "replay: the passing one, or the last that failed.");
  struct Arguments {
    std::string scene;
    std::string out;
    PlannerArguments planner;
    PhysicsCheckArguments physics_check;
    bool no_video = false;
    VideoArguments video;
    std::string command_line;
  };
  auto args = std::make_shared<Arguments>();
  args->command_line = command_line;
  command->add_option("scene", args->scene, "Scene file (JSON)")->required();
  command->add_option("--out", args->out, "Output folder")->required();
  add_planner_options(*command, args->planner);
  add_physics_check_options(*command, args->physics_check);
  auto* no_video = command->add_flag(
      "--no-video", args->no_video,
      "Skip replay.mp4: the PNG snapshots and report.html are still written (the video is most "
      "of verify's time)");
  for (CLI::Option* option : add_video_options(*command, args->video)) option->excludes(no_video);
  command->callback([args, &action] {
    action = [args] {
      const Scene scene = load_scene(args->scene);
      const std::filesystem::path out(args->out);
      const DirectoryLock lock = prepare_output_directory(
          out, "--out", {args->scene},
          {"plan.json", "trace.json", "validation.json", "report.html", "replay.mp4"});
      // A video left by an earlier run would pass for this run's.
      if (args->no_video && std::filesystem::remove(out / "replay.mp4")) {
        std::printf("removed the earlier run's %s (--no-video)\n", (out / "replay.mp4").c_str());
      }
      const InterruptGuard guard;
      bool plan_saved = false;
      const auto save_and_describe = [&](const Plan& plan) {
        save_plan(plan, out / "plan.json");
        plan_saved = true;
        print_physics_check(stdout, plan, args->physics_check.max_replays);
        if (plan.path.empty()) return;
        std::printf("%s: %zu waypoints, %d regrasps, %.3f s CPU\n",
                    plan.reached ? "planned" : "last plan tried", plan.path.size(),
                    plan.stats.regrasps, plan.stats.cpu_time_s);
      };
      const int replays = args->physics_check.enabled ? args->physics_check.max_replays : 0;
      physics_check::PipelineResult run =
          run_pipeline(scene, args->planner.options(), replays, guard, stdout, save_and_describe);
      switch (run.outcome) {
        case physics_check::PipelineOutcome::kInterruptedPlanning:
          print_error("interrupted while planning; nothing written");
          return guard.exit_code();
        case physics_check::PipelineOutcome::kInterruptedReplay:
          print_error("interrupted while replaying; plan.json kept, no trace written");
          return guard.exit_code();
        case physics_check::PipelineOutcome::kReplayError:
          throw std::runtime_error(run.error + (plan_saved ? " (plan.json kept)" : ""));
        case physics_check::PipelineOutcome::kNoPlan:
        case physics_check::PipelineOutcome::kPlanRejected:
        case physics_check::PipelineOutcome::kValidated:
          break;
      }
      if (!plan_saved) save_and_describe(run.plan);
      const Plan& plan = run.plan;
      if (run.outcome == physics_check::PipelineOutcome::kNoPlan) {
        std::printf("no plan found (%s); wrote %s\n", plan.reason.c_str(),
                    (out / "plan.json").c_str());
        return kNegative;
      }
      // The planner's own plan is held to the check a plan from a file gets before replay: a
      // replay that passes must mean a valid plan passed.
      if (run.outcome == physics_check::PipelineOutcome::kPlanRejected) {
        throw std::runtime_error("the planned path fails check-plan at waypoint " +
                                 std::to_string(run.check.waypoint) + ": " + run.check.reason +
                                 " (plan.json kept for inspection)");
      }
      const motion::Trace& trace = *run.trace;
      const validate::Validation& validation = *run.validation;
      motion::save_trace(*run.trace_file, out / "trace.json");
      print_replay_summary(stdout, trace);
      if (!trace.completed) print_early_stop(stdout, trace);
      validate::save_validation(validation, out / "validation.json");
      const int code = report_validation(stdout, validation);
      std::printf("wrote %s/{plan,trace,validation}.json\n", out.c_str());
      const std::size_t snapshots =
          write_report(plan, trace, validation, out, args->scene, args->command_line,
                       VideoChoice{!args->no_video, args->video}, guard);
      if (guard.interrupted()) {
        print_error(
            "interrupted while writing the report; kept plan.json, trace.json, "
            "validation.json (validation " +
            std::string(validation.passed ? "passed" : "FAILED") + ") and " +
            std::to_string(snapshots) + " snapshots in " + out.string() +
            "; the video and report.html are not "
            "written (render can make them from the kept files)");
        return guard.exit_code();
      }
      return run.passed() ? code : kNegative;
    };
  });
}

}  // namespace

void add_replay_commands(CLI::App& app, Action& action, const std::string& command_line) {
  add_replay_command(app, action);
  add_validate_command(app, action);
  add_verify_command(app, action, command_line);
}

}  // namespace graspless::cli
