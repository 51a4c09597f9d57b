// Numerical blow-ups in the replay: a non-finite state, a runaway object, an object
// leaving the field and a finger pushing through the object each stop the replay early with the
// reason and its time, and the validator reports that as a failed check at that time: never a
// crash and never a hang.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <limits>

#include "graspless/sim/replay.hpp"
#include "graspless/validate/validate.hpp"
#include "test_plans.hpp"

namespace graspless::sim {
namespace {

const std::vector<FingerLocation> kLowPair = {{1, -1.5, -3.0}, {1, 1.5, -3.0}};

// Replays `plan` and checks what every blow-up must give; returns the trace.
motion::Trace expect_blow_up(const Plan& plan, const ReplayOptions& options,
                             const std::string& reason_start) {
  const auto start = std::chrono::steady_clock::now();
  const motion::Trace trace = replay_plan(plan, options);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(wall, 60.0) << "the replay should stop at the blow-up, not run on";
  EXPECT_FALSE(trace.completed);
  EXPECT_EQ(trace.stop_reason, "blow_up");
  if (!trace.blow_up) {
    ADD_FAILURE() << "no blow-up recorded";
    return trace;
  }
  EXPECT_EQ(trace.blow_up->reason.rfind(reason_start, 0), 0u) << trace.blow_up->reason;
  EXPECT_GT(trace.blow_up->time, 0.0);
  EXPECT_LT(trace.blow_up->time, trace.segments.back().end_time);
  EXPECT_GE(trace.blow_up->segment, 0);
  EXPECT_LT(trace.blow_up->segment, static_cast<int>(trace.segments.size()));
  EXPECT_LE(trace.stats.sim_time_s, trace.blow_up->time + 1e-9);
  // Every recorded sample precedes the blow-up, and none holds a non-finite pose.
  for (const motion::TraceSample& sample : trace.samples) {
    EXPECT_LE(sample.time, trace.blow_up->time);
    EXPECT_TRUE(std::isfinite(sample.simulated.x) && std::isfinite(sample.simulated.y) &&
                std::isfinite(sample.simulated.yaw));
  }

  const validate::Validation validation = validate::validate_trace(plan, trace);
  EXPECT_FALSE(validation.passed);
  bool reported = false;
  for (const validate::Check& check : validation.checks) {
    if (check.name != "blow_up") continue;
    reported = true;
    EXPECT_FALSE(check.passed);
    EXPECT_DOUBLE_EQ(check.time, trace.blow_up->time);
    EXPECT_EQ(check.segment, trace.blow_up->segment);
  }
  EXPECT_TRUE(reported) << "no blow_up check in the validation";
  return trace;
}

// A force-controlled finger pressing 50 N on a one-gram box with nothing to hold it back.
TEST(BlowUp, RunawayObjectStopsTheReplay) {
  Scene scene = test::reference_box_scene();
  scene.object.mass = 1e-3;
  Plan plan = test::straight_plan(scene, {30.0, 30.0, 0.0}, {1.0, 0.0, 0.0}, {{1, 0.0, -3.0}},
                                  std::vector<ControlMode>{ControlMode::kForce}, 50.0);
  for (Waypoint& waypoint : plan.path) waypoint.fingers[0].control.normal_force = 50.0;
  expect_blow_up(plan, {}, "runaway object");
}

// A push into a wall with the jam limit lifted: the kinematic fingers keep going and end up
// inside the object, which the replay must notice rather than simulate on.
TEST(BlowUp, FingerPushingThroughTheObjectStopsTheReplay) {
  Scene scene = test::reference_box_scene();
  // A pocket: the wall ahead and one on each side, so that the squeezed box cannot shoot out
  // sideways first (how it would escape depends on the smallest details of its contacts).
  scene.obstacles.push_back({{36.0, 30.0}, {2.0, 20.0, 10.0}, 0.0});
  scene.obstacles.push_back({{33.0, 33.1}, {4.0, 1.0, 10.0}, 0.0});
  scene.obstacles.push_back({{33.0, 26.9}, {4.0, 1.0, 10.0}, 0.0});
  const Plan plan = test::straight_plan(scene, {30.0, 30.0, 0.0}, {5.0, 0.0, 0.0}, kLowPair);
  ReplayOptions options;
  // Lifted too: otherwise the squeezed object shoots off first and stops the replay as a runaway.
  options.limits.max_finger_force_factor = std::numeric_limits<double>::infinity();
  options.limits.max_object_speed = std::numeric_limits<double>::infinity();
  options.limits.max_object_angular_speed = std::numeric_limits<double>::infinity();
  expect_blow_up(plan, options, "finger ");
}

// A controller gain that is not a number makes the force-controlled finger's state NaN at once.
TEST(BlowUp, NonFiniteStateStopsTheReplay) {
  const Scene scene = test::reference_box_scene();
  const Plan plan = test::straight_plan(
      scene, {30.0, 30.0, 0.0}, {1.0, 0.0, 0.0}, {{0, 0.0, -2.0}, {1, 0.0, -2.0}},
      std::vector<ControlMode>{ControlMode::kForce, ControlMode::kPosition});
  ReplayOptions options;
  options.gains.tangential_bandwidth = std::numeric_limits<double>::quiet_NaN();
  expect_blow_up(plan, options, "non-finite");
}

TEST(BlowUp, ObjectLeavingTheFieldStopsTheReplay) {
  Scene scene = test::reference_box_scene();
  scene.field = {34.0, 40.0};
  const Plan plan = test::straight_plan(scene, {30.0, 20.0, 0.0}, {6.0, 0.0, 0.0}, kLowPair);
  ReplayOptions options;
  options.limits.field_margin = 0.1;
  expect_blow_up(plan, options, "object left the field");
}

}  // namespace
}  // namespace graspless::sim
