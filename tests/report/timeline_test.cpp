#include "graspless/report/timeline.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "graspless/model/scene.hpp"
#include "graspless/report/moments.hpp"
#include "report_fixtures.hpp"

namespace graspless::report {
namespace {

using testing::push_regrasp_push_plan;
using testing::synthetic_trace;

std::vector<std::string> slugs(const std::vector<Moment>& moments) {
  std::vector<std::string> names;
  for (const Moment& moment : moments) names.push_back(moment.slug);
  return names;
}

TEST(Timeline, PlannedMotionRunsFromStartToGoalAtTheReplayTiming) {
  const Plan plan = push_regrasp_push_plan();
  const MotionTimeline timeline(plan, nullptr);
  EXPECT_FALSE(timeline.replayed());
  EXPECT_DOUBLE_EQ(timeline.duration(), timeline.schedule().duration());
  // 5 units at 1 d-unit per second with smooth starts and stops, plus settle, regrasp and hold.
  EXPECT_GT(timeline.duration(), 8.0);
  EXPECT_LT(timeline.duration(), 20.0);

  const MotionState start = timeline.at(0.0);
  EXPECT_NEAR(start.object.x, 20.0, 1e-9);
  EXPECT_NEAR(start.object.y, 30.0, 1e-9);
  const MotionState goal = timeline.at(timeline.duration());
  EXPECT_NEAR(goal.object.x, 23.0, 1e-6);
  EXPECT_NEAR(goal.object.y, 32.0, 1e-6);
  ASSERT_EQ(goal.fingers.size(), 2U);
  for (const FingerState& finger : goal.fingers) {
    EXPECT_TRUE(finger.present);
    EXPECT_TRUE(finger.on_face);
    // On the -y face: below the object's centre in y, at the finger height.
    EXPECT_LT(finger.center.y(), 32.0 - 2.5);
  }
  EXPECT_EQ(timeline.action_at(0.0), "settle");
  EXPECT_EQ(timeline.action_at(timeline.duration()), "hold");
  EXPECT_TRUE(timeline.simulated_path_until(timeline.duration()).empty());
}

TEST(Timeline, ReplayInterpolatesBetweenTraceSamples) {
  const Plan plan = push_regrasp_push_plan();
  const motion::Trace trace = synthetic_trace(plan);
  const MotionTimeline timeline(plan, &trace);
  EXPECT_TRUE(timeline.replayed());
  EXPECT_DOUBLE_EQ(timeline.duration(), trace.samples.back().time);

  const std::size_t i = trace.samples.size() / 3;
  const motion::TraceSample& a = trace.samples[i];
  const motion::TraceSample& b = trace.samples[i + 1];
  const MotionState middle = timeline.at((a.time + b.time) / 2);
  EXPECT_NEAR(middle.object.x, (a.simulated.x + b.simulated.x) / 2, 1e-9);
  EXPECT_NEAR(middle.planned.x, (a.planned.x + b.planned.x) / 2, 1e-9);
  EXPECT_NE(middle.object.x, middle.planned.x);  // the synthetic lag

  const auto early = timeline.simulated_path_until(a.time);
  const auto late = timeline.simulated_path_until(timeline.duration());
  ASSERT_FALSE(late.empty());
  EXPECT_LT(early.size(), late.size());
  EXPECT_NEAR(late.back().x(), trace.samples.back().simulated.x, 1e-9);
}

TEST(Timeline, TraceOfAnotherPlanIsRejected) {
  const Plan plan = push_regrasp_push_plan();
  Plan other = plan;
  other.path.resize(5);  // the first push only
  const motion::Trace trace = synthetic_trace(other);
  EXPECT_THROW(MotionTimeline(plan, &trace), InputError);
}

TEST(Timeline, VideoFramesCoverTheWholeMotion) {
  EXPECT_EQ(video_frame_count(1.0, 30), 31);
  EXPECT_EQ(video_frame_count(1.01, 30), 32);
  EXPECT_DOUBLE_EQ(video_frame_time(31, 1.01, 30), 1.01);
  EXPECT_DOUBLE_EQ(video_frame_time(15, 1.01, 30), 0.5);
  EXPECT_EQ(video_frame_count(0.0, 30), 1);
}

TEST(Moments, StartEachRegraspAndGoal) {
  const Plan plan = push_regrasp_push_plan();
  for (const bool replayed : {false, true}) {
    SCOPED_TRACE(replayed ? "replay" : "planned motion");
    const motion::Trace trace = synthetic_trace(plan);
    const MotionTimeline timeline(plan, replayed ? &trace : nullptr);
    const std::vector<Moment> moments = snapshot_moments(timeline);
    EXPECT_EQ(slugs(moments), (std::vector<std::string>{"start", "regrasp-1", "goal"}));
    EXPECT_EQ(timeline.action_at(moments[0].time), "settle");
    EXPECT_EQ(timeline.action_at(moments[1].time), "regrasp");
    EXPECT_DOUBLE_EQ(moments[2].time, timeline.duration());
    EXPECT_LT(moments[0].time, moments[1].time);
    EXPECT_LT(moments[1].time, moments[2].time);
  }
}

TEST(Moments, ReplayThatStoppedEarlyEndsWithoutTheGoal) {
  const Plan plan = push_regrasp_push_plan();
  motion::Trace trace = synthetic_trace(plan);
  trace.samples.resize(trace.samples.size() / 3);  // before the regrasp
  trace.completed = false;
  trace.stop_reason = "blow-up";
  const MotionTimeline timeline(plan, &trace);
  const std::vector<Moment> moments = snapshot_moments(timeline);
  EXPECT_EQ(slugs(moments), (std::vector<std::string>{"start", "end"}));
  EXPECT_NE(moments.back().title.find("stopped early"), std::string::npos) << moments.back().title;
}

}  // namespace
}  // namespace graspless::report
