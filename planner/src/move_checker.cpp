#include "graspless/planner/move_checker.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace graspless::planner {

Waypoint move_waypoint(std::span<const FingerLocation> fingers, const MoveStep& step) {
  Waypoint waypoint{WaypointAction::kMove, step.pose, {}, step.z};
  for (std::size_t i = 0; i < fingers.size(); ++i) {
    PlannedFinger finger{fingers[i], step.controls[i]};
    if (step.forces) finger.force_range = {step.forces->lowest[i], step.forces->highest[i]};
    waypoint.fingers.push_back(finger);
  }
  if (step.forces) waypoint.force_margin = step.forces->margin;
  return waypoint;
}

const char* to_string(MoveStop stop) {
  switch (stop) {
    case MoveStop::kReached:
      return "reached";
    case MoveStop::kObjectCollision:
      return "object collision";
    case MoveStop::kFingerCollision:
      return "finger collision";
    case MoveStop::kUnstable:
      return "unstable";
    case MoveStop::kFailedReplay:
      return "failed in a replay";
  }
  return "?";
}

Eigen::Vector3d step_direction_in_object(const Eigen::Vector3d& weights, const Pose& from,
                                         const Pose& to) {
  const Eigen::Vector3d world = pose_difference(from, to);
  const double c = std::cos(from.theta);
  const double s = std::sin(from.theta);
  const Eigen::Vector3d local(c * world.x() + s * world.y(), -s * world.x() + c * world.y(),
                              world.z());
  return local.cwiseProduct(weights.cwiseSqrt());
}

bool StepBan::covers_nearby(const Eigen::Vector3d& weights, const Pose& step_from,
                            const Pose& step_to,
                            std::span<const FingerLocation> step_fingers) const {
  return std::equal(fingers.begin(), fingers.end(), step_fingers.begin(), step_fingers.end()) &&
         pose_distance(weights, from, step_from) <= radius &&
         (!to || pose_distance(weights, *to, step_to) <= radius);
}

bool StepBan::covers(const Eigen::Vector3d& weights, const Pose& step_from, const Pose& step_to,
                     std::span<const FingerLocation> step_fingers) const {
  if (covers_nearby(weights, step_from, step_to, step_fingers)) return true;
  if (!direction_tolerance || !to) return false;
  if (!std::equal(fingers.begin(), fingers.end(), step_fingers.begin(), step_fingers.end())) {
    return false;
  }
  const Eigen::Vector3d banned = step_direction_in_object(weights, from, *to);
  const Eigen::Vector3d step = step_direction_in_object(weights, step_from, step_to);
  const double norms = banned.norm() * step.norm();
  if (norms == 0.0) return false;
  return std::acos(std::clamp(banned.dot(step) / norms, -1.0, 1.0)) <= *direction_tolerance;
}

bool MoveChecker::banned(const Pose& from, const Pose& to,
                         std::span<const FingerLocation> fingers) const {
  return std::any_of(bans_.begin(), bans_.end(), [&](const StepBan& ban) {
    return ban.covers(scene_->planner.weights, from, to, fingers);
  });
}

bool MoveChecker::banned_nearby(const Pose& from, const Pose& to,
                                std::span<const FingerLocation> fingers) const {
  return std::any_of(bans_.begin(), bans_.end(), [&](const StepBan& ban) {
    return ban.covers_nearby(scene_->planner.weights, from, to, fingers);
  });
}

MoveChecker::MoveChecker(const Scene& scene, const Body& /*body*/,
                         const CollisionChecker& collision,
                         mechanics::StabilityEvaluator& stability)
    : scene_(&scene), collision_(&collision), stability_(&stability) {}

MoveResult MoveChecker::check(const Pose& from, const Pose& to,
                              std::span<const FingerLocation> fingers,
                              std::span<const FingerControl> previous, mechanics::StepZ z) {
  MoveResult result;
  const PlannerParams& params = scene_->planner;
  const double distance = pose_distance(params.weights, from, to);
  result.steps_planned = static_cast<int>(std::ceil(distance / params.step - 1e-12));
  if (result.steps_planned == 0) return result;
  const Eigen::Vector3d step = pose_difference(from, to) / result.steps_planned;
  result.step = step;
  // Most moves stop within a few dozen steps; a tiny step size must not reserve millions.
  result.steps.reserve(static_cast<std::size_t>(std::min(result.steps_planned, 64)));
  Pose current = from;
  std::vector<FingerControl> controls(previous.begin(), previous.end());
  for (int i = 1; i <= result.steps_planned; ++i) {
    const Pose next = i == result.steps_planned ? to : pose_plus(from, step * i);
    if (!collision_->object_free(next)) {
      ++outcomes_[StepOutcome::kObjectCollision];
      result.stop = MoveStop::kObjectCollision;
      return result;
    }
    if (!collision_->fingers_free(next, fingers)) {
      ++outcomes_[StepOutcome::kFingerCollision];
      result.stop = MoveStop::kFingerCollision;
      return result;
    }
    if (banned(current, next, fingers)) {
      ++outcomes_[StepOutcome::kFailedReplay];
      result.stop = MoveStop::kFailedReplay;
      return result;
    }
    const auto started = std::chrono::steady_clock::now();
    mechanics::StabilityResult stability =
        stability_->evaluate_step(current, step, fingers, params.step_z_min(), controls, z);
    step_check_seconds_ +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    ++outcomes_[stability.outcome];
    if (stability.outcome != StepOutcome::kAccepted) {
      result.stop = MoveStop::kUnstable;
      return result;
    }
    controls = stability.controls;
    std::optional<double> step_z;
    if (!stability.z_is_lower_bound) step_z = stability.z;
    result.steps.push_back(
        {next, std::move(stability.controls), step_z, std::move(stability.forces)});
    current = next;
  }
  return result;
}

double MoveChecker::exact_z(const Pose& before, const Eigen::Vector3d& step,
                            std::span<const FingerLocation> fingers,
                            std::span<const FingerControl> controls) {
  return stability_->evaluate_fixed(before, step, fingers, controls);
}

}  // namespace graspless::planner
