#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "graspless/model/plan.hpp"
#include "graspless/planner/bench.hpp"
#include "graspless/planner/gmrrt.hpp"
#include "graspless/planner/move_checker.hpp"
#include "graspless/planner/plan_checker.hpp"
#include "graspless/planner/random.hpp"
#include "test_scenes.hpp"

namespace graspless {
namespace {

// The fields of a plan file that measure the machine rather than the plan.
std::string without_cpu_time(const Plan& plan) {
  nlohmann::json document = plan_to_json(plan);
  document["stats"].erase("cpu_time_s");
  document["stats"].erase("simplify_cpu_s");
  return document.dump(1);
}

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
}

TEST(MoveChecker, ReportsHowFarAMoveGotAndWhy) {
  Scene scene;
  scene.obstacles.push_back({{40, 20}, {4, 20, 10}, 0.0});
  const Body body(scene.object);
  const CollisionChecker collision(scene, body);
  StabilityEvaluator stability(scene, body);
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

TEST(Planner, ReturnedPlansPassTheChecker) {
  const Scene scene = testing::short_problem();
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    PlannerOptions options;
    options.seed = seed;
    const Plan plan = plan_manipulation(scene, options);
    ASSERT_TRUE(plan.reached) << seed;
    const PlanCheck check = check_plan(plan);
    EXPECT_TRUE(check.valid) << "seed " << seed << " waypoint " << check.waypoint << ": "
                             << check.reason;
    EXPECT_EQ(plan.path.front().action, WaypointAction::kStart);
    EXPECT_EQ(plan.path.back().pose, scene.goal);
    EXPECT_GT(plan.stats.step_checks, 0);
    EXPECT_GT(plan.stats.lp_solves, 0);
    EXPECT_GE(plan.stats.samples, plan.stats.iterations);
    // Every step check is counted under one outcome; every move records its force margin.
    EXPECT_EQ(plan.stats.step_outcomes.total(), plan.stats.step_checks);
    EXPECT_GT(plan.stats.step_outcomes[StepOutcome::kAccepted], 0);
    for (const Waypoint& waypoint : plan.path) {
      if (waypoint.action != WaypointAction::kMove) continue;
      ASSERT_TRUE(waypoint.force_margin.has_value());
      EXPECT_GE(*waypoint.force_margin, scene.planner.z_min);
    }
  }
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

TEST(FastProfile, PlansAreValidDeterministicAndNeedFewIterations) {
  for (const char* name : {"plan_a.json", "plan_b.json"}) {
    Scene scene = load_scene(std::string(GRASPLESS_SOURCE_DIR) + "/assets/scenes/" + name);
    scene.planner.profile = "fast";
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      PlannerOptions options;
      options.seed = seed;
      const Plan plan = plan_manipulation(scene, options);
      ASSERT_TRUE(plan.reached) << name << " seed " << seed;
      EXPECT_EQ(plan.profile, "fast");
      const PlanCheck check = check_plan(plan);
      EXPECT_TRUE(check.valid) << name << " seed " << seed << ": " << check.reason;
      EXPECT_LT(plan.stats.iterations, 2000) << name;
      EXPECT_EQ(without_cpu_time(plan), without_cpu_time(plan_manipulation(scene, options)));
    }
  }
}

TEST(FastProfile, IsTheDefault) { EXPECT_EQ(Scene{}.planner.profile, "fast"); }

TEST(Planner, UnknownProfileIsBadInput) {
  PlannerOptions options;
  options.profile = "nonsense";
  EXPECT_THROW(plan_manipulation(testing::short_problem(), options), InputError);
}

TEST(Bench, ResultsDoNotDependOnJobs) {
  BenchOptions options;
  options.trials = 6;
  options.seed = 3;
  options.jobs = 1;
  const auto serial = run_bench(testing::short_problem(), options);
  options.jobs = 2;
  const auto parallel = run_bench(testing::short_problem(), options);
  ASSERT_EQ(serial.size(), 6u);
  ASSERT_EQ(parallel.size(), 6u);
  for (std::size_t i = 0; i < serial.size(); ++i) {
    EXPECT_EQ(serial[i].seed, parallel[i].seed);
    EXPECT_EQ(serial[i].reached, parallel[i].reached);
    EXPECT_EQ(serial[i].stats.iterations, parallel[i].stats.iterations);
    EXPECT_EQ(serial[i].stats.samples, parallel[i].stats.samples);
    EXPECT_EQ(serial[i].stats.tree_nodes, parallel[i].stats.tree_nodes);
    EXPECT_EQ(serial[i].stats.step_checks, parallel[i].stats.step_checks);
    EXPECT_EQ(serial[i].stats.lp_solves, parallel[i].stats.lp_solves);
    EXPECT_EQ(serial[i].path_waypoints, parallel[i].path_waypoints);
    EXPECT_EQ(serial[i].stats.path_length, parallel[i].stats.path_length);
    EXPECT_EQ(serial[i].stats.path_regrasps, parallel[i].stats.path_regrasps);
  }
}

// A statistic over seeds, not one lucky seed: the short problem is solved nearly always.
TEST(Bench, ShortProblemSuccessRateOverSeeds) {
  BenchOptions options;
  options.trials = 20;
  options.jobs = 2;
  options.max_iterations = 20000;
  options.seed = 2026;
  const BenchSummary summary = summarize(run_bench(testing::short_problem(), options));
  EXPECT_GE(summary.reached, 19);
  EXPECT_EQ(summary.invalid_plans, 0);
  EXPECT_GE(summary.mean_candidates_per_face, 4.0);
  EXPECT_LE(summary.median_cpu_s, summary.p90_cpu_s);
  EXPECT_LE(summary.p90_cpu_s, summary.max_cpu_s);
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
}  // namespace graspless
