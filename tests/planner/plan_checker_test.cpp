#include "graspless/planner/plan_checker.hpp"

#include <gtest/gtest.h>

#include "graspless/model/plan.hpp"
#include "graspless/planner/move_checker.hpp"

namespace graspless::planner {
namespace {

// The planner's move checker for a scene, with what it needs (the scene must outlive it).
struct SceneMover {
  explicit SceneMover(const Scene& scene)
      : body(scene.object),
        collision(scene, body),
        stability(scene, body),
        mover(scene, body, collision, stability) {}
  MoveResult check(const Scene& scene, const std::vector<FingerLocation>& fingers) {
    return mover.check(scene.start, scene.goal, fingers, {});
  }
  Body body;
  CollisionChecker collision;
  mechanics::StabilityEvaluator stability;
  MoveChecker mover;
};

// A plan of one move from the scene's start to its goal with `fingers`, as the move checker
// finds it.
Plan one_move_plan(const Scene& scene, const std::vector<FingerLocation>& fingers) {
  Plan plan;
  plan.scene = scene;
  plan.reached = true;
  const MoveResult move = SceneMover(plan.scene).check(plan.scene, fingers);
  EXPECT_EQ(move.stop, MoveStop::kReached);
  if (move.steps.empty()) return plan;
  std::vector<PlannedFinger> start;
  for (std::size_t i = 0; i < fingers.size(); ++i) {
    start.push_back({fingers[i], move.steps.front().controls[i]});
  }
  plan.path.push_back({WaypointAction::kStart, plan.scene.start, start, std::nullopt});
  for (const MoveStep& step : move.steps) plan.path.push_back(move_waypoint(fingers, step));
  return plan;
}

// A hand-made valid plan: a pinch across the x faces drags the box 1 unit along +y in 10 steps.
Plan pinch_drag_plan() {
  Scene scene;
  scene.start = {20, 20, 0};
  scene.goal = {20, 21, 0};
  return one_move_plan(scene, {{0, 0, -2}, {1, 0, -2}});
}

void expect_invalid(const Plan& plan, int waypoint, const std::string& words) {
  const PlanCheck check = check_plan(plan);
  EXPECT_FALSE(check.valid);
  EXPECT_EQ(check.waypoint, waypoint) << check.reason;
  EXPECT_NE(check.reason.find(words), std::string::npos) << check.reason;
}

TEST(PlanChecker, AcceptsAValidPlan) {
  const Plan plan = pinch_drag_plan();
  ASSERT_EQ(plan.path.size(), 11u);
  EXPECT_EQ(plan.path[1].fingers[0].control.mode, ControlMode::kForce);
  const PlanCheck check = check_plan(plan);
  EXPECT_TRUE(check.valid) << check.waypoint << ": " << check.reason;
}

TEST(PlanChecker, RejectsAMovedWaypoint) {
  Plan plan = pinch_drag_plan();
  plan.path[5].pose.x += 0.3;
  expect_invalid(plan, 5, "longer than Delta");
}

TEST(PlanChecker, RejectsAFingerInsideTheFloor) {
  Plan plan = pinch_drag_plan();
  for (Waypoint& waypoint : plan.path) waypoint.fingers[1].location.v = -4.5;
  expect_invalid(plan, 0, "usable");
}

TEST(PlanChecker, RejectsAForceOverTheLimit) {
  Plan plan = pinch_drag_plan();
  plan.path[3].fingers[0].control.normal_force = 60;
  expect_invalid(plan, 3, "normal force outside");
}

TEST(PlanChecker, RejectsASkippedStep) {
  Plan plan = pinch_drag_plan();
  plan.path.erase(plan.path.begin() + 4);
  expect_invalid(plan, 4, "longer than Delta");
}

TEST(PlanChecker, RejectsAWrongMode) {
  Plan plan = pinch_drag_plan();
  plan.path[2].fingers[0].control.mode = ControlMode::kPosition;
  expect_invalid(plan, 2, "control modes");
}

TEST(PlanChecker, RejectsAWrongZAndAWeakCommand) {
  Plan plan = pinch_drag_plan();
  plan.path[2].z = 99.0;
  expect_invalid(plan, 2, "the plan says z");
  plan = pinch_drag_plan();
  plan.path[6].fingers[0].control.normal_force = 1.0;  // too weak to carry the friction
  expect_invalid(plan, 6, "the larger of z_min and planner.step_rules.min_z");
}

// Two pushers behind the box push it 1 unit along +x at z = 0.751 (docs/mechanics.md's table):
// above the paper's z_min of 0.5, below the default min_z of 1.0.
TEST(PlanChecker, HoldsEveryStepToTheLargerOfZMinAndMinZ) {
  Scene scene;
  scene.start = {20, 20, 0};
  scene.goal = {21, 20, 0};
  scene.planner.rules.min_z = 0.0;
  const std::vector<FingerLocation> pushers{{1, -1.5, -3}, {1, 1.5, -3}};
  Plan plan = one_move_plan(scene, pushers);
  ASSERT_EQ(plan.path.size(), 11u);
  ASSERT_LT(*plan.path[1].z, 1.0);
  ASSERT_GE(*plan.path[1].z, 0.5);
  const PlanCheck paper_threshold = check_plan(plan);
  EXPECT_TRUE(paper_threshold.valid) << paper_threshold.reason;

  plan.scene.planner.rules.min_z = StepRules{}.min_z;
  expect_invalid(plan, 1, "the larger of z_min and planner.step_rules.min_z");
  SceneMover at_default(plan.scene);
  const MoveResult move = at_default.check(plan.scene, pushers);
  EXPECT_EQ(move.stop, MoveStop::kUnstable);
  EXPECT_EQ(move.steps_done(), 0);
  EXPECT_EQ(at_default.mover.step_outcomes()[StepOutcome::kBelowZMin], 1);
}

TEST(PlanChecker, RejectsARegraspThatMovesAndAMissedGoal) {
  Plan plan = pinch_drag_plan();
  Waypoint regrasp = plan.path[3];
  regrasp.action = WaypointAction::kRegrasp;
  regrasp.z.reset();
  regrasp.pose.y += 0.05;
  plan.path.insert(plan.path.begin() + 4, regrasp);
  expect_invalid(plan, 4, "keep the pose");
  plan = pinch_drag_plan();
  plan.path.pop_back();
  expect_invalid(plan, 9, "not the scene's goal");
}

TEST(PlanChecker, RejectsFingersThatChangeDuringAMove) {
  Plan plan = pinch_drag_plan();
  for (std::size_t i = 5; i < plan.path.size(); ++i) plan.path[i].fingers[1].location.u = 1.0;
  expect_invalid(plan, 5, "fingers change during a move");
}

}  // namespace
}  // namespace graspless::planner
