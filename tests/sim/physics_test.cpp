// The physics suite of the replay (nightly): pushing at several headings, force control, a pinch,
// grasps that turn the box, a corner, regrasps, a prism, and blow-ups that must stop the replay
// cleanly.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "graspless/sim/replay.hpp"
#include "test_plans.hpp"

namespace graspless::sim {
namespace {

using test::reference_box_scene;
using test::straight_plan;

constexpr double kMuMg = 0.5 * 1.0 * 9.8;
constexpr double kDegrees = 180.0 / kPi;
const std::vector<FingerLocation> kLowPair = {{1, -1.5, -3.0}, {1, 1.5, -3.0}};

// Samples of the move segments' cruise, away from the speed ramps at either end.
std::vector<const motion::TraceSample*> cruise_samples(const motion::Trace& trace) {
  std::vector<const motion::TraceSample*> samples;
  for (const motion::Segment& segment : trace.segments) {
    if (segment.kind != motion::SegmentKind::kMove) continue;
    const double from = segment.start_time + trace.schedule.ramp_time + 0.2;
    const double to = segment.end_time - trace.schedule.ramp_time - 0.2;
    for (const motion::TraceSample& s : trace.samples) {
      if (s.time >= from && s.time <= to) samples.push_back(&s);
    }
  }
  return samples;
}

double mean_push_force(const motion::Trace& trace) {
  const auto samples = cruise_samples(trace);
  double sum = 0.0;
  for (const motion::TraceSample* s : samples) {
    for (const motion::FingerSample& f : s->fingers) sum += f.normal_force;
  }
  return samples.empty() ? 0.0 : sum / static_cast<double>(samples.size());
}

double max_tilt_deg(const motion::Trace& trace) {
  double tilt = 0.0;
  for (const motion::TraceSample& s : trace.samples)
    tilt = std::max(tilt, s.simulated.tilt() * kDegrees);
  return tilt;
}

double max_position_error(const motion::Trace& trace) {
  double error = 0.0;
  for (const motion::TraceSample& s : trace.samples) {
    error = std::max(error, std::hypot(s.simulated.x - s.planned.x, s.simulated.y - s.planned.y));
  }
  return error;
}

// The largest pose change over a segment, position and heading.
std::pair<double, double> drift_over(const motion::Trace& trace, const motion::Segment& segment) {
  const motion::TraceSample* first = nullptr;
  double position = 0.0;
  double heading = 0.0;
  for (const motion::TraceSample& s : trace.samples) {
    if (s.time < segment.start_time || s.time > segment.end_time) continue;
    if (!first) first = &s;
    position = std::max(position, std::hypot(s.simulated.x - first->simulated.x,
                                             s.simulated.y - first->simulated.y));
    heading = std::max(heading, std::abs(wrap_angle(s.simulated.yaw - first->simulated.yaw)));
  }
  return {position, heading};
}

std::string why_stopped(const motion::Trace& trace) {
  return trace.blow_up ? trace.blow_up->reason : trace.stop_reason;
}

class PushAtHeading : public ::testing::TestWithParam<double> {};

// Two low position-controlled fingers push the box 5 units along its face normal: during steady
// sliding the push force is mu m g, the box stays flat and follows the plan. Bullet's friction is
// known to depend on the heading (bullet3 #2590), hence the sweep.
TEST_P(PushAtHeading, PushForceIsMuMg) {
  const double yaw = GetParam() / kDegrees;
  const Plan plan = straight_plan(reference_box_scene(), {30.0, 30.0, yaw},
                                  {5.0 * std::cos(yaw), 5.0 * std::sin(yaw), 0.0}, kLowPair);
  const motion::Trace trace = replay_plan(plan);
  ASSERT_TRUE(trace.completed) << why_stopped(trace);
  const double push = mean_push_force(trace);
  std::printf(
      "yaw %4.1f deg: push force %.4f (mu m g %.2f, %+.2f%%), max tilt %.2e deg, "
      "max position error %.4f, replay %.0f sim s per wall s\n",
      GetParam(), push, kMuMg, 100 * (push / kMuMg - 1), max_tilt_deg(trace),
      max_position_error(trace), trace.stats.speed());
  EXPECT_NEAR(push, kMuMg, 0.05 * kMuMg);
  EXPECT_LT(max_tilt_deg(trace), 1.0);
  EXPECT_LT(max_position_error(trace), 0.05);
}

INSTANTIATE_TEST_SUITE_P(Yaw, PushAtHeading, ::testing::Values(0.0, 15.0, 30.0, 45.0));

// A force-controlled finger on the top presses with its command while a low pusher pushes.
TEST(ForceControl, TopFingerHoldsItsCommand) {
  const Plan plan = straight_plan(reference_box_scene(), {30.0, 30.0, 0.0}, {5.0, 0.0, 0.0},
                                  {{4, 0.0, 0.0}, {1, 0.0, -3.0}});
  ASSERT_EQ(plan.path[1].fingers[0].control.mode, ControlMode::kForce);
  const motion::Trace trace = replay_plan(plan);
  ASSERT_TRUE(trace.completed) << why_stopped(trace);
  double worst = 0.0;
  double squared = 0.0;
  double command_mean = 0.0;
  double push = 0.0;
  const auto samples = cruise_samples(trace);
  for (const motion::TraceSample* s : samples) {
    const motion::FingerSample& top = s->fingers[0];
    ASSERT_TRUE(top.commanded_force);
    const double error = top.normal_force - *top.commanded_force;
    worst = std::max(worst, std::abs(error) / *top.commanded_force);
    squared += error * error;
    command_mean += *top.commanded_force;
    push += s->fingers[1].normal_force;
  }
  const auto n = static_cast<double>(samples.size());
  command_mean /= n;
  std::printf(
      "top finger: command %.3f, RMS error %.2e (%.4f%%), worst sample %.4f%%; pusher "
      "%.3f (mu (m g + N) = %.3f)\n",
      command_mean, std::sqrt(squared / n), 100 * std::sqrt(squared / n) / command_mean,
      100 * worst, push / n, 0.5 * (9.8 + command_mean));
  EXPECT_LT(worst, 0.05);
  EXPECT_NEAR(push / n, 0.5 * (9.8 + command_mean), 0.05 * 0.5 * (9.8 + command_mean));
  EXPECT_LT(max_tilt_deg(trace), 1.0);
}

// A pinch (force finger on +x, position finger on -x) drags the box sideways along +y.
TEST(Pinch, DragsTheBoxSideways) {
  const Plan plan = straight_plan(reference_box_scene(), {30.0, 30.0, 0.0}, {0.0, 5.0, 0.0},
                                  {{0, 0.0, -2.0}, {1, 0.0, -2.0}});
  ASSERT_EQ(plan.path[1].fingers[0].control.mode, ControlMode::kForce);
  const motion::Trace trace = replay_plan(plan);
  ASSERT_TRUE(trace.completed) << why_stopped(trace);
  const motion::TraceSample& last = trace.samples.back();
  double worst_force = 0.0;
  for (const motion::TraceSample* s : cruise_samples(trace)) {
    const motion::FingerSample& f = s->fingers[0];
    worst_force = std::max(worst_force, std::abs(f.normal_force / *f.commanded_force - 1));
  }
  std::printf(
      "pinch: final (%.4f, %.4f) planned (30, 35), heading %.3f deg, force finger worst "
      "%.4f%% off its command\n",
      last.simulated.x, last.simulated.y, last.simulated.yaw * kDegrees, 100 * worst_force);
  EXPECT_NEAR(last.simulated.y, 35.0, 0.05);
  EXPECT_NEAR(last.simulated.x, 30.0, 0.05);
  EXPECT_LT(worst_force, 0.05);
  EXPECT_LT(max_tilt_deg(trace), 1.0);
}

double max_heading_error_deg(const motion::Trace& trace) {
  double error = 0.0;
  for (const motion::TraceSample& s : trace.samples) {
    error = std::max(error, std::abs(wrap_angle(s.simulated.yaw - s.planned.yaw)) * kDegrees);
  }
  return error;
}

double max_slip(const motion::Trace& trace) {
  double slip = 0.0;
  for (const motion::TraceSample& s : trace.samples) {
    for (const motion::FingerSample& f : s.fingers) slip = std::max(slip, f.slip.norm());
  }
  return slip;
}

void expect_tracks(const Plan& plan, const char* label) {
  const motion::Trace trace = replay_plan(plan);
  ASSERT_TRUE(trace.completed) << why_stopped(trace);
  std::printf("%s: max heading error %.3f deg, position error %.4f, tilt %.3f deg, slip %.4f\n",
              label, max_heading_error_deg(trace), max_position_error(trace), max_tilt_deg(trace),
              max_slip(trace));
  EXPECT_LT(max_heading_error_deg(trace), 0.5);
  EXPECT_LT(max_position_error(trace), 0.05);
  EXPECT_LT(max_tilt_deg(trace), 0.5);
  EXPECT_LT(max_slip(trace), 0.05);
}

// Fast plan_a seed 1: a pinch offset by 2 across the box (its 50 N make a couple of 100 that only
// the fingertips' friction can hold) drags the box diagonally while it turns. Rigid one-row
// fingertip friction let it turn 30 degrees ahead of the plan; the fingertips must stick.
TEST(TurningGrasp, OffsetPinchTurnsWithThePlan) {
  const Plan plan = straight_plan(
      reference_box_scene(), {30.0, 30.0, 0.0}, {7.0, 7.0, 0.2}, {{0, 1.0, -3.06}, {1, 1.0, -3.06}},
      std::vector<ControlMode>{ControlMode::kPosition, ControlMode::kForce}, 50.0);
  expect_tracks(plan, "offset pinch turning");
}

// Two position-controlled pushers on adjacent faces while the box turns (paper plan_a seed 1,
// segment 3 turned 67 degrees and ended 20.7 degrees ahead).
TEST(TurningGrasp, AdjacentPushersTurnWithThePlan) {
  const Plan plan = straight_plan(
      reference_box_scene(), {30.0, 30.0, 0.0}, {5.0, 2.0, 0.2}, {{1, -1.5, -3.0}, {3, 1.5, -3.0}},
      std::vector<ControlMode>{ControlMode::kPosition, ControlMode::kPosition});
  expect_tracks(plan, "adjacent pushers turning");
}

// A pinch at two heights makes a pitch couple; the fingertips' friction holds it and the box
// stays flat (one rigid friction row per contact let it tip to 3.6 degrees).
TEST(TurningGrasp, PinchAtTwoHeightsStaysFlat) {
  const Plan plan = straight_plan(
      reference_box_scene(), {30.0, 30.0, 0.0}, {0.0, 5.0, 0.0}, {{0, 0.0, -1.0}, {1, 0.0, -2.0}},
      std::vector<ControlMode>{ControlMode::kForce, ControlMode::kPosition}, 30.0);
  expect_tracks(plan, "pinch at two heights");
}

// A path that turns a right angle under the same two pushers (on adjacent faces): the move stops
// at the corner, so no finger takes a knock (at cruise speed a 147-degree corner gave 175 N).
TEST(Corner, RightAngleCornerGivesNoKnock) {
  const Scene scene = reference_box_scene();
  const std::vector<FingerLocation> corner_pushers = {{1, -1.5, -3.0}, {3, 1.5, -3.0}};
  const std::vector<ControlMode> pushing{ControlMode::kPosition, ControlMode::kPosition};
  Plan plan = straight_plan(scene, {30.0, 30.0, 0.0}, {2.0, 0.0, 0.0}, corner_pushers, pushing);
  const Plan second =
      straight_plan(scene, plan.path.back().pose, {0.0, 2.0, 0.0}, corner_pushers, pushing);
  plan.path.insert(plan.path.end(), second.path.begin() + 1, second.path.end());
  const motion::Trace trace = replay_plan(plan);
  ASSERT_TRUE(trace.completed) << why_stopped(trace);
  double worst = 0.0;
  for (const motion::TraceSample& s : trace.samples) {
    for (const motion::FingerSample& f : s.fingers) worst = std::max(worst, f.normal_force);
  }
  std::printf("right-angle corner: largest finger force %.3f (mu m g %.2f)\n", worst, kMuMg);
  EXPECT_LT(worst, 1.5 * kMuMg);
  EXPECT_LT(max_position_error(trace), 0.05);
}

void expect_regrasp_in_place(const Plan& plan, const char* label) {
  const motion::Trace trace = replay_plan(plan);
  ASSERT_TRUE(trace.completed) << why_stopped(trace);
  int regrasps = 0;
  for (const motion::Segment& segment : trace.segments) {
    if (segment.kind != motion::SegmentKind::kRegrasp) continue;
    ++regrasps;
    const auto [position, heading] = drift_over(trace, segment);
    std::printf("%s: regrasp %d moved the object by %.2e (heading %.2e rad)\n", label,
                segment.index, position, heading);
    EXPECT_LT(position, 0.01);
    EXPECT_LT(heading, 0.01);
  }
  EXPECT_GE(regrasps, 1);
  const Pose& goal = plan.path.back().pose;
  const motion::TraceSample& last = trace.samples.back();
  EXPECT_NEAR(std::hypot(last.simulated.x - goal.x, last.simulated.y - goal.y), 0.0, 0.05);
}

TEST(Regrasp, PushersMoveToAnotherFace) {
  Plan plan = straight_plan(reference_box_scene(), {30.0, 30.0, 0.0}, {2.0, 0.0, 0.0}, kLowPair);
  test::append_regrasp_and_move(plan, {{3, -1.5, -3.0}, {3, 1.5, -3.0}}, {0.0, 2.0, 0.0});
  expect_regrasp_in_place(plan, "pushers to face 3");
}

TEST(Regrasp, PinchReleasesItsForceFingerFirst) {
  Plan plan = straight_plan(reference_box_scene(), {30.0, 30.0, 0.0}, {0.0, 2.0, 0.0},
                            {{0, 0.0, -2.0}, {1, 0.0, -2.0}});
  test::append_regrasp_and_move(plan, kLowPair, {2.0, 0.0, 0.0});
  expect_regrasp_in_place(plan, "pinch to pushers");
}

TEST(Regrasp, ForceFingerStaysWhileThePositionFingerMoves) {
  Plan plan = straight_plan(reference_box_scene(), {30.0, 30.0, 0.0}, {0.0, 2.0, 0.0},
                            {{0, 0.0, -2.0}, {1, 0.0, -2.0}});
  test::append_regrasp_and_move(plan, {{0, 0.0, -2.0}, {1, 0.0, -3.0}}, {0.0, 2.0, 0.0});
  expect_regrasp_in_place(plan, "pinch, position finger moves");
}

// The planner may swap which finger of a pinch is force-controlled between two moves.
TEST(Regrasp, PinchSwapsModesInPlace) {
  const Scene scene = reference_box_scene();
  const std::vector<FingerLocation> pinch = {{0, 0.0, -2.0}, {1, 0.0, -2.0}};
  Plan plan = straight_plan(scene, {30.0, 30.0, 0.0}, {0.0, 2.0, 0.0}, pinch);
  const Plan swapped =
      straight_plan(scene, plan.path.back().pose, {0.0, 2.0, 0.0}, pinch,
                    std::vector<ControlMode>{ControlMode::kPosition, ControlMode::kForce});
  plan.path.insert(plan.path.end(), swapped.path.begin() + 1, swapped.path.end());
  expect_regrasp_in_place(plan, "pinch swaps modes");
}

// A square prism behaves like the box of the same size: the convex hull's margin is compensated.
TEST(Prism, SquarePrismPushesLikeTheBox) {
  Scene scene = reference_box_scene();
  scene.object.shape = ShapeKind::kPrism;
  scene.object.polygon = {{2.5, -2.5}, {2.5, 2.5}, {-2.5, 2.5}, {-2.5, -2.5}};
  scene.object.height = 10.0;
  // Edges in order: 0 is +x, 1 is +y, 2 is -x, 3 is -y.
  const Plan plan =
      straight_plan(scene, {30.0, 30.0, 0.0}, {5.0, 0.0, 0.0}, {{2, -1.5, -3.0}, {2, 1.5, -3.0}});
  const motion::Trace trace = replay_plan(plan);
  ASSERT_TRUE(trace.completed) << why_stopped(trace);
  const double push = mean_push_force(trace);
  std::printf("square prism: push force %.4f (mu m g %.2f), max tilt %.2e deg\n", push, kMuMg,
              max_tilt_deg(trace));
  EXPECT_NEAR(push, kMuMg, 0.05 * kMuMg);
  EXPECT_LT(max_tilt_deg(trace), 1.0);
  EXPECT_LT(max_position_error(trace), 0.05);
}

// Pushing the box into a wall squeezes it between a kinematic finger and a static obstacle: the
// replay must stop, record why, and return.
TEST(BlowUp, PushIntoAWallStopsTheReplay) {
  Scene scene = reference_box_scene();
  scene.obstacles.push_back({{36.0, 30.0}, {2.0, 20.0, 10.0}, 0.0});
  const Plan plan = straight_plan(scene, {30.0, 30.0, 0.0}, {5.0, 0.0, 0.0}, kLowPair);
  const motion::Trace trace = replay_plan(plan);
  ASSERT_TRUE(trace.blow_up);
  std::printf("push into a wall: %s at t = %.3f s (segment %d)\n", trace.blow_up->reason.c_str(),
              trace.blow_up->time, trace.blow_up->segment);
  EXPECT_FALSE(trace.completed);
  EXPECT_EQ(trace.stop_reason, "blow_up");
  EXPECT_EQ(trace.blow_up->segment, 1);
  EXPECT_LT(trace.samples.back().time, trace.segments.back().end_time);
}

TEST(BlowUp, LeavingTheFieldStopsTheReplay) {
  Scene scene = reference_box_scene();
  scene.field = {40.0, 40.0};
  const Plan plan = straight_plan(scene, {34.0, 20.0, 0.0}, {12.0, 0.0, 0.0}, kLowPair);
  const motion::Trace trace = replay_plan(plan);
  ASSERT_TRUE(trace.blow_up);
  EXPECT_EQ(trace.blow_up->reason, "object left the field");
  EXPECT_FALSE(trace.completed);
}

TEST(Replay, ReportsProgressUpToTheEnd) {
  const Plan plan =
      straight_plan(reference_box_scene(), {30.0, 30.0, 0.0}, {1.0, 0.0, 0.0}, kLowPair);
  std::vector<ReplayProgress> reports;
  ReplayOptions options;
  options.progress_interval_s = 0.5;
  const motion::Trace trace =
      replay_plan(plan, options, [&](const ReplayProgress& p) { reports.push_back(p); });
  ASSERT_GE(reports.size(), 3u);
  for (std::size_t i = 1; i < reports.size(); ++i) {
    EXPECT_GE(reports[i].sim_time, reports[i - 1].sim_time);
  }
  EXPECT_NEAR(reports.back().sim_time, reports.back().duration, 1e-3);
  EXPECT_EQ(reports.back().segment_count, 3);
  EXPECT_GT(trace.stats.speed(), 1.0);
}

TEST(Replay, SamplesAtTheRequestedRate) {
  const Plan plan =
      straight_plan(reference_box_scene(), {30.0, 30.0, 0.0}, {1.0, 0.0, 0.0}, kLowPair);
  ReplayOptions options;
  options.sample_rate = 50.0;
  const motion::Trace trace = replay_plan(plan, options);
  ASSERT_GE(trace.samples.size(), 3u);
  EXPECT_NEAR(trace.samples[1].time - trace.samples[0].time, 0.02, 1e-12);
  EXPECT_NEAR(trace.samples.back().time, trace.segments.back().end_time, 1e-3);
}

}  // namespace
}  // namespace graspless::sim
