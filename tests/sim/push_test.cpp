// A short push with two position-controlled fingers: the fast physics check of the default run.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "graspless/sim/replay.hpp"
#include "test_plans.hpp"

namespace graspless::sim {
namespace {

constexpr double kMuMg = 0.5 * 1.0 * 9.8;

// Mean over the samples of a move segment's cruise (away from its speed ramps) of `value`.
template <typename Value>
double cruise_mean(const motion::Trace& trace, Value value) {
  double sum = 0.0;
  int count = 0;
  for (const motion::Segment& segment : trace.segments) {
    if (segment.kind != motion::SegmentKind::kMove) continue;
    const double from = segment.start_time + trace.schedule.ramp_time + 0.2;
    const double to = segment.end_time - trace.schedule.ramp_time - 0.2;
    for (const motion::TraceSample& sample : trace.samples) {
      if (sample.time < from || sample.time > to) continue;
      sum += value(sample);
      ++count;
    }
  }
  EXPECT_GT(count, 0);
  return count > 0 ? sum / count : 0.0;
}

TEST(Push, TwoLowFingersPushWithMuMg) {
  const Scene scene = test::reference_box_scene();
  const Plan plan = test::straight_plan(scene, {20.0, 20.0, 0.0}, {3.0, 0.0, 0.0},
                                        {{1, -1.5, -3.0}, {1, 1.5, -3.0}});
  const motion::Trace trace = replay_plan(plan);
  ASSERT_TRUE(trace.completed) << (trace.blow_up ? trace.blow_up->reason : trace.stop_reason);
  const double push = cruise_mean(trace, [](const motion::TraceSample& s) {
    return s.fingers[0].normal_force + s.fingers[1].normal_force;
  });
  std::printf("push force %.4f (mu m g %.4f), speed %.1f sim s per wall s\n", push, kMuMg,
              trace.stats.speed());
  EXPECT_NEAR(push, kMuMg, 0.05 * kMuMg);
  const motion::TraceSample& last = trace.samples.back();
  EXPECT_NEAR(last.simulated.x, plan.path.back().pose.x, 0.1);
  EXPECT_NEAR(last.simulated.y, plan.path.back().pose.y, 0.1);
  double max_tilt = 0.0;
  for (const motion::TraceSample& s : trace.samples)
    max_tilt = std::max(max_tilt, s.simulated.tilt());
  EXPECT_LT(max_tilt, 1.0 * kPi / 180);
}

// A pinch drags the box sideways: the fingertips' friction carries the floor's, so the trace's
// friction vectors point along the drag and sum to about mu m g.
TEST(Push, APinchDragRecordsFrictionAlongTheDrag) {
  const Scene scene = test::reference_box_scene();
  const Plan plan = test::straight_plan(scene, {20.0, 20.0, 0.0}, {0.0, 3.0, 0.0},
                                        {{0, 0.0, -2.0}, {1, 0.0, -2.0}});
  const motion::Trace trace = replay_plan(plan);
  ASSERT_TRUE(trace.completed) << (trace.blow_up ? trace.blow_up->reason : trace.stop_reason);
  const double along = cruise_mean(trace, [](const motion::TraceSample& s) {
    return s.fingers[0].friction.y() + s.fingers[1].friction.y();
  });
  const double across = cruise_mean(trace, [](const motion::TraceSample& s) {
    return std::abs(s.fingers[0].friction.x() + s.fingers[1].friction.x());
  });
  // The mean of the magnitudes bounds the magnitude of the mean.
  const double excess = cruise_mean(trace, [](const motion::TraceSample& s) {
    double worst = 0.0;
    for (const motion::FingerSample& f : s.fingers) {
      worst = std::max(worst, f.friction.norm() - f.tangential_force);
    }
    return worst;
  });
  std::printf("pinch drag: friction along %.4f (mu m g %.4f), across %.4f\n", along, kMuMg, across);
  EXPECT_NEAR(along, kMuMg, 0.1 * kMuMg);
  EXPECT_LT(across, 0.1 * kMuMg);
  EXPECT_LE(excess, 1e-9);
}

}  // namespace
}  // namespace graspless::sim
