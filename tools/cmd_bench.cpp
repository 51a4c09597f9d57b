#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "graspless/model/atomic_file.hpp"
#include "graspless/model/scene.hpp"
#include "graspless/planner/bench.hpp"

namespace graspless::cli {
namespace {

struct BenchArguments {
  std::string scene;
  int trials = 100;
  int jobs = 1;
  std::uint64_t seed = 1;
  std::optional<std::string> profile;
  std::optional<double> time_limit;
  std::optional<std::string> json;
};

std::string problem_label(const std::string& path) {
  return std::filesystem::path(path).stem().string();
}

}  // namespace

void add_bench_command(CLI::App& app, Action& action) {
  auto* command = app.add_subcommand(
      "bench",
      "Run many independently seeded planning trials in parallel and print Table-1 style "
      "statistics (success, CPU time percentiles, regrasps, candidates per face, samples) next "
      "to the paper's row. Trial i uses a seed derived from --seed and i, so results do not "
      "depend on --jobs. Exit 1 when a trial failed or a plan failed check-plan.");
  auto args = std::make_shared<BenchArguments>();
  command->add_option("scene", args->scene, "Scene file (JSON)")->required();
  command->add_option("--trials", args->trials, "Number of trials")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  command->add_option("--jobs", args->jobs, "Parallel worker threads")
      ->capture_default_str()
      ->check(CLI::Range(1, 1024));
  command->add_option("--seed", args->seed, "Base seed")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  command
      ->add_option("--profile", args->profile,
                   "Planner profile: fast (the default) or paper (the published algorithm)")
      ->check(CLI::IsMember({"fast", "paper"}));
  command
      ->add_option("--time-limit", args->time_limit,
                   "Wall-clock budget per trial in seconds (default: the scene's)")
      ->check(CLI::PositiveNumber);
  command->add_option("--json", args->json, "Write every trial and the summary to this file");
  command->callback([args, &action] {
    action = [args] {
      const Scene scene = load_scene(args->scene);
      if (args->json) prepare_output_path(*args->json, "--json");
      const InterruptGuard guard;
      ProgressLine progress;
      BenchOptions options;
      options.trials = args->trials;
      options.jobs = args->jobs;
      options.seed = args->seed;
      options.profile = args->profile;
      options.time_limit_s = args->time_limit;
      options.cancel = &guard.flag();
      options.on_trial = [&progress](int finished, int total) {
        progress.update("bench: " + std::to_string(finished) + "/" + std::to_string(total) +
                        " trials");
      };
      const auto trials = run_bench(scene, options);
      progress.clear();
      const std::string label = problem_label(args->scene);
      const BenchSummary summary = summarize(trials);
      std::cout << format_bench_table(scene, label, summary);
      if (args->json) {
        write_file_atomically(*args->json, bench_to_json(label, summary, trials).dump(1) + "\n");
        std::printf("wrote %s\n", args->json->c_str());
      }
      if (guard.interrupted()) {
        print_error("interrupted after " + std::to_string(trials.size()) + " finished trials");
        return guard.exit_code();
      }
      const bool all_good = summary.reached == summary.trials && summary.invalid_plans == 0;
      return all_good ? kSuccess : kNegative;
    };
  });
}

}  // namespace graspless::cli
