#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "command_runner.hpp"
#include "graspless/regress/baseline.hpp"
#include "graspless/regress/outputs.hpp"

extern char** environ;

namespace {

namespace fs = std::filesystem;
using namespace graspless::regress;
using graspless::testing::CommandResult;
using graspless::testing::run_graspless;

const fs::path kRegression = fs::path(GRASPLESS_SOURCE_DIR) / "assets" / "regression";

fs::path fresh_folder(const std::string& name) {
  const fs::path folder = fs::path(::testing::TempDir()) / name;
  fs::remove_all(folder);
  fs::create_directories(folder);
  return folder;
}

nlohmann::json read_json(const fs::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

TEST(RegressCommand, BadSuiteIsBadInput) {
  const fs::path folder = fresh_folder("regress_cli_bad");
  std::ofstream(folder / "suite.json") << R"({"name": "x", "cases": [], "colour": 1})";
  const CommandResult result = run_graspless("regress " + (folder / "suite.json").string() +
                                             " --out " + (folder / "out").string());
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find("unknown key 'colour'"), std::string::npos) << result.output;
}

TEST(RegressCommand, MissingBaselineIsBadInputBeforeAnyRun) {
  const fs::path folder = fresh_folder("regress_cli_nobaseline");
  const CommandResult result =
      run_graspless("regress " + (kRegression / "smoke.json").string() + " --out " +
                    (folder / "out").string() + " --baseline " + (folder / "none.json").string());
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find("--update-baseline"), std::string::npos) << result.output;
  EXPECT_FALSE(fs::exists(folder / "out" / "summary.json"));
}

TEST(RegressCommand, BadShardIsBadInput) {
  const CommandResult result = run_graspless("regress " + (kRegression / "smoke.json").string() +
                                             " --out /tmp/x --shard 3/2");
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find("--shard"), std::string::npos) << result.output;
}

// Two shard folders of a synthetic two-case suite, written the way `regress --shard` writes them.
SuiteInfo synthetic_suite(const fs::path& baseline) {
  SuiteInfo suite;
  suite.name = "cli";
  suite.path = "/suites/cli.json";
  suite.baseline = baseline.string();
  suite.cases = {{"a", "a.json", "fast", {1, 2}, Expectation::kPass, ""}};
  return suite;
}

RunResult passing_run(int index, std::uint64_t seed) {
  RunResult run;
  run.index = index;
  run.case_name = "a";
  run.seed = seed;
  run.planned = true;
  run.validated = true;
  run.validation_passed = true;
  run.metrics = {{graspless::validate::Metric::kFinalPositionError, 0.1},
                 {graspless::validate::Metric::kFinalHeadingErrorDeg, 0.2},
                 {graspless::validate::Metric::kMaxPositionError, 0.3},
                 {graspless::validate::Metric::kMaxHeadingErrorDeg, 0.4}};
  run.folder = "a/seed-" + std::to_string(seed);
  return run;
}

void write_shard(const fs::path& folder, const SuiteInfo& suite, int index) {
  RegressSummary shard;
  shard.suite = suite;
  shard.shards = {std::to_string(index + 1) + "/2"};
  shard.runs = {passing_run(index, static_cast<std::uint64_t>(index + 1))};
  fs::create_directories(folder);
  write_report_files(make_report(shard, nullptr, "shard"), folder);
}

