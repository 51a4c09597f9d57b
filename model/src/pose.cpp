#include "graspless/model/pose.hpp"

#include <cmath>

namespace graspless {

double wrap_angle(double angle) {
  double wrapped = std::remainder(angle, 2 * kPi);  // [-pi, pi]
  if (wrapped <= -kPi) wrapped += 2 * kPi;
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
  const double c = std::cos(pose.theta);
  const double s = std::sin(pose.theta);
  return {pose.x + c * object_point.x() - s * object_point.y(),
          pose.y + s * object_point.x() + c * object_point.y(), object_point.z()};
}

Eigen::Vector2d world_to_object_direction(const Pose& pose, const Eigen::Vector2d& world_vector) {
  const double c = std::cos(pose.theta);
  const double s = std::sin(pose.theta);
  return {c * world_vector.x() + s * world_vector.y(),
          -s * world_vector.x() + c * world_vector.y()};
}

}  // namespace graspless
