#include "graspless/model/obstacle.hpp"

#include <string>

namespace graspless {
namespace {

std::vector<Eigen::Vector3d> box_corners(const Eigen::Vector3d& size) {
  std::vector<Eigen::Vector3d> corners;
  for (const double x : {-0.5, 0.5}) {
    for (const double y : {-0.5, 0.5}) {
      for (const double z : {0.0, 1.0}) {
        corners.emplace_back(x * size.x(), y * size.y(), z * size.z());
      }
    }
  }
  return corners;
}

}  // namespace

Eigen::Isometry3d obstacle_frame(const Obstacle& obstacle) {
  return Eigen::Isometry3d(Eigen::Translation3d(obstacle.center.x(), obstacle.center.y(), 0.0) *
                           Eigen::AngleAxisd(obstacle.yaw, Eigen::Vector3d::UnitZ()));
}

Eigen::Isometry3d box_obstacle_pose(const Obstacle& obstacle) {
  return obstacle_frame(obstacle) * Eigen::Translation3d(0.0, 0.0, obstacle.size.z() / 2);
}

ConvexPolyhedron obstacle_hull(const Obstacle& obstacle) {
  // The scene reader has checked the points, so a failure here is a broken invariant's message.
  return obstacle.is_polyhedron()
             ? ConvexPolyhedron::from_points(obstacle.vertices, "obstacle.vertices")
             : ConvexPolyhedron::from_points(box_corners(obstacle.size), "obstacle.size");
}

std::vector<Eigen::Vector3d> obstacle_world_corners(const Obstacle& obstacle) {
  const Eigen::Isometry3d frame = obstacle_frame(obstacle);
  std::vector<Eigen::Vector3d> corners =
      obstacle.is_polyhedron() ? obstacle.vertices : box_corners(obstacle.size);
  for (Eigen::Vector3d& corner : corners) corner = frame * corner;
  return corners;
}

std::vector<std::vector<Eigen::Vector3d>> obstacle_world_faces(const Obstacle& obstacle) {
  const Eigen::Isometry3d frame = obstacle_frame(obstacle);
  const ConvexPolyhedron hull = obstacle_hull(obstacle);
  std::vector<std::vector<Eigen::Vector3d>> faces;
  for (const PolyhedronFace& face : hull.faces()) {
    std::vector<Eigen::Vector3d>& loop = faces.emplace_back();
    for (const int v : face.vertices)
      loop.push_back(frame * hull.vertices()[static_cast<std::size_t>(v)]);
  }
  return faces;
}

}  // namespace graspless
