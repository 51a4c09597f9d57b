// Checks repeated over seeds, profiles and scenes: what the planner returns is valid, simplified
// paths are never worse, and the short problem is solved nearly always. A separate binary with the
// label `sweep`, which the sanitizer run leaves out: the other planner tests take the same code
// paths once each.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "graspless/model/plan.hpp"
#include "graspless/model/scene.hpp"
#include "graspless/planner/bench.hpp"
#include "graspless/planner/gmrrt.hpp"
#include "graspless/planner/path_simplifier.hpp"
#include "graspless/planner/plan_checker.hpp"
#include "test_scenes.hpp"

namespace graspless::planner {
namespace {

using testing::without_cpu_time;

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

// A statistic over seeds, not one lucky seed: the short problem is solved nearly always.
TEST(Bench, ShortProblemSuccessRateOverSeeds) {
  BenchOptions options;
  options.trials = 20;
  options.jobs = 2;
  options.max_iterations = 20000;
  options.seed = 2026;
  const auto started = std::chrono::steady_clock::now();
  const BenchSummary summary = summarize(run_bench(testing::short_problem(), options));
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  EXPECT_GE(summary.reached, 19);
  EXPECT_EQ(summary.invalid_plans, 0);
  EXPECT_GE(summary.mean_candidates_per_face, 4.0);
  EXPECT_LE(summary.median_cpu_s, summary.p90_cpu_s);
  EXPECT_LE(summary.p90_cpu_s, summary.max_cpu_s);
  // Each step check solves LPs and takes time. The step checks are timed on the steady clock,
  // which runs on while a thread waits for a core, so on a loaded machine they may take longer
  // than the search's CPU time; but the reached trials' checks all lie within the bench's wall
  // time on its `jobs` threads.
  EXPECT_GT(summary.lp_solves_per_check, 1.0);
  EXPECT_GT(summary.step_check_us, 0.0);
  const double check_seconds =
      summary.step_check_us * 1e-6 * summary.mean_step_checks * summary.reached;
  EXPECT_LT(check_seconds, options.jobs * elapsed);
}

TEST(PathSimplifier, PlannedPathsStayValidNoLongerAndNoMoreRegrasps) {
  for (const char* profile : {"paper", "fast"}) {
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      PlannerOptions options;
      options.seed = seed;
      options.profile = profile;
      const Plan plan = plan_manipulation(testing::short_problem(), options);
      ASSERT_TRUE(plan.reached) << profile << " seed " << seed;
      const std::string where = std::string(profile) + " seed " + std::to_string(seed);
      const PlanCheck check = check_plan(plan);
      EXPECT_TRUE(check.valid) << where << " waypoint " << check.waypoint << ": " << check.reason;
      const PlanStats& s = plan.stats;
      EXPECT_LE(s.path_length, s.search_path_length + 1e-9) << where;
      EXPECT_LE(s.path_regrasps, s.regrasps) << where;
      const PathMeasure measured = measure_path(plan.path, plan.scene.planner.weights);
      EXPECT_NEAR(measured.length, s.path_length, 1e-9) << where;
      EXPECT_NEAR(measured.rotation, s.rotation, 1e-9) << where;
      EXPECT_EQ(measured.regrasps, s.path_regrasps) << where;
      EXPECT_GE(s.simplify_cpu_s, 0.0);
      const double straight =
          pose_distance(plan.scene.planner.weights, plan.scene.start, plan.scene.goal);
      EXPECT_GE(s.path_length, straight - 1e-9) << where;
    }
  }
}

}  // namespace
}  // namespace graspless::planner
