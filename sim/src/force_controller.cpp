#include "force_controller.hpp"

#include <algorithm>

namespace graspless::sim {

FaceRelation relate_to_face(const Body& body, int face, double radius, const FingerState& finger,
                            const ObjectState& object) {
  const Face& f = body.face(face);
  FaceRelation relation;
  relation.normal = object.object_to_world.linear() * f.normal;
  const Eigen::Vector3d plane_point = object.object_to_world * f.center;
  relation.gap = (finger.center - plane_point).dot(relation.normal) - radius;
  const Eigen::Vector3d touch_point = finger.center - radius * relation.normal;
  relation.gap_rate = (finger.velocity - object.point_velocity(touch_point)).dot(relation.normal);
  return relation;
}

ForceController::ForceController(const Body& body, double radius, double mass,
                                 const Eigen::Vector3d& gravity, const ForceFingerGains& gains,
                                 double max_normal_force)
    : body_(&body),
      radius_(radius),
      mass_(mass),
      gravity_(gravity),
      tangential_stiffness_(mass * gains.tangential_bandwidth * gains.tangential_bandwidth),
      tangential_damping_(2 * gains.damping_ratio * mass * gains.tangential_bandwidth),
      normal_stiffness_(mass * gains.normal_bandwidth * gains.normal_bandwidth),
      normal_damping_(2 * gains.damping_ratio * mass * gains.normal_bandwidth),
      max_normal_force_(max_normal_force),
      press_depth_(2 * std::max(max_normal_force, 1e-9) / normal_stiffness_) {}

double ForceController::normal_force(const motion::FingerTarget& target,
                                     const FaceRelation& relation) const {
  // Positive values push the finger into the face.
  if (target.phase == motion::FingerPhase::kApproach) {
    const double pd =
        normal_stiffness_ * (relation.gap - target.gap) + normal_damping_ * relation.gap_rate;
    return std::clamp(pd, -max_normal_force_, max_normal_force_);
  }
  const double pd =
      normal_stiffness_ * (relation.gap + press_depth_) + normal_damping_ * relation.gap_rate;
  return std::clamp(pd, 0.0, std::min(target.normal_force, max_normal_force_));
}

Eigen::Vector3d ForceController::force(const motion::FingerTarget& target,
                                       const FingerState& finger, const ObjectState& object) const {
  const FaceRelation relation =
      relate_to_face(*body_, target.finger->location.face, radius_, finger, object);
  const Eigen::Vector3d& n = relation.normal;
  auto tangential = [&](const Eigen::Vector3d& v) -> Eigen::Vector3d { return v - v.dot(n) * n; };
  const Eigen::Vector3d position_error = tangential(target.center - finger.center);
  const Eigen::Vector3d velocity_error = tangential(target.velocity - finger.velocity);
  const Eigen::Vector3d tangential_force =
      tangential_stiffness_ * position_error + tangential_damping_ * velocity_error;
  return -normal_force(target, relation) * n + tangential_force - mass_ * gravity_;
}

}  // namespace graspless::sim
