#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "graspless/model/body.hpp"
#include "graspless/model/convex_polyhedron.hpp"
#include "graspless/model/scene.hpp"

namespace graspless::sim {

// Mass properties and collision geometry of the object for Bullet, whose bodies have their origin
// at the centre of mass and their axes along the principal axes of inertia.
struct ObjectGeometry {
  // Pose of the Bullet body frame (centre of mass, principal axes) in the object frame of the
  // project.
  Eigen::Isometry3d body_in_object = Eigen::Isometry3d::Identity();
  Eigen::Vector3d principal_inertia = Eigen::Vector3d::Zero();
  // Prisms and polyhedra: hull vertices in the body frame, shrunk by `hull_margin` so that the
  // margin Bullet adds around a convex hull puts every face back where it belongs.
  std::vector<Eigen::Vector3d> hull_points_in_body;
  double hull_margin = 0.0;
};

ObjectGeometry object_geometry(const ObjectSpec& spec, const Body& body);

// A hull's corners moved inwards by `margin`, the margin Bullet adds back around a convex hull
// shape, so that its faces stand where the hull's do.
struct ShrunkHull {
  std::vector<Eigen::Vector3d> points;
  double margin = 0.0;
};
ShrunkHull shrunk_hull(const ConvexPolyhedron& hull);

// Second moments of a polygon's area about the origin: (integral x^2, integral y^2, integral xy).
Eigen::Vector3d polygon_second_moments(const std::vector<Eigen::Vector2d>& polygon);
// The polygon with every edge moved inwards by `offset` (convex, counter-clockwise input).
std::vector<Eigen::Vector2d> shrink_polygon(const std::vector<Eigen::Vector2d>& polygon,
                                            double offset);

}  // namespace graspless::sim
