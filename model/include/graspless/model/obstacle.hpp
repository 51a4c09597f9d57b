#pragma once

// The geometry of an obstacle, a box or a convex polyhedron, in one description that collision,
// physics and drawing share.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "graspless/model/convex_polyhedron.hpp"
#include "graspless/model/scene.hpp"

namespace graspless {

// From the obstacle's frame (origin on the floor at its centre, turned by its yaw) to the world.
Eigen::Isometry3d obstacle_frame(const Obstacle& obstacle);

// Where a box obstacle's centre is, for shapes centred on their origin (FCL's, Bullet's, the
// renderer's boxes): its frame raised by half its height.
Eigen::Isometry3d box_obstacle_pose(const Obstacle& obstacle);

// Its hull in its own frame: a box's eight corners, or the polyhedron's points.
ConvexPolyhedron obstacle_hull(const Obstacle& obstacle);

// Its corners in the world frame (for extents: views, cameras).
std::vector<Eigen::Vector3d> obstacle_world_corners(const Obstacle& obstacle);

// Its faces in the world frame, each a loop of corners counter-clockwise about its outward
// normal.
std::vector<std::vector<Eigen::Vector3d>> obstacle_world_faces(const Obstacle& obstacle);

}  // namespace graspless
