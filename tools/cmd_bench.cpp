#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "graspless/model/atomic_file.hpp"
#include "graspless/model/scene.hpp"
#include "graspless/planner/bench.hpp"
#include "planning.hpp"
#ifdef GRASPLESS_HAVE_OMPL
#include "graspless/compare/ompl_planner.hpp"
#endif

namespace graspless::cli {
namespace {

constexpr const char* kOmplPrefix = "ompl:";
constexpr const char* kOmplNames[] = {"RRT", "RRTConnect", "KPIECE1"};

struct BenchArguments {
  std::string scene;
  int trials = 100;
  int jobs = 1;
  std::uint64_t seed = 1;
  std::optional<std::string> trial_range;
  std::vector<std::string> planners{"gmrrt"};
  PlannerArguments planner;  // all but --seed, which is the base seed above
  std::optional<std::string> json;
};

// One --planner value: GMRRT with a profile (none: --profile or the scene's), or an OMPL planner.
struct PlannerChoice {
  std::string spec;
  std::optional<std::string> profile;
  std::optional<std::string> ompl_name;
};

std::string accepted_planners() {
  std::string accepted = "gmrrt, gmrrt:fast, gmrrt:paper";
  for (const char* name : kOmplNames) accepted += std::string(", ") + kOmplPrefix + name;
  return accepted;
}

PlannerChoice parse_planner(const std::string& spec, const std::optional<std::string>& profile) {
  if (spec == "gmrrt") return {spec, profile, std::nullopt};
  if (spec == "gmrrt:fast" || spec == "gmrrt:paper") return {spec, spec.substr(6), std::nullopt};
  if (spec.rfind(kOmplPrefix, 0) == 0) {
#ifdef GRASPLESS_HAVE_OMPL
    const std::string name = spec.substr(std::string(kOmplPrefix).size());
    try {
      const compare::OmplPlanner known(name);  // rejects unknown names before any work starts
    } catch (const InputError& error) {
      throw InputError("--planner " + spec + ": " + error.what());
    }
    return {spec, std::nullopt, name};
#else
    throw InputError("--planner " + spec +
                     ": OMPL is not available in this build (it was not found, or "
                     "GRASPLESS_WITH_OMPL was off, when the build was configured; install "
                     "libompl-dev and configure again)");
#endif
  }
  throw InputError("--planner '" + spec + "' is not known (accepted: " + accepted_planners() + ")");
}

std::vector<PlannerChoice> parse_planners(const BenchArguments& args) {
  std::vector<PlannerChoice> choices;
  bool plain_gmrrt = false;
  for (const std::string& spec : args.planners) {
    choices.push_back(parse_planner(spec, args.planner.profile));
    plain_gmrrt = plain_gmrrt || spec == "gmrrt";
  }
  if (args.planner.profile && !plain_gmrrt) {
    throw InputError("--profile applies to --planner gmrrt only (use gmrrt:fast or gmrrt:paper)");
  }
  return choices;
}

std::vector<planner::TrialResult> run_choice(const Scene& scene, const PlannerChoice& choice,
                                             planner::BenchOptions options) {
  if (!choice.ompl_name) {
    options.profile = choice.profile;
    return planner::run_bench(scene, options);
  }
#ifdef GRASPLESS_HAVE_OMPL
  return compare::run_ompl_bench(scene, compare::OmplPlanner(*choice.ompl_name), options);
#else
  throw InputError("--planner " + choice.spec + ": OMPL is not available in this build");
#endif
}

struct TrialRange {
  int first = 0;
  int end = 0;
};

// "A:B": trials A to B - 1.
TrialRange parse_trial_range(const std::string& text) {
  const std::size_t colon = text.find(':');
  const auto fail = [&text]() -> TrialRange {
    throw InputError("option --trial-range: '" + text +
                     "' is not FIRST:END with 0 <= FIRST < END <= 1000000, e.g. 0:25");
  };
  if (colon == std::string::npos) return fail();
  try {
    std::size_t used_first = 0;
    std::size_t used_end = 0;
    const int first = std::stoi(text.substr(0, colon), &used_first);
    const int end = std::stoi(text.substr(colon + 1), &used_end);
    if (used_first != colon || used_end != text.size() - colon - 1 || first < 0 || end <= first ||
        end > 1000000) {
      return fail();
    }
    return {first, end};
  } catch (const std::logic_error&) {
    return fail();
  }
}

std::string problem_label(const std::string& path, const PlannerChoice& choice) {
  const std::string stem = std::filesystem::path(path).stem().string();
  return choice.spec == "gmrrt" ? stem : stem + " " + choice.spec;
}

std::string planner_help() {
  std::string help =
      "Planner, repeatable to compare several in one run: gmrrt (the default; profile from "
      "--profile or the scene), gmrrt:fast, gmrrt:paper";
  for (const char* name : kOmplNames) help += std::string(", ") + kOmplPrefix + name;
#ifdef GRASPLESS_HAVE_OMPL
  help +=
      " (OMPL's planners over object pose and finger set, GMRRT's step check as motion "
      "validator; this build has OMPL)";
#else
  help +=
      " (OMPL's planners: not available in this build, OMPL was not found or not wanted "
      "when it was configured; asking for one exits with 2)";
#endif
  return help;
}

}  // namespace

void add_bench_command(CLI::App& app, Action& action) {
  auto* command = app.add_subcommand(
      "bench",
      "Run many independently seeded planning trials in parallel and print Table-1 style "
      "statistics (success, CPU time percentiles, regrasps, candidates per face, samples) next "
      "to the paper's row, one table per --planner. Trial i uses a seed derived from --seed and "
      "i, so results do not depend on --jobs. Exit 1 when a trial failed or a plan failed "
      "check-plan.");
  auto args = std::make_shared<BenchArguments>();
  command->add_option("scene", args->scene, "Scene file (JSON)")->required();
  auto* trials = command->add_option("--trials", args->trials, "Number of trials")
                     ->capture_default_str()
                     ->check(CLI::Range(1, 1000000));
  command
      ->add_option("--trial-range", args->trial_range,
                   "FIRST:END: run only trials FIRST to END - 1 of the bench, as one shard of it "
                   "(each trial's seed depends on --seed and its index only; merge the shards' "
                   "--json files with bench-merge)")
      ->excludes(trials);
  command->add_option("--jobs", args->jobs, "Parallel worker threads")
      ->capture_default_str()
      ->check(CLI::Range(1, 1024));
  command->add_option("--seed", args->seed, "Base seed")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  command->add_option("--planner", args->planners, planner_help())->capture_default_str();
  add_planner_options(*command, args->planner, SeedOption::kLeaveOut);
  command->add_option("--json", args->json,
                      "Write every trial and the summary to this file (an array of them when "
                      "several planners run; - for standard output)");
  command->callback([args, &action] {
    action = [args] {
      const std::vector<PlannerChoice> choices = parse_planners(*args);
      const Scene scene = load_scene(args->scene);
      std::optional<OutputFile> json_output;
      if (args->json)
        json_output.emplace(*args->json, "--json", std::vector<std::filesystem::path>{args->scene});
      // The tables go where the JSON does not.
      std::ostream& tables = json_output && json_output->to_stdout() ? std::cerr : std::cout;
      const InterruptGuard guard;
      ProgressLine progress;
      nlohmann::json runs = nlohmann::json::array();
      bool all_good = true;
      const TrialRange range =
          args->trial_range ? parse_trial_range(*args->trial_range) : TrialRange{0, args->trials};
      for (const PlannerChoice& choice : choices) {
        planner::BenchOptions options;
        options.first_trial = range.first;
        options.trials = range.end - range.first;
        options.jobs = args->jobs;
        options.seed = args->seed;
        options.time_limit_s = args->planner.time_limit;
        options.max_iterations = args->planner.max_iterations;
        options.cancel = &guard.flag();
        options.on_trial = [&progress, &choice](int finished, int total) {
          progress.update("bench " + choice.spec + ": " + std::to_string(finished) + "/" +
                          std::to_string(total) + " trials");
        };
        const auto trials = run_choice(scene, choice, options);
        progress.clear();
        const std::string label = problem_label(args->scene, choice);
        const planner::BenchSummary summary = summarize(trials);
        tables << "planner " << choice.spec << "\n"
               << planner::format_bench_table(scene, label, summary) << std::flush;
        nlohmann::json run = planner::bench_to_json(label, summary, trials);
        planner::add_identity(
            run, {label, choice.spec, planner::scene_digest(scene), args->seed, choice.profile,
                  args->planner.time_limit, args->planner.max_iterations, range.first, range.end});
        runs.push_back(std::move(run));
        all_good = all_good && summary.reached == summary.trials && summary.invalid_plans == 0;
        if (guard.interrupted()) {
          print_error("interrupted after " + std::to_string(trials.size()) +
                      " finished trials of " + choice.spec);
          break;
        }
      }
      if (json_output) {
        const nlohmann::json& document = runs.size() == 1 ? runs.front() : runs;
        json_output->write(document.dump(1) + "\n");
        std::fprintf(json_output->messages(), "wrote %s\n", json_output->name().c_str());
      }
      if (guard.interrupted()) return guard.exit_code();
      return all_good ? kSuccess : kNegative;
    };
  });
}

void add_bench_merge_command(CLI::App& app, Action& action) {
  auto* command = app.add_subcommand(
      "bench-merge",
      "Merge the --json files of bench shards (bench --trial-range) into the result of the whole "
      "bench: the same trials and, timings aside, the same statistics as one run with the same "
      "--seed. The shards must be of this scene, one planner, one seed and budget, and cover "
      "consecutive ranges without overlap. Exit 0 when merged (1 when a trial failed, as bench), "
      "2 when the shards do not fit together.");
  struct Arguments {
    std::string scene;
    std::vector<std::string> shards;
    std::optional<std::string> json;
  };
  auto args = std::make_shared<Arguments>();
  command->add_option("scene", args->scene, "Scene file (JSON) the shards were run on")->required();
  command->add_option("shards", args->shards, "bench --json files of the shards")->required();
  command->add_option("--json", args->json,
                      "Write the merged trials and summary to this file (- for standard output)");
  command->callback([args, &action] {
    action = [args] {
      const Scene scene = load_scene(args->scene);
      std::vector<std::filesystem::path> inputs{args->scene};
      std::vector<planner::BenchRun> shards;
      for (const std::string& path : args->shards) {
        const nlohmann::json document = read_json_file(path);
        if (!document.is_object()) {
          throw InputError(path + ": expected the --json of a bench with one --planner");
        }
        shards.push_back(planner::parse_bench_run(document, path));
        inputs.emplace_back(path);
        if (shards.back().identity.scene_digest != planner::scene_digest(scene)) {
          throw InputError(path +
                           ": key 'bench.scene_digest': the shard was run on another "
                           "scene than " +
                           args->scene);
        }
      }
      std::optional<OutputFile> json_output;
      if (args->json) json_output.emplace(*args->json, "--json", inputs);
      const planner::BenchRun merged = planner::merge_bench_runs(std::move(shards));
      const planner::BenchSummary summary = planner::summarize(merged.trials);
      std::ostream& tables = json_output && json_output->to_stdout() ? std::cerr : std::cout;
      tables << "planner " << merged.identity.planner << ", trials " << merged.identity.first_trial
             << ":" << merged.identity.end_trial << " from " << args->shards.size() << " shards\n"
             << planner::format_bench_table(scene, merged.identity.problem, summary) << std::flush;
      if (json_output) {
        nlohmann::json run =
            planner::bench_to_json(merged.identity.problem, summary, merged.trials);
        planner::add_identity(run, merged.identity);
        json_output->write(run.dump(1) + "\n");
        std::fprintf(json_output->messages(), "wrote %s\n", json_output->name().c_str());
      }
      return summary.reached == summary.trials && summary.invalid_plans == 0 ? kSuccess : kNegative;
    };
  });
}

}  // namespace graspless::cli
