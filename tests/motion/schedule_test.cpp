#include "graspless/motion/schedule.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "graspless/model/body.hpp"
#include "test_plans.hpp"

namespace graspless::motion {
namespace {

using test::reference_box_scene;
using test::straight_plan;

const std::vector<FingerLocation> kLowPair = {{1, -1.5, -3.0}, {1, 1.5, -3.0}};

TEST(MotionProfile, CruisesAtSpeedWithSmoothEnds) {
  const MotionProfile profile(5.0, 1.0, 1.0);
  EXPECT_DOUBLE_EQ(profile.duration(), 6.0);
  EXPECT_DOUBLE_EQ(profile.peak_speed(), 1.0);
  EXPECT_DOUBLE_EQ(profile.distance_at(0.0), 0.0);
  EXPECT_DOUBLE_EQ(profile.distance_at(6.0), 5.0);
  EXPECT_NEAR(profile.distance_at(3.0), 2.5, 1e-12);
  // Speed starts and ends at zero and never exceeds the cruise speed.
  const double h = 1e-4;
  EXPECT_NEAR(profile.distance_at(h) / h, 0.0, 1e-3);
  EXPECT_NEAR((5.0 - profile.distance_at(6.0 - h)) / h, 0.0, 1e-3);
  double previous = 0.0;
  for (double t = h; t <= 6.0; t += h) {
    const double d = profile.distance_at(t);
    EXPECT_GE(d, previous);
    EXPECT_LE((d - previous) / h, 1.0 + 1e-9);
    previous = d;
  }
}

TEST(MotionProfile, ShortPathKeepsThePeakAcceleration) {
  const MotionProfile profile(0.25, 1.0, 1.0);
  // Peak acceleration of the full profile is 1.5 speed / ramp; the short one must not exceed it.
  EXPECT_NEAR(profile.peak_speed() / (profile.duration() / 2), 1.0, 1e-12);
  EXPECT_LT(profile.peak_speed(), 1.0);
  EXPECT_DOUBLE_EQ(profile.distance_at(profile.duration()), 0.25);
  EXPECT_NEAR(profile.distance_at(profile.duration() / 2), 0.125, 1e-12);
}

TEST(MotionProfile, EmptyPathTakesNoTime) {
  const MotionProfile profile(0.0, 1.0, 1.0);
  EXPECT_EQ(profile.duration(), 0.0);
  EXPECT_EQ(profile.distance_at(1.0), 0.0);
}

TEST(Schedule, OneMoveIsSettleMoveHold) {
  const Plan plan = straight_plan(reference_box_scene(), {20, 20, 0}, {3, 0, 0}, kLowPair);
  const Schedule schedule(plan, {});
  ASSERT_EQ(schedule.segments().size(), 3u);
  EXPECT_EQ(schedule.segments()[0].kind, SegmentKind::kSettle);
  EXPECT_EQ(schedule.segments()[1].kind, SegmentKind::kMove);
  EXPECT_EQ(schedule.segments()[2].kind, SegmentKind::kHold);
  const Segment& move = schedule.segments()[1];
  EXPECT_EQ(move.first_waypoint, 1);
  EXPECT_EQ(move.last_waypoint, static_cast<int>(plan.path.size()) - 1);
  // 3 d-units at 1 d/s plus one ramp time. The paper's mass 1 and z_min 0.5 need a ramp of
  // 1.5 * 1 * 1 / 0.5 = 3 s for the peak inertial force to stay within z_min.
  EXPECT_NEAR(schedule.ramp_time(), 3.0, 1e-12);
  EXPECT_NEAR(move.duration(), 6.0, 1e-9);
  EXPECT_DOUBLE_EQ(schedule.segments()[0].end_time, move.start_time);

  const Pose at_start = schedule.planned_pose(0.0);
  EXPECT_DOUBLE_EQ(at_start.x, 20.0);
  const Pose halfway = schedule.planned_pose((move.start_time + move.end_time) / 2);
  EXPECT_NEAR(halfway.x, 21.5, 1e-9);
  EXPECT_NEAR(halfway.y, 20.0, 1e-12);
  const Pose at_end = schedule.planned_pose(schedule.duration());
  EXPECT_NEAR(at_end.x, 23.0, 1e-9);
}

TEST(Schedule, FingersApproachThenEngage) {
  const Plan plan = straight_plan(reference_box_scene(), {20, 20, 0}, {1, 0, 0}, kLowPair);
  const ScheduleOptions options;
  const Schedule schedule(plan, options);
  const FingerTarget first = schedule.finger_target(0, 0.0);
  EXPECT_EQ(first.phase, FingerPhase::kApproach);
  // Face 1 is -x: the sphere centre starts radius + approach gap off the face at x = 17.5.
  EXPECT_NEAR(first.center.x(), 17.5 - 1.0 - options.approach_gap, 1e-12);
  EXPECT_NEAR(first.center.z(), 2.0, 1e-12);
  const FingerTarget engaged = schedule.finger_target(0, schedule.segments()[0].end_time - 1e-6);
  EXPECT_EQ(engaged.phase, FingerPhase::kEngaged);
  EXPECT_NEAR(engaged.center.x(), 16.5, 1e-9);
  EXPECT_NEAR(engaged.center.y(), 20.0 - 1.5 * -1.0, 1e-12);  // t1 = z x n = (0, -1, 0)
}

TEST(Schedule, MoveFollowsTheHeadingAndTheFaceTurnsWithIt) {
  const Plan plan = straight_plan(reference_box_scene(), {20, 20, 0}, {0, 0, 0.5}, kLowPair);
  const Schedule schedule(plan, {});
  const Body body(plan.scene.object);
  const double end = schedule.segments()[1].end_time;
  EXPECT_NEAR(schedule.planned_pose(end).theta, 0.5, 1e-9);
  const FingerTarget target = schedule.finger_target(1, end);
  const Eigen::Vector3d expected =
      to_world({20, 20, 0.5}, body.sphere_center(kLowPair[1], plan.scene.fingers.radius));
  EXPECT_NEAR((target.center - expected).norm(), 0.0, 1e-9);
}

TEST(Schedule, RegraspLiftsTravelsAndApproaches) {
  Plan plan = straight_plan(reference_box_scene(), {20, 20, 0}, {1, 0, 0}, kLowPair);
  test::append_regrasp_and_move(plan, {{3, -1.5, -3.0}, {3, 1.5, -3.0}}, {0, 1, 0});
  const Schedule schedule(plan, {});
  ASSERT_EQ(schedule.segments().size(), 5u);
  const Segment& regrasp = schedule.segments()[2];
  EXPECT_EQ(regrasp.kind, SegmentKind::kRegrasp);
  EXPECT_EQ(schedule.segments()[3].kind, SegmentKind::kMove);
  std::vector<FingerPhase> phases;
  for (double t = regrasp.start_time + 1e-6; t < regrasp.end_time; t += 0.01) {
    const FingerPhase phase = schedule.finger_target(0, t).phase;
    if (phases.empty() || phases.back() != phase) phases.push_back(phase);
  }
  const std::vector<FingerPhase> expected = {FingerPhase::kLift, FingerPhase::kTravel,
                                             FingerPhase::kApproach, FingerPhase::kEngaged};
  EXPECT_EQ(phases, expected);
  // The object rests during the regrasp.
  const Pose before = schedule.planned_pose(regrasp.start_time + 1e-6);
  const Pose after = schedule.planned_pose(regrasp.end_time - 1e-6);
  EXPECT_EQ(before, after);
}

TEST(Schedule, UnchangedFingerKeepsItsSlotAndStays) {
  const Scene scene = reference_box_scene();
  Plan plan = straight_plan(scene, {20, 20, 0}, {1, 0, 0}, kLowPair);
  // The new list names the unchanged finger second: it must still stay in slot 1.
  test::append_regrasp_and_move(plan, {{1, 0.0, -3.0}, {1, 1.5, -3.0}}, {1, 0, 0});
  const Schedule schedule(plan, {});
  const Segment& regrasp = schedule.segments()[2];
  for (double t = regrasp.start_time + 1e-6; t < regrasp.end_time; t += 0.01) {
    EXPECT_EQ(schedule.finger_target(1, t).phase, FingerPhase::kEngaged);
  }
  const auto moved = schedule.move_finger(3, 0);
  ASSERT_TRUE(moved);
  EXPECT_EQ(moved->location, (FingerLocation{1, 0.0, -3.0}));
}

TEST(Schedule, ForceCommandRampsAndUnloadsBeforeARegrasp) {
  const Scene scene = reference_box_scene();
  Plan plan = straight_plan(scene, {20, 20, 0}, {0, 1, 0}, {{0, 0, -2}, {1, 0, -2}});
  ASSERT_EQ(plan.path[1].fingers[0].control.mode, ControlMode::kForce);
  const double command = plan.path[1].fingers[0].control.normal_force;
  test::append_regrasp_and_move(plan, kLowPair, {1, 0, 0});
  const Schedule schedule(plan, {});
  const Segment& settle = schedule.segments()[0];
  EXPECT_NEAR(schedule.finger_target(0, settle.end_time - 1e-6).normal_force, command, 1e-9);
  // Halfway through the press the command is halfway up (smoothstep of one half).
  const ScheduleOptions& o = schedule.options();
  const double creep = schedule.guard_distance() / o.guard_speed;
  const double press_middle = o.approach_time + creep + o.press_time / 2;
  EXPECT_NEAR(schedule.finger_target(0, press_middle).normal_force, command / 2, 1e-6);
  const Segment& regrasp = schedule.segments()[2];
  EXPECT_NEAR(schedule.finger_target(0, regrasp.start_time + o.unload_time).normal_force, 0.0,
              1e-9);
  // Never a jump along the move.
  double previous = schedule.finger_target(0, settle.end_time).normal_force;
  for (double t = settle.end_time; t < schedule.segments()[1].end_time; t += 0.01) {
    const double now = schedule.finger_target(0, t).normal_force;
    EXPECT_LT(std::abs(now - previous), 0.5);
    previous = now;
  }
}

// The approach comes down smoothly to the guard distance, then creeps onto the face at the guard
// speed; without a guard distance it comes down in one go, as before guarded approaches.
TEST(Schedule, ApproachEndsInASlowCreep) {
  const Scene scene = reference_box_scene();
  const Plan plan = straight_plan(scene, {20, 20, 0}, {1, 0, 0}, kLowPair);
  const Schedule schedule(plan, {});
  const ScheduleOptions& o = schedule.options();
  ASSERT_GT(schedule.guard_distance(), 0.0);
  const double creep_start = o.approach_time;
  const double creep = schedule.guard_distance() / o.guard_speed;
  EXPECT_NEAR(schedule.finger_target(0, creep_start).gap, schedule.guard_distance(), 1e-9);
  for (double f : {0.25, 0.5, 0.75}) {
    const FingerTarget target = schedule.finger_target(0, creep_start + f * creep);
    EXPECT_EQ(target.phase, FingerPhase::kApproach);
    EXPECT_NEAR(target.gap, (1 - f) * schedule.guard_distance(), 1e-9);
    EXPECT_NEAR(target.velocity.norm(), o.guard_speed, 1e-6);
  }
  EXPECT_EQ(schedule.finger_target(0, creep_start + creep + 1e-6).phase, FingerPhase::kEngaged);

  ScheduleOptions plain;
  plain.guard_distance = 0.0;
  const Schedule open_loop(plan, plain);
  EXPECT_NEAR(open_loop.segments()[0].duration() + creep, schedule.segments()[0].duration(), 1e-9);
  EXPECT_EQ(open_loop.finger_target(0, o.approach_time + 1e-6).phase, FingerPhase::kEngaged);
}

// A change of modes between moves (the planner may swap which finger of a pinch is force
// controlled) happens at rest, in place: force fingers unload, the modes switch, they press again.
TEST(Schedule, ModeChangeBetweenMovesSwitchesInPlace) {
  const Scene scene = reference_box_scene();
  Plan plan = straight_plan(scene, {20, 20, 0}, {0, 1, 0}, {{0, 0, -2}, {1, 0, -2}});
  Plan second =
      straight_plan(scene, plan.path.back().pose, {0, 1, 0}, {{0, 0, -2}, {1, 0, -2}},
                    std::vector<ControlMode>{ControlMode::kPosition, ControlMode::kForce});
  for (std::size_t i = 1; i < second.path.size(); ++i) plan.path.push_back(second.path[i]);
  const Schedule schedule(plan, {});
  ASSERT_EQ(schedule.segments().size(), 5u);
  EXPECT_EQ(schedule.segments()[2].kind, SegmentKind::kRegrasp);
  EXPECT_EQ(schedule.segments()[2].first_waypoint, schedule.segments()[1].last_waypoint);
  const Segment& handover = schedule.segments()[2];
  const ScheduleOptions& o = schedule.options();
  EXPECT_NEAR(handover.duration(), o.unload_time + o.press_time + o.hold_time, 1e-9);
  for (double t = handover.start_time + 1e-6; t < handover.end_time; t += 0.01) {
    for (int slot = 0; slot < 2; ++slot) {
      EXPECT_EQ(schedule.finger_target(slot, t).phase, FingerPhase::kEngaged);
    }
  }
  const FingerTarget before = schedule.finger_target(0, handover.start_time + 1e-6);
  const FingerTarget after = schedule.finger_target(0, handover.end_time - 1e-6);
  EXPECT_EQ(before.finger->control.mode, ControlMode::kForce);
  EXPECT_EQ(after.finger->control.mode, ControlMode::kPosition);
  EXPECT_EQ(schedule.finger_target(1, handover.end_time - 1e-6).finger->control.mode,
            ControlMode::kForce);
}

// Speed of the planned object (in the planner's metric) at time t.
double planned_speed(const Schedule& schedule, const Eigen::Vector3d& weights, double t) {
  const double h = 1e-5;
  const Eigen::Vector3d step =
      pose_difference(schedule.planned_pose(t - h), schedule.planned_pose(t + h)) / (2 * h);
  return step.cwiseProduct(weights.cwiseSqrt()).norm();
}

// Two straight runs joined at a right angle: the move stops at the corner instead of turning its
// velocity round within a tick, and each leg has the smooth profile of a move of its own.
TEST(Schedule, MoveComesToRestAtACorner) {
  const Scene scene = reference_box_scene();
  Plan plan = straight_plan(scene, {20, 20, 0}, {6, 0, 0}, kLowPair);
  const Plan second =
      straight_plan(scene, plan.path.back().pose, {0, 6, 0}, kLowPair,
                    std::vector<ControlMode>{ControlMode::kPosition, ControlMode::kPosition});
  for (std::size_t i = 1; i < second.path.size(); ++i) plan.path.push_back(second.path[i]);
  const Schedule schedule(plan, {});
  ASSERT_EQ(schedule.segments().size(), 3u);
  const Segment& move = schedule.segments()[1];
  const ScheduleOptions& o = schedule.options();
  // Two legs of 6 d-units, long enough to cruise: 6 / speed + ramp each.
  ASSERT_GE(6.0, o.speed * schedule.ramp_time());
  EXPECT_NEAR(move.duration(), 2 * (6.0 / o.speed + schedule.ramp_time()), 1e-9);
  const double corner_time = move.start_time + move.duration() / 2;
  const Pose corner = schedule.planned_pose(corner_time);
  EXPECT_NEAR(corner.x, 26.0, 1e-9);
  EXPECT_NEAR(corner.y, 20.0, 1e-9);
  const Eigen::Vector3d& w = scene.planner.weights;
  EXPECT_NEAR(planned_speed(schedule, w, corner_time), 0.0, 1e-3);
  EXPECT_NEAR(planned_speed(schedule, w, move.start_time + schedule.ramp_time() + 0.5), o.speed,
              1e-6);
}

TEST(Schedule, StraightMoveDoesNotStop) {
  const Plan plan = straight_plan(reference_box_scene(), {20, 20, 0}, {3, 0, 0.2}, kLowPair);
  const Schedule schedule(plan, {});
  const Segment& move = schedule.segments()[1];
  const Eigen::Vector3d& w = plan.scene.planner.weights;
  const double length = std::sqrt(w.x() * 9.0 + w.z() * 0.04);
  EXPECT_NEAR(move.duration(), length / schedule.options().speed + schedule.ramp_time(), 1e-9);
  const double cruise =
      planned_speed(schedule, plan.scene.planner.weights, (move.start_time + move.end_time) / 2);
  EXPECT_NEAR(cruise, schedule.options().speed, 1e-6);
}

TEST(Schedule, RejectsPlansItCannotReplay) {
  Plan plan = straight_plan(reference_box_scene(), {20, 20, 0}, {1, 0, 0}, kLowPair);
  Plan empty = plan;
  empty.path.clear();
  EXPECT_THROW(Schedule(empty, {}), InputError);
  Plan bottom = plan;
  bottom.path[1].fingers[0].location.face = 5;
  try {
    Schedule schedule(bottom, {});
    FAIL() << "a finger on the bottom face was accepted";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("path[1].fingers[0].face"), std::string::npos)
        << error.what();
  }
  Plan starts_with_move = plan;
  starts_with_move.path.erase(starts_with_move.path.begin());
  EXPECT_THROW(Schedule(starts_with_move, {}), InputError);
  ScheduleOptions still;
  still.speed = 0.0;
  EXPECT_THROW(Schedule(plan, still), InputError);
  ScheduleOptions no_corners;
  no_corners.corner_angle_deg = -1.0;
  EXPECT_THROW(Schedule(plan, no_corners), InputError);
}

}  // namespace
}  // namespace graspless::motion
