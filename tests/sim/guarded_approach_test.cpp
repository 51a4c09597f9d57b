// Guarded approach: after a regrasp onto an object that is not quite where the plan has it, a
// position-controlled finger that approaches open-loop drives into the object (an impact over
// the force limit, and over a thousand newtons on a larger error), while the guarded approach
// creeps onto the face where it is, stops at first contact and records how far from the planned
// contact that was.
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "graspless/motion/trace.hpp"
#include "graspless/sim/replay.hpp"
#include "test_plans.hpp"

namespace graspless::sim {
namespace {

const std::vector<FingerLocation> kLowPair = {{1, -1.5, -3.0}, {1, 1.5, -3.0}};
const std::vector<FingerLocation> kNarrowPair = {{1, -1.0, -3.0}, {1, 1.0, -3.0}};
const std::vector<FingerLocation> kOppositePair = {{0, -1.5, -3.0}, {0, 1.5, -3.0}};

// Pushes the box one unit, regrasps onto its -x face and pushes it one unit along +x. From the
// regrasp on the plan has the object `error` further along x than it is: an error > 0 leaves the
// -x face standing proud of where the plan has it, < 0 back from it. The first push comes from
// the side the error moves away from, so that its fingers lift off without touching.
Plan displaced_regrasp_plan(double error) {
  const Scene scene = test::reference_box_scene();
  Plan plan = error > 0
                  ? test::straight_plan(scene, {31.0, 30.0, 0.0}, {-1.0, 0.0, 0.0}, kOppositePair)
                  : test::straight_plan(scene, {29.0, 30.0, 0.0}, {1.0, 0.0, 0.0}, kLowPair);
  const std::size_t regrasp = plan.path.size();
  test::append_regrasp_and_move(plan, kNarrowPair, {1.0, 0.0, 0.0});
  for (std::size_t i = regrasp; i < plan.path.size(); ++i) plan.path[i].pose.x += error;
  plan.scene.goal = plan.path.back().pose;
  return plan;
}

int regrasp_segment(const motion::Trace& trace) {
  for (const motion::Segment& segment : trace.segments) {
    if (segment.kind == motion::SegmentKind::kRegrasp) return segment.index;
  }
  return -1;
}

// The largest finger normal force sampled during the segment (averaged over each sample).
double largest_force(const motion::Trace& trace, int segment) {
  double largest = 0.0;
  for (const motion::TraceSample& sample : trace.samples) {
    if (sample.segment != segment) continue;
    for (const motion::FingerSample& finger : sample.fingers) {
      largest = std::max(largest, finger.normal_force);
    }
  }
  return largest;
}

ReplayOptions open_loop() {
  ReplayOptions options;
  options.guarded_approach = false;
  options.schedule.guard_distance = 0.0;
  return options;
}

TEST(GuardedApproach, OpenLoopApproachOntoADisplacedObjectHitsIt) {
  const Plan plan = displaced_regrasp_plan(0.2);
  const motion::Trace trace = replay_plan(plan, open_loop());
  const int segment = regrasp_segment(trace);
  ASSERT_GE(segment, 0);
  const bool blew_up_there = trace.blow_up && trace.blow_up->segment == segment;
  // Averaged over a trace sample the blow is still over the force limit.
  EXPECT_TRUE(blew_up_there || largest_force(trace, segment) > plan.scene.fingers.max_normal_force)
      << "largest force " << largest_force(trace, segment);
  EXPECT_TRUE(trace.guarded_stops.empty());
}

TEST(GuardedApproach, StopsAtFirstContactUnderTheForceLimit) {
  const Plan plan = displaced_regrasp_plan(0.2);
  const motion::Trace trace = replay_plan(plan);
  ASSERT_FALSE(trace.blow_up) << trace.blow_up->reason;
  EXPECT_TRUE(trace.completed);
  const int segment = regrasp_segment(trace);
  ASSERT_GE(segment, 0);
  // A touch, not a blow: a small share of the limit the open-loop approach exceeds.
  EXPECT_LE(largest_force(trace, segment), 0.2 * plan.scene.fingers.max_normal_force);
  // Both fingers stopped that much short of the planned face, touching the real one.
  int stops = 0;
  for (const motion::GuardedStop& stop : trace.guarded_stops) {
    if (stop.segment != segment) continue;
    ++stops;
    EXPECT_TRUE(stop.contact);
    EXPECT_NEAR(stop.remaining_gap, 0.2, 0.02);
    EXPECT_GE(stop.offset, stop.remaining_gap - 1e-9);
  }
  EXPECT_EQ(stops, 2);
  // The stops survive the trace file.
  const motion::Trace read = motion::parse_trace(motion::trace_to_json(trace), "trace");
  ASSERT_EQ(read.guarded_stops.size(), trace.guarded_stops.size());
  for (std::size_t i = 0; i < read.guarded_stops.size(); ++i) {
    EXPECT_EQ(read.guarded_stops[i].finger, trace.guarded_stops[i].finger);
    EXPECT_EQ(read.guarded_stops[i].segment, trace.guarded_stops[i].segment);
    EXPECT_NEAR(read.guarded_stops[i].remaining_gap, trace.guarded_stops[i].remaining_gap, 1e-8);
  }
  EXPECT_DOUBLE_EQ(read.schedule.guard_distance, trace.schedule.guard_distance);
}

TEST(GuardedApproach, ReachesAnObjectThatStandsBack) {
  const Plan plan = displaced_regrasp_plan(-0.2);
  const motion::Trace trace = replay_plan(plan);
  ASSERT_FALSE(trace.blow_up) << trace.blow_up->reason;
  const int segment = regrasp_segment(trace);
  int stops = 0;
  for (const motion::GuardedStop& stop : trace.guarded_stops) {
    if (stop.segment != segment) continue;
    ++stops;
    EXPECT_TRUE(stop.contact);
    EXPECT_NEAR(stop.remaining_gap, -0.2, 0.02);
  }
  EXPECT_EQ(stops, 2);
  // Pressed on where they stopped, the fingers are in contact when the next move starts.
  const motion::Segment& move = trace.segments[static_cast<std::size_t>(segment) + 1];
  for (const motion::TraceSample& sample : trace.samples) {
    if (sample.time < move.start_time || sample.time > move.start_time + 0.05) continue;
    for (const motion::FingerSample& finger : sample.fingers) EXPECT_TRUE(finger.in_contact);
  }
}

}  // namespace
}  // namespace graspless::sim
