#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace graspless {

// Planar pose of the object frame in the world: position of the footprint centroid and heading.
struct Pose {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;

  friend bool operator==(const Pose&, const Pose&) = default;
};

inline constexpr double kPi = 3.14159265358979323846;

// Wraps an angle into (-pi, pi].
double wrap_angle(double angle);

// X' - X with the angle difference wrapped into (-pi, pi].
Eigen::Vector3d pose_difference(const Pose& from, const Pose& to);

// The planner's pose metric d: d(a, b) = sqrt(w_x dx^2 + w_y dy^2 + w_theta dtheta^2), with the
// angle difference wrapped. weighted_difference() is the vector whose length is d, so that angles
// between steps weigh rotation as d does.
Eigen::Vector3d weighted_difference(const Eigen::Vector3d& weights, const Pose& from,
                                    const Pose& to);
double pose_distance(const Eigen::Vector3d& weights, const Pose& a, const Pose& b);

// X + s, angle wrapped into (-pi, pi].
Pose pose_plus(const Pose& pose, const Eigen::Vector3d& step);

// Rigid transform object frame -> world frame.
Eigen::Isometry3d pose_transform(const Pose& pose);

// Object-frame point -> world point.
Eigen::Vector3d to_world(const Pose& pose, const Eigen::Vector3d& object_point);

// The same transform with its cosine and sine computed once, for many points at one pose; each
// gives what to_world() gives.
class ObjectToWorld {
 public:
  explicit ObjectToWorld(const Pose& pose);
  Eigen::Vector3d operator()(const Eigen::Vector3d& object_point) const {
    return {x_ + c_ * object_point.x() - s_ * object_point.y(),
            y_ + s_ * object_point.x() + c_ * object_point.y(), object_point.z()};
  }

 private:
  double x_;
  double y_;
  double c_;
  double s_;
};

// World-frame planar vector -> object frame (rotation by -theta).
Eigen::Vector2d world_to_object_direction(const Pose& pose, const Eigen::Vector2d& world_vector);

// The same rotation with its cosine and sine computed once, for many vectors at one pose; each
// gives what world_to_object_direction() gives.
class WorldToObject {
 public:
  explicit WorldToObject(const Pose& pose);
  Eigen::Vector2d operator()(const Eigen::Vector2d& world_vector) const {
    return {c_ * world_vector.x() + s_ * world_vector.y(),
            -s_ * world_vector.x() + c_ * world_vector.y()};
  }

 private:
  double c_;
  double s_;
};

}  // namespace graspless
