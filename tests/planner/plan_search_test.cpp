#include <gtest/gtest.h>

#include "graspless/mechanics/stability.hpp"
#include "graspless/model/body.hpp"
#include "graspless/model/collision.hpp"
#include "graspless/planner/gmrrt.hpp"
#include "graspless/planner/move_checker.hpp"
#include "graspless/planner/plan_checker.hpp"
#include "test_scenes.hpp"

namespace graspless::planner {
namespace {

Scene fast_problem() {
  Scene scene = testing::short_problem();
  scene.planner.profile = "fast";
  scene.planner.seed = 7;
  return scene;
}

// Every move step of a plan, as the bans see it.
struct PlanStep {
  Pose from;
  Pose to;
  std::vector<FingerLocation> fingers;
};

std::vector<PlanStep> steps_of(const Plan& plan) {
  std::vector<PlanStep> steps;
  for (std::size_t i = 1; i < plan.path.size(); ++i) {
    if (plan.path[i].action != WaypointAction::kMove) continue;
    steps.push_back({plan.path[i - 1].pose, plan.path[i].pose, locations_of(plan.path[i])});
  }
  return steps;
}

// The bans the physics check would place for a failure in the middle of the plan's moves.
std::vector<StepBan> bans_for_middle_steps(const Plan& plan) {
  const std::vector<PlanStep> steps = steps_of(plan);
  std::vector<StepBan> bans;
  const std::size_t middle = steps.size() / 2;
  for (std::size_t k = middle; k < std::min(steps.size(), middle + 3); ++k) {
    bans.push_back({steps[k].from, steps[k].to, steps[k].fingers, 0.5 * plan.scene.planner.step,
                    std::nullopt});
  }
  return bans;
}

bool any_step_covered(const Plan& plan, const std::vector<StepBan>& bans) {
  for (const PlanStep& step : steps_of(plan)) {
    for (const StepBan& ban : bans) {
      if (ban.covers(plan.scene.planner.weights, step.from, step.to, step.fingers)) return true;
    }
  }
  return false;
}

TEST(StepBan, CoversNearbyStepsWithTheSameFingersOnly) {
  const Eigen::Vector3d weights(1, 1, 1);
  const std::vector<FingerLocation> fingers = {{1, 0.0, 0.0}, {3, 0.0, 0.0}};
  const std::vector<FingerLocation> others = {{1, 0.0, 0.0}, {2, 0.0, 0.0}};
  const StepBan ban{{10, 10, 0}, Pose{10.5, 10, 0}, fingers, 0.25, std::nullopt};
  EXPECT_TRUE(ban.covers(weights, {10, 10, 0}, {10.5, 10, 0}, fingers));
  EXPECT_TRUE(ban.covers(weights, {10.1, 10.1, 0}, {10.6, 10, 0}, fingers));
  EXPECT_FALSE(ban.covers(weights, {10, 10, 0}, {10.5, 10, 0}, others));
  EXPECT_FALSE(ban.covers(weights, {10.3, 10, 0}, {10.8, 10, 0}, fingers));
  EXPECT_FALSE(ban.covers(weights, {10, 10, 0}, {10, 10.5, 0}, fingers));  // another direction
  const StepBan leaving{{10, 10, 0}, std::nullopt, fingers, 0.25, std::nullopt};
  EXPECT_TRUE(leaving.covers(weights, {10, 10, 0}, {10, 10.5, 0}, fingers));
  EXPECT_FALSE(leaving.covers(weights, {11, 10, 0}, {11, 10.5, 0}, fingers));
}

TEST(StepBan, ADirectionBanCoversTheSameMotionInTheObjectsFrameAnywhere) {
  const Eigen::Vector3d weights(1, 1, 1);
  const std::vector<FingerLocation> fingers = {{1, 0.0, 0.0}, {3, 0.0, 0.0}};
  constexpr double kTenDegrees = 10.0 * 3.14159265358979 / 180.0;
  // Along the object's x axis, with the object at theta = 0.
  const StepBan ban{{10, 10, 0}, Pose{10.5, 10, 0}, fingers, 0.25, kTenDegrees};
  EXPECT_TRUE(ban.covers(weights, {40, 20, 0}, {40.5, 20, 0}, fingers));
  // The object turned by 90 degrees: its x axis is the world's y axis.
  EXPECT_TRUE(ban.covers(weights, {40, 20, 1.5707963}, {40, 20.4, 1.5707963}, fingers));
  EXPECT_FALSE(ban.covers(weights, {40, 20, 1.5707963}, {40.4, 20, 1.5707963}, fingers));
  // 20 degrees off, and a turn instead of a slide, are other motions.
  EXPECT_FALSE(ban.covers(weights, {40, 20, 0}, {40.47, 20.17, 0}, fingers));
  EXPECT_FALSE(ban.covers(weights, {40, 20, 0}, {40, 20, 0.5}, fingers));
  const std::vector<FingerLocation> others = {{2, 0.0, 0.0}, {3, 0.0, 0.0}};
  EXPECT_FALSE(ban.covers(weights, {40, 20, 0}, {40.5, 20, 0}, others));
}

TEST(StepBan, MoveCheckerRefusesBannedStepsAndCountsThem) {
  const Scene scene = fast_problem();
  const Plan plan = plan_manipulation(scene);
  ASSERT_TRUE(plan.reached);
  const PlanStep step = steps_of(plan).front();
  const Body body(plan.scene.object);
  const CollisionChecker collision(plan.scene, body);
  mechanics::StabilityEvaluator stability(plan.scene, body);
  MoveChecker mover(plan.scene, body, collision, stability);
  ASSERT_EQ(mover.check(step.from, step.to, step.fingers, {}).stop, MoveStop::kReached);
  mover.ban({step.from, step.to, step.fingers, 0.5 * plan.scene.planner.step, std::nullopt});
  const MoveResult banned = mover.check(step.from, step.to, step.fingers, {});
  EXPECT_EQ(banned.stop, MoveStop::kFailedReplay);
  EXPECT_TRUE(banned.steps.empty());
  EXPECT_EQ(mover.step_outcomes()[StepOutcome::kFailedReplay], 1);
}

TEST(PlanSearch, FirstPlanIsThePlannersPlan) {
  const Scene scene = fast_problem();
  PlanSearch search(scene);
  const Plan first = search.next();
  ASSERT_TRUE(first.reached);
  EXPECT_EQ(plan_digest(first), plan_digest(plan_manipulation(scene)));
}

TEST(PlanSearch, AfterARejectionThePlanAvoidsTheBannedStepsAndStaysValid) {
  const Scene scene = fast_problem();
  PlanSearch search(scene);
  const Plan first = search.next();
  ASSERT_TRUE(first.reached);
  const std::vector<StepBan> bans = bans_for_middle_steps(first);
  ASSERT_FALSE(bans.empty());
  ASSERT_TRUE(any_step_covered(first, bans));
  search.reject(bans);
  const Plan repaired = search.next();
  ASSERT_TRUE(repaired.reached) << repaired.reason;
  EXPECT_FALSE(any_step_covered(repaired, bans));
  EXPECT_NE(plan_digest(repaired), plan_digest(first));
  EXPECT_TRUE(check_plan(repaired).valid) << check_plan(repaired).reason;
  EXPECT_GE(repaired.stats.iterations, first.stats.iterations);
}

TEST(PlanSearch, RepairsAreDeterministic) {
  const Scene scene = fast_problem();
  std::string digests[2];
  for (std::string& digest : digests) {
    PlanSearch search(scene);
    const Plan first = search.next();
    ASSERT_TRUE(first.reached);
    search.reject(bans_for_middle_steps(first));
    digest = plan_digest(search.next());
  }
  EXPECT_EQ(digests[0], digests[1]);
}

TEST(PlanSearch, EachRoundHasTheIterationBudget) {
  // The paper profile: the fast one may connect start and goal before its first iteration.
  Scene scene = testing::short_problem();
  scene.planner.max_iterations = 1;
  scene.goal = {25, 25, 2.5};  // far enough that one iteration cannot reach it
  PlanSearch search(scene);
  const Plan first = search.next();
  EXPECT_FALSE(first.reached);
  EXPECT_EQ(first.reason, "max_iterations");
  EXPECT_EQ(search.iterations(), 1);
  const Plan second = search.next();
  EXPECT_EQ(second.reason, "max_iterations");
  EXPECT_EQ(search.iterations(), 2);
}

}  // namespace
}  // namespace graspless::planner
