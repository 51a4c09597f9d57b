#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "graspless/model/plan.hpp"
#include "graspless/planner/bench.hpp"
#include "graspless/planner/gmrrt.hpp"
#include "graspless/planner/move_checker.hpp"
#include "graspless/planner/plan_checker.hpp"
#include "graspless/planner/random.hpp"
#include "test_scenes.hpp"

namespace graspless::planner {
namespace {

using testing::without_cpu_time;

TEST(Random, IsReproducibleAndInRange) {
  Random a(7);
  Random b(7);
  for (int i = 0; i < 1000; ++i) {
    const double x = a.uniform();
    EXPECT_EQ(x, b.uniform());
    EXPECT_GE(x, 0.0);
    EXPECT_LT(x, 1.0);
    EXPECT_LT(a.below(3), 3u);
    b.below(3);
  }
  EXPECT_NE(derive_seed(1, 0), derive_seed(1, 1));
  EXPECT_NE(derive_seed(1, 0), derive_seed(2, 0));
  EXPECT_THROW(a.below(0), std::invalid_argument);
}

TEST(MoveChecker, ReportsHowFarAMoveGotAndWhy) {
  Scene scene;
  scene.obstacles.push_back({{40, 20}, {4, 20, 10}, 0.0});
  const Body body(scene.object);
  const CollisionChecker collision(scene, body);
  mechanics::StabilityEvaluator stability(scene, body);
  MoveChecker mover(scene, body, collision, stability);
  const std::vector<FingerLocation> pinch{{2, 0, -2}, {3, 0, -2}};  // +y and -y faces
  // Dragging along +x towards the wall at x = 38: the object (half width 2.5) stops at 35.5.
  const MoveResult blocked = mover.check({30, 20, 0}, {40, 20, 0}, pinch, {});
  EXPECT_EQ(blocked.steps_planned, 100);
  EXPECT_EQ(blocked.stop, MoveStop::kObjectCollision);
  EXPECT_NEAR(blocked.steps.back().pose.x, 35.5, 0.1 + 1e-9);
  EXPECT_NEAR(blocked.failure_rate(), 1.0 - blocked.steps_done() / 100.0, 1e-12);
  for (const MoveStep& step : blocked.steps) EXPECT_GE(step.z, scene.planner.z_min);
  // A single pusher cannot hold the moment (z = 0 < z_min): stops at the first step.
  const std::vector<FingerLocation> pusher{{1, 0, -3}, {2, 0, 3}};
  const MoveResult unstable = mover.check({10, 10, 0}, {15, 10, 0}, pusher, {});
  EXPECT_EQ(unstable.stop, MoveStop::kUnstable);
  EXPECT_EQ(unstable.steps_done(), 0);
  EXPECT_DOUBLE_EQ(unstable.failure_rate(), 1.0);
  // The last step lands exactly on the target.
  const MoveResult free = mover.check({10, 10, 0}, {12, 11, 0.1}, pinch, {});
  ASSERT_EQ(free.stop, MoveStop::kReached);
  EXPECT_EQ(free.steps.back().pose, (Pose{12, 11, 0.1}));
}

TEST(Planner, SameSeedGivesTheSamePlan) {
  const Scene scene = testing::short_problem();
  PlannerOptions options;
  options.seed = 11;
  const Plan first = plan_manipulation(scene, options);
  const Plan second = plan_manipulation(scene, options);
  ASSERT_TRUE(first.reached);
  EXPECT_EQ(without_cpu_time(first), without_cpu_time(second));
  options.seed = 12;
  EXPECT_NE(without_cpu_time(plan_manipulation(scene, options)), without_cpu_time(first));
}

TEST(PlanChecker, RefusesAForgedForceMargin) {
  const Scene scene = testing::short_problem();
  PlannerOptions options;
  options.seed = 2;
  Plan plan = plan_manipulation(scene, options);
  ASSERT_TRUE(plan.reached);
  ASSERT_TRUE(check_plan(plan).valid);
  for (Waypoint& waypoint : plan.path) {
    if (waypoint.action == WaypointAction::kMove) {
      *waypoint.force_margin += 1.0;
      break;
    }
  }
  const PlanCheck check = check_plan(plan);
  EXPECT_FALSE(check.valid);
  EXPECT_NE(check.reason.find("force_margin"), std::string::npos) << check.reason;
}

TEST(Planner, BudgetsEndTheRunAndSayWhich) {
  const Scene scene = testing::short_problem();
  PlannerOptions options;
  options.max_iterations = 1;
  const Plan capped = plan_manipulation(scene, options);
  EXPECT_FALSE(capped.reached);
  EXPECT_EQ(capped.reason, "max_iterations");
  EXPECT_TRUE(capped.path.empty());
  EXPECT_EQ(capped.stats.iterations, 1);
  Scene far = scene;
  far.goal = {90, 90, 3.0};
  PlannerOptions quick;
  quick.time_limit_s = 0.2;
  const Plan timed = plan_manipulation(far, quick);
  if (!timed.reached) {
    EXPECT_EQ(timed.reason, "time_limit");
    // The limit is checked between iterations, so the one running when it passes finishes; under
    // the sanitizers on a loaded machine that alone can take a good part of a second.
    EXPECT_LT(timed.stats.cpu_time_s, 0.2 + 1.0);
  }
}

TEST(FastProfile, IsTheDefault) { EXPECT_EQ(Scene{}.planner.profile, "fast"); }

TEST(Planner, UnknownProfileIsBadInput) {
  PlannerOptions options;
  options.profile = "nonsense";
  EXPECT_THROW(plan_manipulation(testing::short_problem(), options), InputError);
}

// That results do not depend on --jobs is tested end to end in bench_determinism_test.cpp. Here:
// a trial that throws stops the run and its message reaches the caller, whatever the job count.
TEST(Bench, AWorkersExceptionReachesTheCallerWithItsMessage) {
  for (const int jobs : {1, 2}) {
    BenchOptions options;
    options.trials = 6;
    options.jobs = jobs;
    std::atomic<int> started{0};
    options.planner = [&](const Scene& scene, const PlannerOptions& planner_options) {
      if (started.fetch_add(1) == 2) throw std::runtime_error("trial three broke");
      return plan_manipulation(scene, planner_options);
    };
    options.max_iterations = 50;
    try {
      run_bench(testing::short_problem(), options);
      ADD_FAILURE() << "run_bench returned although a trial threw (jobs " << jobs << ")";
    } catch (const std::runtime_error& error) {
      EXPECT_STREQ(error.what(), "trial three broke");
    }
    EXPECT_LE(started.load(), 6);
  }
}

// The mean's standard error is the trials' sample standard deviation over the root of their
// count, and the text says it; with one trial there is none.
TEST(Bench, ReportsTheMeansStandardError) {
  std::vector<TrialResult> trials(4);
  for (std::size_t i = 0; i < trials.size(); ++i) {
    trials[i].stats.cpu_time_s = 1.0 + static_cast<double>(i);
  }
  const BenchSummary summary = summarize(trials);
  EXPECT_DOUBLE_EQ(summary.mean_cpu_s, 2.5);
  EXPECT_NEAR(summary.mean_cpu_standard_error_s, std::sqrt(5.0 / 3.0) / 2.0, 1e-12);
  const std::string table = format_bench_table(testing::short_problem(), "short", summary);
  EXPECT_NE(table.find("standard error 0.6455s"), std::string::npos) << table;
  EXPECT_DOUBLE_EQ(summarize({trials.front()}).mean_cpu_standard_error_s, 0.0);
}

// Walled in tightly at the start, every extension fails and the failure rate keeps asking for
// more candidates: without the cap they would grow for as long as the budget lasts.
TEST(CandidateCap, StopsTheGrowthAndIsReported) {
  Scene scene;
  scene.start = {10.0, 10.0, 0.0};
  scene.goal = {50.0, 50.0, 0.0};
  scene.obstacles = {{{10.0, 14.8}, {12.0, 1.0, 10.0}, 0.0},
                     {{10.0, 5.2}, {12.0, 1.0, 10.0}, 0.0},
                     {{14.8, 10.0}, {1.0, 12.0, 10.0}, 0.0},
                     {{5.2, 10.0}, {1.0, 12.0, 10.0}, 0.0}};
  scene.planner.max_candidates_per_face = 16;
  PlannerOptions options;
  options.max_iterations = 400;
  const Plan capped = plan_manipulation(scene, options);
  EXPECT_FALSE(capped.reached);
  EXPECT_TRUE(capped.stats.candidate_cap_reached);
  EXPECT_DOUBLE_EQ(capped.stats.candidates_per_face, 16.0);
  scene.planner.max_candidates_per_face = 2500;
  const Plan free = plan_manipulation(scene, options);
  EXPECT_FALSE(free.stats.candidate_cap_reached);
  EXPECT_GT(free.stats.candidates_per_face, 16.0);
}

TEST(StartIsGoal, IsAPlanWithoutMovesAtOnce) {
  Scene scene;
  scene.start = {30.0, 40.0, 1.0};
  scene.goal = scene.start;
  for (const char* profile : {"fast", "paper"}) {
    PlannerOptions options;
    options.profile = profile;
    const Plan plan = plan_manipulation(scene, options);
    ASSERT_TRUE(plan.reached) << profile;
    ASSERT_EQ(plan.path.size(), 1u) << profile;
    EXPECT_EQ(plan.path[0].action, WaypointAction::kStart);
    EXPECT_EQ(plan.stats.iterations, 0);
    EXPECT_TRUE(check_plan(plan).valid) << check_plan(plan).reason;
  }
}

}  // namespace
}  // namespace graspless::planner
