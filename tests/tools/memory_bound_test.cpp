// The planner's memory on a problem it cannot solve: a goal inside concentric square rings of
// 5,000 unit boxes (before candidate locations had a cap this grew past 800 MB within a minute).
// Today the candidates stay at their initial count here, since extensions near the start succeed;
// memory grows with the search tree. The budget is counted in iterations, so the tree is the same
// on every machine (a time budget grows it with the machine's speed): the nightly suite's 20,000
// iterations must run in under 300 MB, at most 10 KB per tree node. About 40 s, so nightly.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>

#include "command_runner.hpp"
#include "text_files.hpp"

namespace {

namespace fs = std::filesystem;
using graspless::testing::CommandResult;
using graspless::testing::read_text;
using graspless::testing::run_graspless;
using graspless::testing::write_file;
using nlohmann::json;

constexpr int kObstacles = 5000;
constexpr int kIterations = 20000;

json walled_in_goal_scene() {
  const double goal_x = 50.0;
  const double goal_y = 60.0;
  json obstacles = json::array();
  for (int ring = 8; obstacles.size() < kObstacles; ++ring) {
    for (int i = -ring; i < ring; ++i) {
      const double along = i + 0.5;
      for (const auto& [x, y] :
           {std::pair{goal_x + along, goal_y - ring}, std::pair{goal_x + ring, goal_y + along},
            std::pair{goal_x - along, goal_y + ring}, std::pair{goal_x - ring, goal_y - along}}) {
        if (obstacles.size() < kObstacles) {
          obstacles.push_back({{"center", {x, y}}, {"size", {1, 1, 10}}, {"yaw", 0}});
        }
      }
    }
  }
  return {{"field", {{"size", {100, 100}}}},
          {"obstacles", obstacles},
          {"start", {50, 5, 0}},
          {"goal", {goal_x, goal_y, 0}}};
}

TEST(MemoryBound, AGoalWalledInByFiveThousandObstaclesRunsItsBudgetUnder300MB) {
  const fs::path dir =
      fs::path(::testing::TempDir()) / ("graspless_memory_bound_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  write_file(dir / "walled_in_goal.json", walled_in_goal_scene().dump());
  const CommandResult result = run_graspless(
      "plan " + (dir / "walled_in_goal.json").string() + " -o " + (dir / "plan.json").string() +
      " --max-iterations " + std::to_string(kIterations) + " --time-limit 1000");
  EXPECT_EQ(result.exit_code, 1) << result.output;
  const json plan = json::parse(read_text(dir / "plan.json"));
  EXPECT_EQ(plan["reason"], "max_iterations");
  rusage usage{};
  ASSERT_EQ(getrusage(RUSAGE_CHILDREN, &usage), 0);
  // ru_maxrss (KiB) of the largest finished child process: here the planner is the only one.
  EXPECT_LT(usage.ru_maxrss, 300 * 1024) << "peak RSS " << usage.ru_maxrss / 1024 << " MiB";
  const int nodes = plan["stats"]["tree_nodes"].get<int>();
  ASSERT_GT(nodes, 0);
  EXPECT_LT(usage.ru_maxrss / nodes, 10) << "KiB per tree node";
  std::printf("peak RSS %ld MiB after %d iterations, %d tree nodes, %.1f candidates per face\n",
              usage.ru_maxrss / 1024, plan["stats"]["iterations"].get<int>(),
              plan["stats"]["tree_nodes"].get<int>(),
              plan["stats"]["candidates_per_face"].get<double>());
  fs::remove_all(dir);
}

}  // namespace
