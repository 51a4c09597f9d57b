#include "graspless/physics_check/physics_check.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace graspless::physics_check {
namespace {

Scene scene_file(const std::string& relative) {
  return load_scene(std::string(GRASPLESS_SOURCE_DIR) + "/" + relative);
}

planner::PlannerOptions fast_seed(std::uint64_t seed) {
  planner::PlannerOptions options;
  options.seed = seed;
  options.profile = "fast";
  return options;
}

// What a returned plan must satisfy, whatever it took.
void expect_consistent(const PhysicsChecked& checked, int max_replays) {
  const Plan& plan = checked.plan;
  ASSERT_TRUE(plan.physics_check.has_value());
  const PhysicsCheckRecord& record = *plan.physics_check;
  ASSERT_TRUE(checked.trace && checked.validation);
  EXPECT_EQ(record.trace_digest, motion::trace_digest(*checked.trace));
  EXPECT_EQ(checked.trace->plan_digest, plan_digest(plan));
  EXPECT_EQ(record.passed, checked.validation->passed);
  if (plan.reached) {
    EXPECT_TRUE(record.passed);
    EXPECT_EQ(record.failures.size() + 1, static_cast<std::size_t>(record.replays));
  } else {
    EXPECT_EQ(plan.reason, "physics_check_budget");
    EXPECT_FALSE(record.passed);
    EXPECT_EQ(record.failures.size(), static_cast<std::size_t>(record.replays));
    EXPECT_EQ(record.replays, max_replays);
  }
}

TEST(PhysicsCheck, APassingPlanRecordsItsReplayOutsideItsDigest) {
  const Scene scene = scene_file("assets/scenes/plan_a.json");
  const PhysicsChecked checked = plan_with_physics_check(scene, fast_seed(1));
  ASSERT_TRUE(checked.plan.reached) << checked.plan.reason;
  expect_consistent(checked, PhysicsCheckOptions{}.max_replays);
  Plan without_record = checked.plan;
  without_record.physics_check.reset();
  EXPECT_EQ(plan_digest(checked.plan), plan_digest(without_record));
  const Plan reread = parse_plan(plan_to_json(checked.plan), "test");
  EXPECT_EQ(reread.physics_check, checked.plan.physics_check);
  EXPECT_EQ(reread.recorded_digest, plan_digest(checked.plan));
}

TEST(PhysicsCheck, SeededRunsGiveTheSamePlanAndReplays) {
  const Scene scene = scene_file("assets/regression/holdout/triangle_prism.json");
  PhysicsChecked runs[2];
  for (PhysicsChecked& run : runs) run = plan_with_physics_check(scene, fast_seed(102));
  EXPECT_EQ(plan_digest(runs[0].plan), plan_digest(runs[1].plan));
  ASSERT_TRUE(runs[0].plan.physics_check && runs[1].plan.physics_check);
  EXPECT_EQ(runs[0].plan.physics_check->trace_digest, runs[1].plan.physics_check->trace_digest);
  EXPECT_EQ(runs[0].plan.physics_check->failures, runs[1].plan.physics_check->failures);
  EXPECT_EQ(runs[0].plan.physics_check->repair_iterations,
            runs[1].plan.physics_check->repair_iterations);
}

// A pentagon pushed along a wall under the paper's step check alone (z >= z_min, every rule
// beyond it off): some of its first plans fail their replay, so the repair and the budget are
// exercised for real. (With the default rules, and even with only min_z and the determinate
// support off, its first replays pass on these seeds.)
TEST(PhysicsCheck, FailedReplaysAreRepairedOrEndInTheBudgetReason) {
  Scene scene = scene_file("assets/regression/holdout/pentagon_wall.json");
  scene.planner.rules = StepRules{.pinch_ceilings = false,
                                  .horizontal_finger_friction = false,
                                  .pushers_carry_the_drag = false,
                                  .determinate_forces = false,
                                  .determinate_support = false,
                                  .direction_tolerance_deg = 0.0,
                                  .min_z = 0.0};
  constexpr int kMaxReplays = 4;
  PhysicsCheckOptions options;
  options.max_replays = kMaxReplays;
  int repaired = 0;
  std::optional<std::uint64_t> failing_seed;
  for (std::uint64_t seed = 101; seed <= 104; ++seed) {
    const PhysicsChecked checked = plan_with_physics_check(scene, fast_seed(seed), options);
    SCOPED_TRACE("seed " + std::to_string(seed));
    expect_consistent(checked, kMaxReplays);
    const PhysicsCheckRecord& record = *checked.plan.physics_check;
    if (!record.failures.empty() && !failing_seed) failing_seed = seed;
    if (checked.plan.reached && record.replays > 1) ++repaired;
  }
  ASSERT_TRUE(failing_seed) << "no first replay failed: the test no longer exercises repairs";
  EXPECT_GE(repaired, 1);

  options.max_replays = 1;
  const PhysicsChecked budget = plan_with_physics_check(scene, fast_seed(*failing_seed), options);
  expect_consistent(budget, 1);
  EXPECT_FALSE(budget.plan.reached);
  EXPECT_FALSE(budget.plan.path.empty());  // the plan that failed, kept for inspection
}

}  // namespace
}  // namespace graspless::physics_check
