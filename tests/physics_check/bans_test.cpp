#include <gtest/gtest.h>

#include "graspless/physics_check/physics_check.hpp"

namespace graspless::physics_check {
namespace {

using motion::SegmentKind;

const std::vector<FingerLocation> kFirstFingers = {{1, 0.0, 0.0}, {3, 0.0, 0.0}};
const std::vector<FingerLocation> kSecondFingers = {{2, 0.0, 0.0}, {4, 0.0, 0.0}};

std::vector<PlannedFinger> planned(const std::vector<FingerLocation>& fingers) {
  std::vector<PlannedFinger> out;
  for (const FingerLocation& f : fingers) out.push_back({f, {ControlMode::kPosition, 0.0}});
  return out;
}

// start, three moves, a regrasp, two moves; the trace's segments as the replay cuts them.
struct Fixture {
  Fixture() {
    const auto add = [&](WaypointAction action, double x, const auto& fingers) {
      plan.path.push_back({action, {x, 10, 0}, planned(fingers), std::nullopt});
    };
    add(WaypointAction::kStart, 10.0, kFirstFingers);
    for (double x : {10.5, 11.0, 11.5}) add(WaypointAction::kMove, x, kFirstFingers);
    add(WaypointAction::kRegrasp, 11.5, kSecondFingers);
    for (double x : {12.0, 12.5}) add(WaypointAction::kMove, x, kSecondFingers);
    plan.reached = true;
    const auto segment = [&](int index, SegmentKind kind, int first, int last) {
      motion::Segment s;
      s.index = index;
      s.kind = kind;
      s.first_waypoint = first;
      s.last_waypoint = last;
      trace.segments.push_back(s);
    };
    segment(0, SegmentKind::kSettle, 0, 0);
    segment(1, SegmentKind::kMove, 1, 3);
    segment(2, SegmentKind::kRegrasp, 4, 4);
    segment(3, SegmentKind::kMove, 5, 6);
    segment(4, SegmentKind::kHold, 6, 6);
  }

  validate::Validation failure_in(int segment, int waypoint = -1) const {
    validate::Validation validation;
    validation.passed = false;
    validate::Check check;
    check.name = "max_slip";
    check.value = 0.4;
    check.threshold = 0.25;
    check.segment = segment;
    validation.checks.push_back(check);
    validate::Diagnosis diagnosis;
    diagnosis.check = "max_slip";
    diagnosis.segment = segment;
    diagnosis.segment_kind =
        motion::to_string(trace.segments[static_cast<std::size_t>(segment)].kind);
    diagnosis.waypoint = waypoint;
    diagnosis.time = 3.5;
    validation.diagnosis = diagnosis;
    return validation;
  }

  const Pose& pose(int waypoint) const {
    return plan.path[static_cast<std::size_t>(waypoint)].pose;
  }

  Plan plan;
  motion::Trace trace;
};

TEST(PhysicsCheckBans, AMoveFailureBansItsSegmentUpToTheFailingStep) {
  const Fixture f;
  const auto bans = bans_for_failure(f.plan, f.trace, f.failure_in(1, 2));
  ASSERT_EQ(bans.size(), 2u);
  EXPECT_EQ(bans[0].from, f.pose(0));
  EXPECT_EQ(*bans[0].to, f.pose(1));
  EXPECT_EQ(bans[1].from, f.pose(1));
  EXPECT_EQ(*bans[1].to, f.pose(2));
  for (const planner::StepBan& ban : bans) {
    EXPECT_EQ(ban.fingers, kFirstFingers);
    EXPECT_DOUBLE_EQ(ban.radius, 0.5 * f.plan.scene.planner.step);
  }
}

TEST(PhysicsCheckBans, AFailedRegraspBansPlacingItsFingersThere) {
  const Fixture f;
  const auto bans = bans_for_failure(f.plan, f.trace, f.failure_in(2));
  ASSERT_EQ(bans.size(), 1u);
  EXPECT_EQ(bans[0].from, f.pose(4));
  EXPECT_FALSE(bans[0].to.has_value());
  EXPECT_EQ(bans[0].fingers, kSecondFingers);
}

TEST(PhysicsCheckBans, AFailedSettleBansTheStartFingers) {
  const Fixture f;
  const auto bans = bans_for_failure(f.plan, f.trace, f.failure_in(0));
  ASSERT_EQ(bans.size(), 1u);
  EXPECT_EQ(bans[0].from, f.pose(0));
  EXPECT_FALSE(bans[0].to.has_value());
  EXPECT_EQ(bans[0].fingers, kFirstFingers);
}

TEST(PhysicsCheckBans, AFailureAtTheFinalHoldBansTheLastStep) {
  const Fixture f;
  const auto bans = bans_for_failure(f.plan, f.trace, f.failure_in(4));
  ASSERT_EQ(bans.size(), 1u);
  EXPECT_EQ(bans[0].from, f.pose(5));
  EXPECT_EQ(*bans[0].to, f.pose(6));
  EXPECT_EQ(bans[0].fingers, kSecondFingers);
}

TEST(PhysicsCheckBans, APassedValidationOrOneWithoutDiagnosisBansNothing) {
  const Fixture f;
  validate::Validation passed;
  passed.passed = true;
  EXPECT_TRUE(bans_for_failure(f.plan, f.trace, passed).empty());
  validate::Validation undiagnosed = f.failure_in(1, 2);
  undiagnosed.diagnosis.reset();
  EXPECT_TRUE(bans_for_failure(f.plan, f.trace, undiagnosed).empty());
}

TEST(PhysicsCheckBans, TheFirstFailureIsDescribedWithItsValueAndPlace) {
  const Fixture f;
  EXPECT_EQ(describe_first_failure(f.failure_in(3, 6)),
            "max_slip = 0.4 > 0.25 in segment 3 (move) at t = 3.50 s");
}

}  // namespace
}  // namespace graspless::physics_check
