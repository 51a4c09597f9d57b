#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>

#include "cli_support.hpp"
#include "graspless/regress/baseline.hpp"
#include "graspless/regress/outputs.hpp"
#include "graspless/regress/runner.hpp"
#include "graspless/regress/suite.hpp"

namespace graspless::cli {
namespace {

namespace fs = std::filesystem;
using namespace graspless::regress;

// How the end of `regress` and `regress-merge` is the same: compare with (or rewrite) the
// baseline, write the summary files and choose the exit code.
struct Finish {
  std::optional<std::string> baseline;  // --baseline, else the suite's
  bool update_baseline = false;
};

fs::path baseline_path(const Finish& finish, const SuiteInfo& suite) {
  return finish.baseline ? fs::path(*finish.baseline) : fs::path(suite.baseline);
}

void require_baseline(const fs::path& path) {
  if (!fs::exists(path)) {
    throw InputError("option --baseline: no baseline file '" + path.string() +
                     "' (write one from a complete run with --update-baseline)");
  }
}

int publish(const SuiteReport& report, const fs::path& out) {
  write_report_files(report, out);
  std::printf("%s", report_markdown(report).c_str());
  std::printf("wrote %s/{summary.json,summary.md,index.html}\n", out.c_str());
  if (report.comparison && report.comparison->regressed()) {
    for (const MetricChange& change : report.comparison->regressions) {
      print_error("regression: " + change.describe());
    }
    for (const std::string& name : report.comparison->incomplete_cases) {
      print_error("incomplete: " + name);
    }
    return kNegative;
  }
  return kSuccess;
}

// For a complete, uninterrupted summary: compare, and with --update-baseline also rewrite it.
int compare_and_publish(RegressSummary summary, const Finish& finish, const fs::path& out) {
  const fs::path path = baseline_path(finish, summary.suite);
  std::optional<Baseline> previous;
  if (fs::exists(path)) previous = load_baseline(path);
  if (!finish.update_baseline) require_baseline(path);
  const std::string suite_name = summary.suite.name;
  const SuiteReport report =
      make_report(std::move(summary), previous ? &*previous : nullptr, "no baseline file yet");
  if (!finish.update_baseline) return publish(report, out);
  save_baseline(make_baseline(suite_name, report.cases, previous ? &*previous : nullptr), path);
  publish(report, out);
  std::printf("rewrote the baseline %s\n", path.c_str());
  return kSuccess;
}

void add_finish_options(CLI::App& command, Finish& finish) {
  command.add_option("--baseline", finish.baseline,
                     "Baseline file (default: the suite's, assets/regression/baseline.json for the "
                     "nightly suite)");
  command.add_flag("--update-baseline", finish.update_baseline,
                   "Rewrite the baseline from this run (keeping its tolerances) instead of "
                   "failing on differences; needs the whole suite");
}

std::string describe_run(const RunResult& run) {
  return run.case_name + " seed " + std::to_string(run.seed) +
         (run.passed() ? " passed" : " FAILED");
}

struct RegressArguments {
  std::string command_line;
  std::string suite;
  std::string out;
  int jobs = 1;
  std::string shard = "1/1";
  bool video = false;
  int physics_check_replays = 0;  // 0: off
  Finish finish;
};

int run_regress(const RegressArguments& args) {
  const Suite suite = load_suite(args.suite);
  const Shard shard = parse_shard(args.shard);
  if (!shard.whole() && args.finish.update_baseline) {
    throw InputError("option --update-baseline: needs the whole suite, not shard " + shard.text() +
                     " (merge the shards with regress-merge --update-baseline)");
  }
  if (shard.whole() && !args.finish.update_baseline) {
    require_baseline(baseline_path(args.finish, describe_suite(suite)));
  }
  const fs::path out(args.out);
  const DirectoryLock lock = prepare_output_directory(out, "--out", {args.suite},
                                                      {"summary.json", "summary.md", "index.html"});
  const std::vector<RunSpec> runs = select_shard(enumerate_runs(suite), shard);
  const InterruptGuard guard;
  ProgressLine progress;
  const auto start = std::chrono::steady_clock::now();
  RunOptions options;
  options.jobs = args.jobs;
  options.video = args.video;
  options.physics_check_replays = args.physics_check_replays;
  options.command_line = args.command_line;
  options.cancel = &guard.flag();
  options.on_run = [&](const RunProgress& p) {
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    progress.update("regress: " + std::to_string(p.finished) + "/" + std::to_string(p.total) +
                    " runs, " + std::to_string(p.failed) + " failed, " +
                    std::to_string(static_cast<int>(elapsed)) + " s; last " +
                    describe_run(*p.last));
  };
  RegressSummary summary;
  summary.suite = describe_suite(suite);
  summary.shards = {shard.text()};
  summary.jobs = args.jobs;
  summary.runs = run_suite(suite, runs, out, options);
  progress.clear();
  summary.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  summary.interrupted = guard.interrupted();
  if (summary.interrupted) {
    const std::size_t finished = summary.runs.size();
    publish(make_report(std::move(summary), nullptr, "interrupted"), out);
    print_error("interrupted: stopped the runs in progress after " + std::to_string(finished) +
                " of " + std::to_string(runs.size()) +
                " finished; kept their folders and a summary of them in " + out.string() +
                " (not compared with the baseline; a run stopped mid-way may have left its "
                "plan.json, but it is not in the summary)");
    return guard.exit_code();
  }
  if (!shard.whole()) {
    return publish(make_report(std::move(summary), nullptr,
                               "shard " + shard.text() + " (compare after regress-merge)"),
                   out);
  }
  return compare_and_publish(std::move(summary), args.finish, out);
}

void add_regress_command(CLI::App& app, Action& action, const std::string& command_line) {
  auto* command = app.add_subcommand(
      "regress",
      "Run a regression suite: for every case and seed plan, check the plan, replay it in Bullet "
      "and validate it; summarise per case and compare with the baseline. Writes "
      "DIR/<case>/seed-<n>/ and DIR/{summary.json,summary.md,index.html}. Exit 0 when nothing "
      "regressed, 1 on a regression (each named with how much it moved), 2 on bad input.");
  auto args = std::make_shared<RegressArguments>();
  args->command_line = command_line;
  command
      ->add_option("suite", args->suite, "Suite file (JSON), e.g. assets/regression/nightly.json")
      ->required();
  command->add_option("--out", args->out, "Output folder")->required();
  command->add_option("--jobs", args->jobs, "Runs in parallel (results do not depend on it)")
      ->check(CLI::Range(1, 256));
  command->add_option("--shard", args->shard,
                      "Run only shard K of N (runs whose index is K-1 modulo N); merge the shard "
                      "folders with regress-merge");
  command->add_flag("--video", args->video, "Also render each replay's video (slow)");
  command
      ->add_option("--physics-check", args->physics_check_replays,
                   "Plan every run with the physics check (plan --physics-check), at most N "
                   "replays each; the summary then adds first_try_pass_rate, mean_replays and "
                   "the check's CPU overhead in replays")
      ->check(CLI::Range(1, 1000));
  add_finish_options(*command, args->finish);
  command->callback([args, &action] { action = [args] { return run_regress(*args); }; });
}

struct MergeArguments {
  std::vector<std::string> folders;
  std::string out;
  Finish finish;
};

int run_merge(const MergeArguments& args) {
  std::vector<std::pair<RegressSummary, fs::path>> shards;
  for (const std::string& folder : args.folders) {
    shards.emplace_back(load_summary(fs::path(folder) / "summary.json"), folder);
  }
  const fs::path out(args.out);
  std::vector<fs::path> inputs;
  for (const std::string& folder : args.folders)
    inputs.push_back(fs::path(folder) / "summary.json");
  const DirectoryLock lock =
      prepare_output_directory(out, "--out", inputs, {"summary.json", "summary.md", "index.html"});
  RegressSummary merged = merge_summaries(shards, out);
  if (args.finish.update_baseline && (!merged.complete() || merged.interrupted)) {
    throw InputError(
        "option --update-baseline: the shards hold " + std::to_string(merged.runs.size()) + " of " +
        std::to_string(merged.suite.total_runs()) + " runs; a baseline needs the whole suite");
  }
  return compare_and_publish(std::move(merged), args.finish, out);
}

void add_merge_command(CLI::App& app, Action& action) {
  auto* command = app.add_subcommand(
      "regress-merge",
      "Merge the output folders of `regress --shard K/N` runs into one summary and compare it "
      "with the baseline. Exit 0 when nothing regressed, 1 on a regression or missing runs.");
  auto args = std::make_shared<MergeArguments>();
  command->add_option("folders", args->folders, "Shard output folders (each with summary.json)")
      ->required();
  command->add_option("--out", args->out, "Folder for the merged summary")->required();
  add_finish_options(*command, args->finish);
  command->callback([args, &action] { action = [args] { return run_merge(*args); }; });
}

}  // namespace

void add_regress_commands(CLI::App& app, Action& action, const std::string& command_line) {
  add_regress_command(app, action, command_line);
  add_merge_command(app, action);
}

}  // namespace graspless::cli