TEST(RegressMergeCommand, MergesShardsAndComparesWithTheBaseline) {
  const fs::path root = fresh_folder("regress_cli_merge");
  const SuiteInfo suite = synthetic_suite(root / "baseline.json");
  write_shard(root / "s1", suite, 0);
  write_shard(root / "s2", suite, 1);
  const std::string shards = (root / "s1").string() + " " + (root / "s2").string();
  CommandResult result = run_graspless("regress-merge " + shards + " --out " +
                                       (root / "merged").string() + " --update-baseline");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  ASSERT_TRUE(fs::exists(root / "baseline.json"));
  result = run_graspless("regress-merge " + shards + " --out " + (root / "merged").string());
  EXPECT_EQ(result.exit_code, 0) << result.output;
  const nlohmann::json summary = read_json(root / "merged" / "summary.json");
  EXPECT_TRUE(summary["complete"].get<bool>());
  EXPECT_EQ(summary["runs"].size(), 2U);
  EXPECT_EQ(summary["runs"][1]["folder"], "../s2/a/seed-2");
  EXPECT_TRUE(fs::exists(root / "merged" / "index.html"));
  EXPECT_TRUE(fs::exists(root / "merged" / "summary.md"));

  // A baseline that expected smaller errors: the merge names the metric and by how much.
  nlohmann::json baseline = read_json(root / "baseline.json");
  baseline["cases"]["a"]["metrics"]["worst_position_error"] = 0.1;
  std::ofstream(root / "baseline.json") << baseline.dump();
  result = run_graspless("regress-merge " + shards + " --out " + (root / "merged").string());
  EXPECT_EQ(result.exit_code, 1) << result.output;
  EXPECT_NE(result.output.find("a: worst_position_error rose from 0.1 to 0.3 by 0.2"),
            std::string::npos)
      << result.output;

  // One shard alone leaves runs missing.
  result = run_graspless("regress-merge " + (root / "s1").string() + " --out " +
                         (root / "half").string());
  EXPECT_EQ(result.exit_code, 1) << result.output;
  EXPECT_NE(result.output.find("incomplete: a (1 of 2 runs)"), std::string::npos) << result.output;
  // The same shard twice is bad input.
  result = run_graspless("regress-merge " + (root / "s1").string() + " " + (root / "s1").string() +
                         " --out " + (root / "twice").string());
  EXPECT_EQ(result.exit_code, 2) << result.output;
}

// Starts `graspless arguments...` without a shell, so the signal reaches it directly.
pid_t spawn_graspless(std::vector<std::string> arguments, const fs::path& log) {
  arguments.insert(arguments.begin(), GRASPLESS_BINARY);
  std::vector<char*> argv;
  for (std::string& argument : arguments) argv.push_back(argument.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  pid_t pid = 0;
  EXPECT_EQ(posix_spawn(&pid, GRASPLESS_BINARY, &actions, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  return pid;
}

TEST(RegressCommand, SigtermKeepsFinishedRunsAndExits143) {
  const fs::path root = fresh_folder("regress_cli_sigterm");
  // Twelve turns by pi, one at a time, take far longer than the three seconds before the signal
  // (about a second each here).
  std::ofstream(root / "suite.json")
      << nlohmann::json{{"name", "interrupt"},
                        {"defaults", {{"seeds", {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12}}}},
                        {"cases",
                         {{{"name", "turn"},
                           {"scene", (kRegression / "scenes" / "rotate_pi.json").string()}}}}}
             .dump();
  const pid_t pid = spawn_graspless({"regress", (root / "suite.json").string(), "--out",
                                     (root / "out").string(), "--update-baseline"},
                                    root / "log.txt");
  std::this_thread::sleep_for(std::chrono::seconds(3));
  ASSERT_EQ(kill(pid, SIGTERM), 0);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 143);
  const nlohmann::json summary = read_json(root / "out" / "summary.json");
  EXPECT_TRUE(summary["interrupted"].get<bool>());
  EXPECT_LT(summary["runs"].size(), 12U);
  EXPECT_FALSE(fs::exists(root / "baseline.json"));  // an interrupted run never rewrites it
  // It says what it stopped and what it kept.
  std::ifstream log_stream(root / "log.txt");
  const std::string log((std::istreambuf_iterator<char>(log_stream)),
                        std::istreambuf_iterator<char>());
  EXPECT_NE(log.find("interrupted: stopped the runs in progress after"), std::string::npos) << log;
  EXPECT_NE(log.find("kept their folders and a summary of them"), std::string::npos) << log;
}

}  // namespace
