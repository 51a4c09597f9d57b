#include "nearest_poses.hpp"

#include <cmath>

namespace graspless::planner {

NearestPoses::NearestPoses(const Eigen::Vector3d& weights)
    : weights_(weights), root_wx_(std::sqrt(weights.x())), root_wy_(std::sqrt(weights.y())) {}

void NearestPoses::add(const Pose& pose) { poses_.push_back(pose); }

}  // namespace graspless::planner
