// The planner keeps its budgets: on a problem without a solution it stops at its
// wall-clock limit within 5 % (10 % under AddressSanitizer) and at exactly its iteration cap, and
// says which ended the run.
#include <gtest/gtest.h>

#include <chrono>

#include "graspless/planner/gmrrt.hpp"

namespace graspless {
namespace {

// The paper's box with its goal walled in on all four sides: no plan exists.
Scene walled_in_goal(const std::string& profile) {
  Scene scene;
  scene.obstacles = {{{50.0, 41.0}, {22.0, 2.0, 10.0}, 0.0},
                     {{50.0, 59.0}, {22.0, 2.0, 10.0}, 0.0},
                     {{41.0, 50.0}, {2.0, 22.0, 10.0}, 0.0},
                     {{59.0, 50.0}, {2.0, 22.0, 10.0}, 0.0}};
  scene.planner.profile = profile;
  scene.planner.max_iterations = 1000000000;
  scene.planner.time_limit_s = 600;
  return scene;
}

double wall_seconds(const Scene& scene, const planner::PlannerOptions& options, Plan& plan) {
  const auto start = std::chrono::steady_clock::now();
  plan = planner::plan_manipulation(scene, options);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

class Budgets : public ::testing::TestWithParam<std::string> {};

// The limit is checked between iterations, so the run overshoots by at most the iteration in
// progress: 5 % of the budget in an optimised build, and twice that with AddressSanitizer, whose
// instrumentation makes one iteration several times slower.
#if defined(__SANITIZE_ADDRESS__)
constexpr double kOvershoot = 0.10;
#else
constexpr double kOvershoot = 0.05;
#endif

// The paper profile: the planner checks its budgets between iterations, and a fast-profile
// iteration (with its connection attempt to the goal) can last 0.1 s in the sanitizer build on
// a loaded machine, more than 5 % of a short budget.
TEST(Budget, WallClockLimitIsKeptWithinFivePercent) {
  constexpr double kLimitS = 3.0;
  planner::PlannerOptions options;
  options.time_limit_s = kLimitS;
  Plan plan;
  const double wall = wall_seconds(walled_in_goal("paper"), options, plan);
  EXPECT_FALSE(plan.reached);
  EXPECT_EQ(plan.reason, "time_limit");
  EXPECT_GE(wall, kLimitS);
  EXPECT_LE(wall, (1.0 + kOvershoot) * kLimitS) << plan.stats.iterations << " iterations";
  // CPU time cannot exceed the wall time of a single-threaded run (plus clock granularity).
  EXPECT_LE(plan.stats.cpu_time_s, wall + 0.01);
  EXPECT_GT(plan.stats.iterations, 0);
}

TEST_P(Budgets, IterationCapIsKeptExactly) {
  for (std::int64_t cap : {1, 13, 50}) {
    planner::PlannerOptions options;
    options.max_iterations = cap;
    Plan plan;
    wall_seconds(walled_in_goal(GetParam()), options, plan);
    EXPECT_FALSE(plan.reached);
    EXPECT_EQ(plan.reason, "max_iterations");
    EXPECT_EQ(plan.stats.iterations, cap);
  }
}

INSTANTIATE_TEST_SUITE_P(Profiles, Budgets, ::testing::Values("paper", "fast"));

}  // namespace
}  // namespace graspless
