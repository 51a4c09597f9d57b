#include "graspless/render/scene_draw_list.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "graspless/model/obstacle.hpp"
#include "graspless/model/pose.hpp"

namespace graspless::render {
namespace {

// The 1, 2 or 5 times a power of ten closest above span / 10: grid lines a reader can count.
double nice_grid_spacing(double span) {
  const double raw = span / 10.0;
  const double decade = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double factor : {1.0, 2.0, 5.0}) {
    if (factor * decade >= raw * 0.999) {
      return factor * decade;
    }
  }
  return 10.0 * decade;
}

// Paths float this far above the floor (relative to the field) so they never sink into it.
double path_lift(const Eigen::Vector2d& field) { return 1e-3 * field.maxCoeff(); }

}  // namespace

DrawList scene_backdrop(const Scene& scene, const SceneStyle& style) {
  DrawList list;
  const double span = scene.field.maxCoeff();
  list.floor = Floor{
      .size = scene.field, .grid_spacing = nice_grid_spacing(span), .border_width = 0.012 * span};
  for (const Obstacle& obstacle : scene.obstacles) {
    if (obstacle.is_polyhedron()) {
      list.solids.push_back({.faces = obstacle_world_faces(obstacle), .color = style.obstacle});
      continue;
    }
    list.boxes.push_back({.pose = box_obstacle_pose(obstacle),
                          .half_extents = obstacle.size / 2,
                          .color = style.obstacle});
  }
  if (style.show_goal) {
    add_object(list, scene.object, Body(scene.object), pose_transform(scene.goal),
               style.goal_ghost);
  }
  return list;
}

void add_object(DrawList& list, const ObjectSpec& object, const Body& body,
                const Eigen::Isometry3d& object_to_world, const Color& color) {
  if (object.shape == ShapeKind::kBox) {
    list.boxes.push_back(
        {.pose = object_to_world * Eigen::Translation3d(0.0, 0.0, object.size.z() / 2),
         .half_extents = object.size / 2,
         .color = color});
    return;
  }
  if (object.shape == ShapeKind::kPolyhedron) {
    ConvexSolid solid{.pose = object_to_world, .color = color};
    for (int face = 0; face < body.face_count(); ++face) {
      solid.faces.push_back(body.face_corners(face));
    }
    list.solids.push_back(std::move(solid));
    return;
  }
  list.prisms.push_back({.footprint = object.polygon,
                         .height = object.height,
                         .pose = object_to_world,
                         .color = color});
}

void add_fingers(DrawList& list, const Scene& scene, const Body& body,
                 const Eigen::Isometry3d& object_to_world, std::span<const PlannedFinger> fingers,
                 const SceneStyle& style) {
  const double radius = scene.fingers.radius;
  for (const PlannedFinger& finger : fingers) {
    const Eigen::Vector3d center = object_to_world * body.sphere_center(finger.location, radius);
    const Color& color =
        finger.control.mode == ControlMode::kForce ? style.force_finger : style.position_finger;
    list.spheres.push_back({center, radius, color});
  }
}

Polyline path_polyline(std::span<const Eigen::Vector2d> positions, const Color& color,
                       float width_px) {
  Polyline polyline{.points = {}, .color = color, .width_px = width_px};
  polyline.points.reserve(positions.size());
  for (const Eigen::Vector2d& position : positions) {
    polyline.points.emplace_back(position.x(), position.y(), 0.0);
  }
  return polyline;
}

Polyline planned_path(const Plan& plan, const SceneStyle& style) {
  std::vector<Eigen::Vector2d> positions;
  for (const Waypoint& waypoint : plan.path) {
    positions.emplace_back(waypoint.pose.x, waypoint.pose.y);
  }
  Polyline polyline = path_polyline(positions, style.planned_path, style.path_width_px);
  const double lift = path_lift(plan.scene.field);
  for (Eigen::Vector3d& point : polyline.points) {
    point.z() = lift;
  }
  return polyline;
}

DrawList plan_waypoint_draw_list(const Plan& plan, const Body& body, std::size_t index,
                                 const SceneStyle& style) {
  if (index >= plan.path.size()) {
    throw std::out_of_range("waypoint " + std::to_string(index) + " is past the plan's " +
                            std::to_string(plan.path.size()) + " waypoints");
  }
  DrawList list = scene_backdrop(plan.scene, style);
  list.polylines.push_back(planned_path(plan, style));
  const Waypoint& waypoint = plan.path[index];
  const Eigen::Isometry3d object_to_world = pose_transform(waypoint.pose);
  add_object(list, plan.scene.object, body, object_to_world, style.object);
  add_fingers(list, plan.scene, body, object_to_world, waypoint.fingers, style);
  return list;
}

std::vector<Eigen::Vector3d> plan_points_of_interest(const Plan& plan, const Body& body) {
  std::vector<Eigen::Vector3d> points;
  const double height = body.height();
  const double reach = body.footprint_radius() + 2.0 * plan.scene.fingers.radius;
  for (const Waypoint& waypoint : plan.path) {
    for (const double dx : {-reach, reach}) {
      for (const double dy : {-reach, reach}) {
        points.emplace_back(waypoint.pose.x + dx, waypoint.pose.y + dy, height);
      }
    }
  }
  for (const Obstacle& obstacle : plan.scene.obstacles) {
    const std::vector<Eigen::Vector3d> corners = obstacle_world_corners(obstacle);
    points.insert(points.end(), corners.begin(), corners.end());
  }
  return points;
}

Camera plan_camera(const Plan& plan, const Body& body, double aspect) {
  const std::vector<Eigen::Vector3d> points = plan_points_of_interest(plan, body);
  return frame_task(plan.scene.field.x(), plan.scene.field.y(), points, aspect);
}

}  // namespace graspless::render
