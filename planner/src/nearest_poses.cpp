#include "nearest_poses.hpp"

#include <cmath>

namespace graspless::planner {

NearestPoses::NearestPoses(const Eigen::Vector3d& weights, std::size_t index_from)
    : weights_(weights),
      index_from_(index_from),
      roots_{std::sqrt(weights.x()), std::sqrt(weights.y()), std::sqrt(weights.z())},
      turn_(2.0 * kPi * roots_[2]),
      index_(std::make_unique<Index>()) {
  index_->tree = std::make_unique<Tree>(3, index_->scaled);
}

std::array<double, 3> NearestPoses::scaled(const Pose& pose) const {
  return {roots_[0] * pose.x, roots_[1] * pose.y, roots_[2] * wrap_angle(pose.theta)};
}

void NearestPoses::add(const Pose& pose) {
  poses_.push_back(pose);
  const std::array<double, 3> point = scaled(pose);
  index_->scaled.points.push_back(point);
  coordinate_scale_ =
      std::max(coordinate_scale_, std::abs(point[0]) + std::abs(point[1]) + std::abs(point[2]));
}

// nanoflann's dynamic index keeps a logarithmic number of trees, rebuilt as poses join; a batch
// joins in one rebuild.
void NearestPoses::grow_tree() const {
  const std::size_t count = index_->scaled.points.size();
  if (count - index_->indexed < kBatch) return;
  index_->tree->addPoints(static_cast<std::uint32_t>(index_->indexed),
                          static_cast<std::uint32_t>(count - 1));
  index_->indexed = count;
}

}  // namespace graspless::planner
