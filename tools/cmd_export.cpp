#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "cli_support.hpp"
#include "graspless/model/body.hpp"
#include "graspless/model/plan.hpp"
#include "graspless/motion/command_trajectory.hpp"
#include "graspless/motion/schedule.hpp"
#include "graspless/motion/trace.hpp"
#include "graspless/sim/replay.hpp"
#include "graspless/validate/validate.hpp"
#include "planning.hpp"

namespace graspless::cli {
namespace {

struct ExportArguments {
  std::string plan;
  std::optional<std::string> trace;
  double rate = 0.0;
  std::string output;
};

enum class ExportFormat { kCsv, kJson };

ExportFormat format_of(const std::string& output) {
  const std::string extension = std::filesystem::path(output).extension().string();
  if (extension == ".csv") return ExportFormat::kCsv;
  if (extension == ".json") return ExportFormat::kJson;
  throw InputError("option --output: '" + output +
                   "' must end in .csv (one row per time step and finger) or .json (with the "
                   "events and the header the replay needs)");
}

int run_export(const ExportArguments& args) {
  const ExportFormat format = format_of(args.output);
  const Plan plan = load_plan(args.plan);
  if (!plan.reached || plan.path.empty()) {
    throw InputError(args.plan + ": key 'status': expected a plan that reached its goal, got \"" +
                     std::string(plan.reached ? "reached" : "failed") + "\" (" + plan.reason +
                     "); a robot is only given plans that reach their goal");
  }
  require_checked_plan(plan, args.plan);
  // A trace's timing is the one its replay used; without one, the replay's default.
  sim::ReplayOptions replay;
  std::optional<motion::Trace> trace;
  std::vector<std::filesystem::path> inputs{args.plan};
  if (args.trace) {
    trace = motion::load_trace(*args.trace);
    try {
      validate::require_trace_of_plan(plan, *trace);
    } catch (const InputError& error) {
      throw InputError(*args.trace + ": " + error.what());
    }
    replay.schedule = trace->schedule;
    inputs.emplace_back(*args.trace);
  }
  const OutputFile output(args.output, "--output", inputs);
  const motion::Schedule schedule(plan, replay.schedule);
  const motion::CommandTrajectory commands =
      motion::CommandTrajectory::sample(schedule, args.rate, plan_digest(plan));
  const Body body(plan.scene.object);
  if (format == ExportFormat::kCsv) {
    output.write(motion::commands_to_csv(commands, body));
  } else {
    output.write(
        motion::commands_to_json(commands, body, replay.guard_tolerance,
                                 trace ? trace->guarded_stops : std::vector<motion::GuardedStop>{})
            .dump() +
        "\n");
  }
  std::fprintf(output.messages(),
               "exported %zu time steps of %d fingers at %g Hz (%.2f s, %zu events) to %s\n",
               commands.samples().size(), commands.slot_count(), commands.rate_hz(),
               commands.duration(), commands.events().size(), output.name().c_str());
  return kSuccess;
}

// Rates a controller can use: finite, positive and at most 100 kHz (a 300 s plan at that rate is
// already 30 million samples).
CLI::Validator rate_in_range() {
  return number_validator([](double v) { return v > 0.0 && v <= 100000.0; },
                          "a rate in (0, 100000] Hz", "HZ");
}

}  // namespace

void add_export_command(CLI::App& app, Action& action) {
  auto* command = app.add_subcommand(
      "export",
      "Export the timed commands a robot controller executes for a plan: per time step and "
      "finger the target position of the fingertip centre (world frame), its velocity, the "
      "phase and control mode and the commanded normal force with its direction, plus (JSON) "
      "the events: lift, travel, approach, guarded approach with its stop condition, press, "
      "move, unload and hold. They come from the schedule the replay follows, so a replay of "
      "the exported file at the replay's tick rate (1000 Hz) gives the same trace. With --trace, "
      "the timing of that replay is used and its guarded stops are listed. Exit 0 when written.");
  auto args = std::make_shared<ExportArguments>();
  command->add_option("plan", args->plan, "Plan file (JSON) that reached its goal")->required();
  command->add_option("--trace", args->trace,
                      "Trace of a replay of this plan: use its timing, list its guarded stops");
  command->add_option("--rate", args->rate, "Time steps per second, in (0, 100000]")
      ->required()
      ->check(rate_in_range());
  command
      ->add_option("-o,--output", args->output,
                   "File to write: .csv (one row per time step and finger) or .json")
      ->required();
  command->callback([args, &action] { action = [args] { return run_export(*args); }; });
}

}  // namespace graspless::cli
