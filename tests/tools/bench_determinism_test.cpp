// `graspless bench` gives the same per-trial results whatever --jobs is: trial i plans
// with a seed derived from --seed and i, and nothing else a thread does reaches the planner.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "command_runner.hpp"

namespace {

namespace fs = std::filesystem;
using graspless::testing::CommandResult;
using graspless::testing::run_graspless;

// The fields that measure the machine rather than the plan.
nlohmann::json trials_without_timing(const fs::path& path) {
  std::ifstream stream(path);
  nlohmann::json trials = nlohmann::json::parse(stream).at("trials");
  for (auto& trial : trials) {
    trial.erase("cpu_time_s");
    trial.erase("check_cpu_s");
    trial.erase("simplify_cpu_s");
    trial.erase("step_check_s");
  }
  return trials;
}

TEST(BenchDeterminism, OneAndTwoJobsGiveIdenticalTrials) {
  const fs::path dir = fs::path(::testing::TempDir()) /
                       ("graspless_bench_determinism_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  // The paper profile on a short problem: trials differ in length and outcome, and an iteration
  // budget (not a wall-clock one) ends those that run long, so load cannot change a result.
  std::ofstream(dir / "short.json") << R"({
    "field": {"size": [30, 30]}, "start": [10, 10, 0], "goal": [18, 14, 0.5],
    "planner": {"profile": "paper", "max_iterations": 1500, "time_limit_s": 600}
  })";
  const std::string common = "bench " + (dir / "short.json").string() + " --trials 6 --seed 11";
  const CommandResult serial =
      run_graspless(common + " --jobs 1 --json " + (dir / "serial.json").string());
  ASSERT_LE(serial.exit_code, 1) << serial.output;
  const CommandResult parallel =
      run_graspless(common + " --jobs 2 --json " + (dir / "parallel.json").string());
  ASSERT_LE(parallel.exit_code, 1) << parallel.output;
  EXPECT_EQ(serial.exit_code, parallel.exit_code);

  const nlohmann::json one = trials_without_timing(dir / "serial.json");
  const nlohmann::json two = trials_without_timing(dir / "parallel.json");
  ASSERT_EQ(one.size(), 6u);
  EXPECT_EQ(one.dump(1), two.dump(1));
  // The comparison means something only if the trials differ among themselves.
  std::set<std::int64_t> iteration_counts;
  for (const auto& trial : one) iteration_counts.insert(trial.at("iterations").get<std::int64_t>());
  EXPECT_GT(iteration_counts.size(), 1u) << one.dump(1);
  fs::remove_all(dir);
}

}  // namespace
