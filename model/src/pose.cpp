#include "graspless/model/pose.hpp"

#include <cmath>

namespace graspless {

// std::remainder is exact but slow, and every pose distance wraps an angle (the nearest-neighbour
// scan computes one per tree node). Up to a quarter turn past a full turn the quotient rounds to
// +-1 and the subtraction is exact (Sterbenz), so the fast path gives remainder's result to the
// bit.
double wrap_angle(double angle) {
  constexpr double kTurn = 2 * kPi;
  const double magnitude = std::abs(angle);
  double wrapped = angle;  // [-pi, pi]
  if (magnitude > kPi) {
    wrapped = magnitude < 1.25 * kTurn ? angle - std::copysign(kTurn, angle)
                                       : std::remainder(angle, kTurn);
    if (wrapped == 0.0) wrapped = std::copysign(0.0, angle);  // remainder's zero has x's sign
  }
  if (wrapped <= -kPi) wrapped += kTurn;
  return wrapped;
}

Eigen::Vector3d pose_difference(const Pose& from, const Pose& to) {
  return {to.x - from.x, to.y - from.y, wrap_angle(to.theta - from.theta)};
}

Eigen::Vector3d weighted_difference(const Eigen::Vector3d& weights, const Pose& from,
                                    const Pose& to) {
  return pose_difference(from, to).cwiseProduct(weights.cwiseSqrt());
}

double pose_distance(const Eigen::Vector3d& weights, const Pose& a, const Pose& b) {
  return weighted_difference(weights, a, b).norm();
}

Pose pose_plus(const Pose& pose, const Eigen::Vector3d& step) {
  return {pose.x + step.x(), pose.y + step.y(), wrap_angle(pose.theta + step.z())};
}

Eigen::Isometry3d pose_transform(const Pose& pose) {
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();
  transform.linear() = Eigen::AngleAxisd(pose.theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  transform.translation() = Eigen::Vector3d(pose.x, pose.y, 0.0);
  return transform;
}

Eigen::Vector3d to_world(const Pose& pose, const Eigen::Vector3d& object_point) {
  return ObjectToWorld(pose)(object_point);
}

ObjectToWorld::ObjectToWorld(const Pose& pose)
    : x_(pose.x), y_(pose.y), c_(std::cos(pose.theta)), s_(std::sin(pose.theta)) {}

Eigen::Vector2d world_to_object_direction(const Pose& pose, const Eigen::Vector2d& world_vector) {
  return WorldToObject(pose)(world_vector);
}

WorldToObject::WorldToObject(const Pose& pose)
    : c_(std::cos(pose.theta)), s_(std::sin(pose.theta)) {}

}  // namespace graspless
