#include "graspless/physics_check/pipeline.hpp"

#include <gtest/gtest.h>

#include <atomic>

namespace graspless::physics_check {
namespace {

Scene plan_a() {
  return load_scene(std::string(GRASPLESS_SOURCE_DIR) + "/assets/scenes/plan_a.json");
}

// A plan without moves replays in well under a second, so these tests exercise the whole
// pipeline without a nightly's cost.
Scene start_at_goal() {
  Scene scene = plan_a();
  scene.goal = scene.start;
  return scene;
}

PipelineOptions fast_seed(std::uint64_t seed) {
  PipelineOptions options;
  options.planner.seed = seed;
  options.planner.profile = "fast";
  return options;
}

TEST(Pipeline, PlansReplaysAndValidatesThePlanItReturns) {
  const PipelineResult run = plan_replay_validate(start_at_goal(), fast_seed(1));
  ASSERT_EQ(run.outcome, PipelineOutcome::kValidated) << run.error << run.plan.reason;
  ASSERT_TRUE(run.trace && run.validation);
  EXPECT_TRUE(run.check.valid);
  EXPECT_EQ(run.trace->plan_digest, plan_digest(run.plan));
  EXPECT_EQ(run.validation->passed, run.passed());
  EXPECT_TRUE(run.passed()) << validate::describe_failures(*run.validation);
  EXPECT_FALSE(run.plan.physics_check.has_value());
}

TEST(Pipeline, WithThePhysicsCheckItsLastReplayIsThePipelines) {
  PipelineOptions options = fast_seed(1);
  options.physics_check_replays = 2;
  int verdicts = 0;
  options.on_verdict = [&verdicts](const PhysicsCheckReplay&) { ++verdicts; };
  const PipelineResult run = plan_replay_validate(start_at_goal(), options);
  ASSERT_EQ(run.outcome, PipelineOutcome::kValidated) << run.error << run.plan.reason;
  ASSERT_TRUE(run.plan.physics_check && run.trace && run.validation);
  EXPECT_EQ(run.plan.physics_check->replays, verdicts);
  EXPECT_EQ(run.plan.physics_check->trace_digest, motion::trace_digest(*run.trace));
  EXPECT_EQ(run.passed(), run.plan.physics_check->passed);
}

TEST(Pipeline, ACancelBeforeTheSearchLeavesNoPlan) {
  const std::atomic<bool> cancel{true};
  for (const int replays : {0, 2}) {
    PipelineOptions options = fast_seed(1);
    options.physics_check_replays = replays;
    options.cancel = &cancel;
    const PipelineResult run = plan_replay_validate(plan_a(), options);
    EXPECT_EQ(run.outcome, PipelineOutcome::kInterruptedPlanning) << "replays " << replays;
    EXPECT_FALSE(run.trace.has_value());
    EXPECT_FALSE(run.passed());
  }
}

TEST(Pipeline, ACancelDuringTheReplayKeepsThePlanAndNoTrace) {
  std::atomic<bool> cancel{false};
  PipelineOptions options = fast_seed(1);
  options.cancel = &cancel;
  bool planned = false;
  options.on_planned = [&](const Plan& plan) {
    planned = plan.reached;
    cancel = true;
  };
  const PipelineResult run = plan_replay_validate(plan_a(), options);
  EXPECT_TRUE(planned);
  EXPECT_EQ(run.outcome, PipelineOutcome::kInterruptedReplay);
  EXPECT_TRUE(run.plan.reached);
  EXPECT_FALSE(run.trace.has_value());
  EXPECT_FALSE(run.validation.has_value());
  EXPECT_FALSE(run.passed());
}

TEST(Pipeline, NoPlanWithinTheBudgetIsNotReplayed) {
  // The paper profile has no direct connection to the goal: one iteration cannot reach it.
  PipelineOptions options = fast_seed(1);
  options.planner.profile = "paper";
  options.planner.max_iterations = 1;
  bool planned = false;
  options.on_planned = [&planned](const Plan&) { planned = true; };
  const PipelineResult run = plan_replay_validate(plan_a(), options);
  EXPECT_EQ(run.outcome, PipelineOutcome::kNoPlan);
  EXPECT_FALSE(run.plan.reached);
  EXPECT_FALSE(run.plan.reason.empty());
  EXPECT_FALSE(planned);
  EXPECT_FALSE(run.trace.has_value());
  EXPECT_FALSE(run.passed());
}

}  // namespace
}  // namespace graspless::physics_check
