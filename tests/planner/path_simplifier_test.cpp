#include "graspless/planner/path_simplifier.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>
#include <string>

#include "graspless/mechanics/stability.hpp"
#include "graspless/model/body.hpp"
#include "graspless/model/collision.hpp"
#include "graspless/planner/gmrrt.hpp"
#include "graspless/planner/plan_checker.hpp"
#include "test_scenes.hpp"

namespace graspless::planner {
namespace {

// The tools a path simplifier works with, for one scene.
struct Checkers {
  explicit Checkers(const Scene& s)
      : scene(s),
        body(scene.object),
        collision(scene, body),
        stability(scene, body),
        mover(scene, body, collision, stability) {}
  Scene scene;
  Body body;
  CollisionChecker collision;
  mechanics::StabilityEvaluator stability;
  MoveChecker mover;
};

std::vector<PlannedFinger> with_controls(std::span<const FingerLocation> fingers,
                                         std::span<const FingerControl> controls) {
  std::vector<PlannedFinger> planned;
  for (std::size_t i = 0; i < fingers.size(); ++i) planned.push_back({fingers[i], controls[i]});
  return planned;
}

// Appends a checked straight move (it must be connectable all the way), and to `move_steps`
// the step vector of each waypoint's move when given.
void append_move(std::vector<Waypoint>& path, Checkers& checkers, const Pose& to,
                 const std::vector<FingerLocation>& fingers,
                 mechanics::StepZ z = mechanics::StepZ::kExact,
                 std::vector<Eigen::Vector3d>* move_steps = nullptr) {
  std::vector<FingerControl> previous;
  if (path.back().action == WaypointAction::kMove) {
    for (const PlannedFinger& finger : path.back().fingers) previous.push_back(finger.control);
  }
  const MoveResult move = checkers.mover.check(path.back().pose, to, fingers, previous, z);
  ASSERT_EQ(move.stop, MoveStop::kReached);
  if (path.back().action != WaypointAction::kMove) {
    path.back().fingers = with_controls(fingers, move.steps.front().controls);
  }
  for (const MoveStep& step : move.steps) {
    path.push_back(move_waypoint(fingers, step));
    if (move_steps != nullptr) move_steps->push_back(move.step);
  }
}

Plan plan_of(const Scene& scene, std::vector<Waypoint> path) {
  Plan plan;
  plan.reached = true;
  plan.scene = scene;
  plan.scene.start = path.front().pose;
  plan.scene.goal = path.back().pose;
  plan.path = std::move(path);
  return plan;
}

// A pinch across the +y and -y faces carries the box anywhere in free space.
const std::vector<FingerLocation> kPinch{{2, 0, -2}, {3, 0, -2}};
const std::vector<FingerLocation> kOtherPinch{{2, 1, -2}, {3, 1, -2}};

TEST(PathSimplifier, ShortcutsADetourToTheStraightMove) {
  Scene scene;
  Checkers checkers(scene);
  std::vector<Waypoint> path{{WaypointAction::kStart, {20, 20, 0}, {}, std::nullopt}};
  append_move(path, checkers, {26, 26, 0.3}, kPinch);
  append_move(path, checkers, {32, 20, 0.0}, kPinch);
  append_move(path, checkers, {38, 26, -0.2}, kPinch);
  const Eigen::Vector3d& weights = scene.planner.weights;
  const PathMeasure before = measure_path(path, weights);
  Random random(5);
  const std::vector<Waypoint> simplified =
      simplify_path(path, checkers.mover, checkers.collision, random, scene.planner);
  const PathMeasure after = measure_path(simplified, weights);
  const double straight = pose_distance(weights, path.front().pose, path.back().pose);
  EXPECT_LT(after.length, 0.8 * before.length);
  EXPECT_LT(after.length, 1.1 * straight);
  EXPECT_LE(after.rotation, before.rotation);
  EXPECT_EQ(after.regrasps, 0);
  EXPECT_EQ(simplified.back().pose, path.back().pose);
  const PlanCheck check = check_plan(plan_of(scene, simplified));
  EXPECT_TRUE(check.valid) << check.waypoint << ": " << check.reason;
}

// A post the straight move would hit, so the corner stays; the fingers before the regrasp can
// carry the move after it.
TEST(PathSimplifier, DropsARegraspOneFingerSetCanCover) {
  Scene scene;
  scene.obstacles.push_back({{26, 20}, {2, 2, 10}, 0.0});
  Checkers checkers(scene);
  std::vector<Waypoint> path{{WaypointAction::kStart, {20, 20, 0}, {}, std::nullopt}};
  append_move(path, checkers, {26, 30, 0}, kPinch);
  path.push_back({WaypointAction::kRegrasp, path.back().pose, {}, std::nullopt});
  append_move(path, checkers, {32, 20, 0}, kOtherPinch);
  ASSERT_EQ(measure_path(path, scene.planner.weights).regrasps, 1);
  Random random(1);
  SimplifyReport report;
  const std::vector<Waypoint> simplified =
      simplify_path(path, checkers.mover, checkers.collision, random, scene.planner, {}, &report);
  EXPECT_EQ(measure_path(simplified, scene.planner.weights).regrasps, 0);
  EXPECT_EQ(report.regrasps_removed, 1);
  EXPECT_GT(report.step_checks, 0);
  const PlanCheck check = check_plan(plan_of(scene, simplified));
  EXPECT_TRUE(check.valid) << check.waypoint << ": " << check.reason;
}

// An obstacle the straight move would cross: the shortcut is refused and the path stays valid.
TEST(PathSimplifier, KeepsMovesAroundAnObstacle) {
  Scene scene;
  scene.obstacles.push_back({{30, 20}, {4, 4, 10}, 0.0});
  Checkers checkers(scene);
  std::vector<Waypoint> path{{WaypointAction::kStart, {20, 20, 0}, {}, std::nullopt}};
  append_move(path, checkers, {30, 30, 0}, kPinch);
  append_move(path, checkers, {40, 20, 0}, kPinch);
  Random random(3);
  const std::vector<Waypoint> simplified =
      simplify_path(path, checkers.mover, checkers.collision, random, scene.planner);
  const PlanCheck check = check_plan(plan_of(scene, simplified));
  EXPECT_TRUE(check.valid) << check.waypoint << ": " << check.reason;
  const double straight = pose_distance(scene.planner.weights, path.front().pose, path.back().pose);
  EXPECT_GT(measure_path(simplified, scene.planner.weights).length, straight + 1.0);
}

// Moves whose checks only showed z >= z_min get their z when they stay in the path: what an
// exact check reports, and what check-plan recomputes.
TEST(PathSimplifier, ComputesTheZTheStepChecksLeftUnset) {
  Scene scene;
  Checkers checkers(scene);
  const Pose start{20, 20, 0};
  const Pose goal{30, 24, 0.4};
  std::vector<Waypoint> exact{{WaypointAction::kStart, start, {}, std::nullopt}};
  append_move(exact, checkers, goal, kPinch);
  std::vector<Waypoint> bounded{{WaypointAction::kStart, start, {}, std::nullopt}};
  std::vector<Eigen::Vector3d> move_steps{Eigen::Vector3d::Zero()};
  append_move(bounded, checkers, goal, kPinch, mechanics::StepZ::kAtLeastZMin, &move_steps);
  const auto unset = std::count_if(bounded.begin(), bounded.end(), [](const Waypoint& w) {
    return w.action == WaypointAction::kMove && !w.z;
  });
  EXPECT_GT(unset, 10);
  Random random(2);
  EXPECT_THROW(simplify_path(bounded, checkers.mover, checkers.collision, random, scene.planner),
               std::invalid_argument);
  const std::vector<Waypoint> simplified = simplify_path(
      bounded, checkers.mover, checkers.collision, random, scene.planner, {}, nullptr, move_steps);
  ASSERT_EQ(simplified.size(), exact.size());  // a straight move: nothing to shorten
  for (std::size_t i = 1; i < exact.size(); ++i) {
    ASSERT_TRUE(simplified[i].z.has_value()) << "waypoint " << i;
    EXPECT_NEAR(*simplified[i].z, *exact[i].z, 1e-9 * std::max(1.0, *exact[i].z));
  }
  const PlanCheck check = check_plan(plan_of(scene, simplified));
  EXPECT_TRUE(check.valid) << check.waypoint << ": " << check.reason;
}

}  // namespace
}  // namespace graspless::planner
