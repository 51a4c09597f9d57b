#pragma once

// Thin adapter from the model (scene, body, plan) to the generic DrawList. Lives in the separate
// library `render_scene` so the core renderer does not depend on the model.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <span>
#include <vector>

#include "graspless/model/body.hpp"
#include "graspless/model/plan.hpp"
#include "graspless/model/scene.hpp"
#include "graspless/render/camera.hpp"
#include "graspless/render/draw_list.hpp"

namespace graspless::render {

struct SceneStyle {
  Color object = Color::from_rgb8(222, 178, 84);
  Color obstacle = Color::from_rgb8(108, 114, 128);
  Color goal_ghost = Color::from_rgb8(60, 175, 95, 0.35F);
  Color position_finger = Color::from_rgb8(45, 105, 225);  // position-controlled fingertip
  Color force_finger = Color::from_rgb8(225, 50, 50);      // force-controlled fingertip
  Color planned_path = Color::from_rgb8(35, 95, 205);
  Color simulated_path = Color::from_rgb8(205, 45, 150);
  float path_width_px = 3.0F;
  bool show_goal = true;
};

// Floor (grid every "nice" 1/2/5 x 10^k step near a tenth of the field), obstacles and, when the
// style asks for it, a translucent ghost of the object at the goal.
DrawList scene_backdrop(const Scene& scene, const SceneStyle& style = {});

// The object in the world pose `object_to_world` of its frame (footprint centroid on the floor):
// a box for box objects (faces in the spec order), a prism for prisms, and for a polyhedron a
// convex solid of `body`'s faces (the body of `object`, whose hull is computed once).
void add_object(DrawList& list, const ObjectSpec& object, const Body& body,
                const Eigen::Isometry3d& object_to_world, const Color& color);

// Fingertip spheres at the fingers' locations on the object, coloured by control mode.
void add_fingers(DrawList& list, const Scene& scene, const Body& body,
                 const Eigen::Isometry3d& object_to_world, std::span<const PlannedFinger> fingers,
                 const SceneStyle& style = {});

// A path of object positions (footprint centroids), drawn just above the floor.
Polyline path_polyline(std::span<const Eigen::Vector2d> positions, const Color& color,
                       float width_px = 3.0F);
Polyline planned_path(const Plan& plan, const SceneStyle& style = {});

// One frame of the plan: backdrop, planned path, the object at waypoint `index` with the fingers
// of that waypoint. Throws std::out_of_range for an index past the path.
DrawList plan_waypoint_draw_list(const Plan& plan, const Body& body, std::size_t index,
                                 const SceneStyle& style = {});

// Corners of the object's bounding box at every waypoint and the obstacles' corners: what
// frame_task should keep in view.
std::vector<Eigen::Vector3d> plan_points_of_interest(const Plan& plan, const Body& body);

// frame_task over the field and plan_points_of_interest.
Camera plan_camera(const Plan& plan, const Body& body, double aspect);

}  // namespace graspless::render
