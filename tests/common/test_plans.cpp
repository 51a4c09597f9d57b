#include "test_plans.hpp"

#include <cmath>

#include "graspless/mechanics/stability.hpp"
#include "graspless/model/body.hpp"

namespace graspless::test {

Scene reference_box_scene() {
  Scene scene;
  scene.object.shape = ShapeKind::kBox;
  scene.object.size = {5.0, 5.0, 10.0};
  scene.object.mass = 1.0;
  scene.fingers.count = 2;
  scene.fingers.radius = 1.0;
  scene.fingers.max_normal_force = 50.0;
  scene.friction.object_floor = 0.5;
  scene.friction.object_finger = 0.7;
  scene.gravity = 9.8;
  scene.field = {100.0, 100.0};
  return scene;
}

namespace {

std::vector<PlannedFinger> evaluate_step(mechanics::StabilityEvaluator& evaluator, const Pose& pose,
                                         const Eigen::Vector3d& step,
                                         const std::vector<FingerLocation>& fingers,
                                         const std::optional<std::vector<ControlMode>>& modes,
                                         double fallback_force, double& z) {
  const mechanics::StabilityResult result =
      modes ? evaluator.evaluate_modes(pose, step, fingers, *modes)
            : evaluator.evaluate_auto(pose, step, fingers);
  z = result.z;
  std::vector<PlannedFinger> planned;
  for (std::size_t i = 0; i < fingers.size(); ++i) {
    FingerControl control;
    if (i < result.controls.size()) control = result.controls[i];
    if (modes) control.mode = (*modes)[i];
    if (!result.feasible() && control.mode == ControlMode::kForce) {
      control.normal_force = fallback_force;
    }
    if (control.mode == ControlMode::kPosition) control.normal_force = 0.0;
    planned.push_back({fingers[i], control});
  }
  return planned;
}

void append_moves(Plan& plan, const std::vector<FingerLocation>& fingers,
                  const Eigen::Vector3d& displacement,
                  const std::optional<std::vector<ControlMode>>& modes, double fallback_force) {
  const Scene& scene = plan.scene;
  const Body body(scene.object);
  mechanics::StabilityEvaluator evaluator(scene, body);
  const Eigen::Vector3d& w = scene.planner.weights;
  const double length = std::sqrt(w.x() * displacement.x() * displacement.x() +
                                  w.y() * displacement.y() * displacement.y() +
                                  w.z() * displacement.z() * displacement.z());
  const int steps = std::max(1, static_cast<int>(std::ceil(length / scene.planner.step - 1e-9)));
  const Eigen::Vector3d step = displacement / steps;
  const Pose start = plan.path.back().pose;
  for (int i = 1; i <= steps; ++i) {
    Waypoint move;
    move.action = WaypointAction::kMove;
    const Pose from = pose_plus(start, (i - 1) * step);
    move.pose = pose_plus(start, i * step);
    double z = 0.0;
    move.fingers = evaluate_step(evaluator, from, step, fingers, modes, fallback_force, z);
    move.z = z;
    // What the planner records beside z, so check-plan and validation see a planner's plan.
    std::vector<FingerControl> controls;
    for (const PlannedFinger& finger : move.fingers) controls.push_back(finger.control);
    const ForceRange range = evaluator.force_range(from, step, fingers, controls);
    if (scene.planner.rules.determinate_forces && range.equilibrium) {
      move.force_margin = range.margin;
      for (std::size_t f = 0; f < move.fingers.size(); ++f) {
        move.fingers[f].force_range = std::array<double, 2>{range.lowest[f], range.highest[f]};
      }
    }
    plan.path.push_back(move);
  }
}

}  // namespace

Plan straight_plan(const Scene& scene, const Pose& start, const Eigen::Vector3d& displacement,
                   const std::vector<FingerLocation>& fingers,
                   const std::optional<std::vector<ControlMode>>& modes, double fallback_force) {
  Plan plan;
  plan.reached = true;
  plan.scene = scene;
  plan.scene.start = start;
  plan.scene.goal = pose_plus(start, displacement);
  Waypoint first;
  first.action = WaypointAction::kStart;
  first.pose = start;
  plan.path.push_back(first);
  append_moves(plan, fingers, displacement, modes, fallback_force);
  // The start waypoint carries the fingers of the first step.
  plan.path.front().fingers = plan.path[1].fingers;
  for (PlannedFinger& finger : plan.path.front().fingers) finger.force_range.reset();
  return plan;
}

void append_regrasp_and_move(Plan& plan, const std::vector<FingerLocation>& fingers,
                             const Eigen::Vector3d& displacement,
                             const std::optional<std::vector<ControlMode>>& modes,
                             double fallback_force) {
  Waypoint regrasp;
  regrasp.action = WaypointAction::kRegrasp;
  regrasp.pose = plan.path.back().pose;
  const std::size_t first_move = plan.path.size() + 1;
  plan.path.push_back(regrasp);
  append_moves(plan, fingers, displacement, modes, fallback_force);
  plan.path[first_move - 1].fingers = plan.path[first_move].fingers;
  for (PlannedFinger& finger : plan.path[first_move - 1].fingers) finger.force_range.reset();
  plan.scene.goal = plan.path.back().pose;
  ++plan.stats.regrasps;
}

}  // namespace graspless::test
