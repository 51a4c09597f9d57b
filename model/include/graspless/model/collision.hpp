#pragma once

#include <Eigen/Core>
#include <memory>
#include <span>

#include "graspless/model/body.hpp"
#include "graspless/model/pose.hpp"
#include "graspless/model/scene.hpp"

namespace graspless {

// Collision queries of one scene (object vs field and obstacles, finger spheres vs floor,
// obstacles and each other). FCL stays behind this class.
class CollisionChecker {
 public:
  CollisionChecker(const Scene& scene, const Body& body);
  ~CollisionChecker();
  CollisionChecker(CollisionChecker&&) noexcept;
  CollisionChecker& operator=(CollisionChecker&&) noexcept;
  CollisionChecker(const CollisionChecker&) = delete;
  CollisionChecker& operator=(const CollisionChecker&) = delete;

  // The whole footprint lies inside the field [0, W] x [0, H].
  bool object_inside_field(const Pose& pose) const;
  // The object overlaps no obstacle.
  bool object_clear_of_obstacles(const Pose& pose) const;
  bool object_free(const Pose& pose) const {
    return object_inside_field(pose) && object_clear_of_obstacles(pose);
  }
  // A finger sphere (world centre) overlaps no obstacle and is clear of the floor.
  bool sphere_free(const Eigen::Vector3d& world_center) const;
  // Every finger sphere free and no two spheres overlapping.
  bool fingers_free(const Pose& pose, std::span<const FingerLocation> fingers) const;

  // Signed distance between the object and the nearest obstacle (large when there is none).
  double object_obstacle_distance(const Pose& pose) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace graspless
