#include "graspless/compare/ompl_planner.hpp"

#include <gtest/gtest.h>

#include "command_runner.hpp"
#include "graspless/planner/plan_checker.hpp"

namespace graspless::compare {
namespace {

Scene plan_a() {
  return load_scene(std::string(GRASPLESS_SOURCE_DIR) + "/assets/scenes/plan_a.json");
}

// Budgets are motion checks, not seconds, so the outcome does not depend on the machine's load.
planner::PlannerOptions small_budget(std::uint64_t seed) {
  planner::PlannerOptions options;
  options.seed = seed;
  options.max_iterations = 20000;
  options.time_limit_s = 600;
  return options;
}

std::vector<Pose> poses_of(const Plan& plan) {
  std::vector<Pose> poses;
  for (const Waypoint& waypoint : plan.path) poses.push_back(waypoint.pose);
  return poses;
}

class EveryOmplPlanner : public ::testing::TestWithParam<std::string> {};

// With the paper's threshold alone (min_z 0): OMPL's planners keep the 4 initial candidates per
// face, and with them RRTConnect finds no plan for Plan A at the default min_z (0 of 2 trials
// within 200,000 motion checks), while RRT and KPIECE1 do (the tests below).
TEST_P(EveryOmplPlanner, SolvesPlanAWithAPlanThatPassesCheckPlan) {
  const OmplPlanner planner(GetParam());
  Scene scene = plan_a();
  scene.planner.rules.min_z = 0.0;
  const Plan plan = planner.plan(scene, small_budget(7));
  ASSERT_TRUE(plan.reached) << GetParam() << " stopped: " << plan.reason;
  const planner::PlanCheck check = planner::check_plan(plan);
  EXPECT_TRUE(check.valid) << "waypoint " << check.waypoint << ": " << check.reason;
  EXPECT_EQ(plan.profile, "ompl:" + GetParam());
  EXPECT_GT(plan.stats.step_checks, 0);
  EXPECT_GT(plan.stats.tree_nodes, 1);
}

INSTANTIATE_TEST_SUITE_P(Compare, EveryOmplPlanner,
                         ::testing::ValuesIn(OmplPlanner::known_names()));

TEST(OmplPlanner, SameSeedSamePlanWhateverRanBefore) {
  const OmplPlanner planner("KPIECE1");
  const Plan first = planner.plan(plan_a(), small_budget(3));
  const Plan other = OmplPlanner("RRT").plan(plan_a(), small_budget(4));
  const Plan again = planner.plan(plan_a(), small_budget(3));
  ASSERT_TRUE(first.reached);
  EXPECT_EQ(poses_of(first), poses_of(again));
  EXPECT_EQ(first.stats.step_checks, again.stats.step_checks);
  EXPECT_NE(poses_of(first), poses_of(other));
}

TEST(OmplPlanner, StopsAtTheIterationCapWithAReason) {
  planner::PlannerOptions options = small_budget(1);
  options.max_iterations = 3;
  const Plan plan = OmplPlanner("RRT").plan(plan_a(), options);
  EXPECT_FALSE(plan.reached);
  EXPECT_EQ(plan.reason, "max_iterations");
  EXPECT_TRUE(plan.path.empty());
}

TEST(OmplPlanner, RejectsAnUnknownPlannerNamingTheAcceptedOnes) {
  try {
    OmplPlanner planner("PRM");
    FAIL() << "an unknown planner was accepted";
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("'PRM'"), std::string::npos) << message;
    EXPECT_NE(message.find("RRT, RRTConnect, KPIECE1"), std::string::npos) << message;
  }
}

TEST(BenchCommand, RejectsAnUnknownOmplPlannerWithExitTwo) {
  const auto result = testing::run_graspless(std::string("bench ") + GRASPLESS_SOURCE_DIR +
                                             "/assets/scenes/plan_a.json --planner ompl:PRM");
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find("ompl:PRM"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("accepted"), std::string::npos) << result.output;
}

// KPIECE1's second trial joins motions whose controls, carried over from the motion before, do
// not go through again; its plan must still pass check-plan. The budget is motion checks.
TEST(BenchCommand, ComparesOmplAndGmrrtInOneRun) {
  const auto result = testing::run_graspless(
      std::string("bench ") + GRASPLESS_SOURCE_DIR +
      "/assets/scenes/plan_a.json --trials 2 --jobs 1 --max-iterations 20000 --time-limit 600 "
      "--planner gmrrt:fast --planner ompl:KPIECE1");
  EXPECT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("planner gmrrt:fast"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("planner ompl:KPIECE1"), std::string::npos) << result.output;
  std::size_t tables = 0;
  for (std::size_t at = result.output.find("trials 2, reached 2, plans failing check-plan 0;");
       at != std::string::npos;
       at = result.output.find("trials 2, reached 2, plans failing check-plan 0;", at + 1)) {
    ++tables;
  }
  EXPECT_EQ(tables, 2u) << result.output;
}

}  // namespace
}  // namespace graspless::compare
