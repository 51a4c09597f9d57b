// Deliberately wrong plans, replayed in Bullet: the validator must fail them (nightly).
#include <gtest/gtest.h>

#include <cstdio>

#include "graspless/sim/replay.hpp"
#include "graspless/validate/validate.hpp"
#include "test_plans.hpp"

namespace graspless::validate {
namespace {

using Modes = std::vector<ControlMode>;

Validation replay_and_validate(const Plan& plan, const char* label) {
  const motion::Trace trace = sim::replay_plan(plan);
  const Validation v = validate_trace(plan, trace);
  std::printf("%s: %s\n%s", label, v.passed ? "passed" : "failed", describe_failures(v).c_str());
  return v;
}

bool failed(const Validation& v, const std::string& name) {
  for (const Check& c : v.failed_checks()) {
    if (c.name == name) return true;
  }
  return false;
}

// One central pusher cannot resist a moment (z = 0): asked to turn the box slightly over a long
// push, the box turns away from the plan.
TEST(WrongPlan, SingleCentralPusherLosesTheHeading) {
  Scene scene = test::reference_box_scene();
  scene.fingers.count = 1;
  const Plan plan = test::straight_plan(scene, {30.0, 30.0, 0.0}, {20.0, 0.0, 0.1},
                                        {{1, 0.0, -3.0}}, Modes{ControlMode::kPosition});
  // Zero (straight) or infeasible (turning): never the z_min the planner needs.
  EXPECT_LE(*plan.path[1].z, 0.0);
  const Validation v = replay_and_validate(plan, "single central pusher");
  EXPECT_FALSE(v.passed);
  EXPECT_TRUE(failed(v, "max_heading_error_deg"));
}

// Pushing at v = +3 (height 8) tips the box: the reference table calls the step infeasible.
TEST(WrongPlan, HighPushersTipTheBox) {
  const Plan plan = test::straight_plan(test::reference_box_scene(), {30.0, 30.0, 0.0},
                                        {5.0, 0.0, 0.0}, {{1, -1.5, 3.0}, {1, 1.5, 3.0}},
                                        Modes{ControlMode::kPosition, ControlMode::kPosition});
  EXPECT_EQ(plan.path[1].z, kInfeasibleZ);
  const Validation v = replay_and_validate(plan, "high pushers");
  EXPECT_FALSE(v.passed);
  EXPECT_TRUE(failed(v, "max_tilt_deg"));
}

// The same replay with the planner's pusher pair passes: the failures above are the plans' fault.
TEST(WrongPlan, LowPushersOnTheSamePathPass) {
  const Plan plan = test::straight_plan(test::reference_box_scene(), {30.0, 30.0, 0.0},
                                        {5.0, 0.0, 0.0}, {{1, -1.5, -3.0}, {1, 1.5, -3.0}});
  const Validation v = replay_and_validate(plan, "low pushers");
  EXPECT_TRUE(v.passed);
}

}  // namespace
}  // namespace graspless::validate
