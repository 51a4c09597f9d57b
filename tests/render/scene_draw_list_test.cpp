#include "graspless/render/scene_draw_list.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "graspless/model/body.hpp"
#include "graspless/model/obstacle.hpp"
#include "graspless/model/plan.hpp"
#include "graspless/model/scene.hpp"
#include "graspless/render/renderer.hpp"

namespace graspless::render {
namespace {

// The default scene (a 5 x 5 x 10 box on a 100 x 100 field) with one obstacle and a plan of a
// start and one move, pushed by a position finger on face 1 (-x) and a force finger on face 0 (+x).
Plan two_waypoint_plan() {
  Plan plan;
  plan.scene.obstacles.push_back({.center = {60.0, 60.0}, .size = {10.0, 4.0, 6.0}, .yaw = 0.5});
  const std::vector<PlannedFinger> fingers{
      {{.face = 1, .u = 0.0, .v = 0.0}, {.mode = ControlMode::kPosition, .normal_force = 0.0}},
      {{.face = 0, .u = 0.0, .v = 0.0}, {.mode = ControlMode::kForce, .normal_force = 5.0}}};
  plan.path.emplace_back(WaypointAction::kStart, Pose{20.0, 30.0, 0.0}, fingers, std::nullopt);
  plan.path.emplace_back(WaypointAction::kMove, Pose{40.0, 30.0, 0.0}, fingers, 1.0);
  return plan;
}

TEST(SceneDrawList, HoldsFloorObstaclesGoalObjectFingersAndPath) {
  const Plan plan = two_waypoint_plan();
  const Body body(plan.scene.object);
  const SceneStyle style;
  const DrawList list = plan_waypoint_draw_list(plan, body, 1, style);
  ASSERT_TRUE(list.floor.has_value());
  EXPECT_EQ(list.floor->size, plan.scene.field);
  EXPECT_DOUBLE_EQ(list.floor->grid_spacing, 10.0);
  ASSERT_EQ(list.boxes.size(), 3U);  // obstacle, goal ghost, object
  EXPECT_TRUE(list.boxes[1].color.translucent());
  const Box& object = list.boxes[2];
  EXPECT_TRUE(object.pose.translation().isApprox(Eigen::Vector3d(40.0, 30.0, 5.0)));
  EXPECT_TRUE(object.half_extents.isApprox(Eigen::Vector3d(2.5, 2.5, 5.0)));
  ASSERT_EQ(list.spheres.size(), 2U);
  // Face 1 is -x: the sphere sits radius 1 outside the face centre (-2.5, 0, 5).
  EXPECT_TRUE(list.spheres[0].center.isApprox(Eigen::Vector3d(36.5, 30.0, 5.0)));
  EXPECT_EQ(list.spheres[0].color, style.position_finger);
  EXPECT_TRUE(list.spheres[1].center.isApprox(Eigen::Vector3d(43.5, 30.0, 5.0)));
  EXPECT_EQ(list.spheres[1].color, style.force_finger);
  ASSERT_EQ(list.polylines.size(), 1U);
  EXPECT_EQ(list.polylines[0].points.size(), 2U);
  EXPECT_THROW(plan_waypoint_draw_list(plan, body, 2, style), std::out_of_range);
}

TEST(SceneDrawList, PrismObjectsBecomePrisms) {
  Plan plan = two_waypoint_plan();
  plan.scene.object.shape = ShapeKind::kPrism;
  plan.scene.object.polygon = {{-3.0, -2.0}, {3.0, -2.0}, {0.0, 4.0}};
  plan.scene.object.height = 4.0;
  for (Waypoint& waypoint : plan.path) {
    waypoint.fingers.clear();
  }
  const Body body(plan.scene.object);
  const DrawList list = plan_waypoint_draw_list(plan, body, 0);
  ASSERT_EQ(list.prisms.size(), 2U);  // goal ghost and object
  EXPECT_EQ(list.prisms[1].footprint.size(), 3U);
  EXPECT_DOUBLE_EQ(list.prisms[1].height, 4.0);
}

TEST(SceneDrawList, PolyhedronObjectsBecomeConvexSolids) {
  Plan plan = two_waypoint_plan();
  plan.scene.object.shape = ShapeKind::kPolyhedron;
  plan.scene.object.vertices = {{-3, -2, 0}, {3, -2, 0},  {3, 2, 0},
                                {-3, 2, 0},  {-3, -2, 3}, {-3, 2, 3}};  // a wedge
  for (Waypoint& waypoint : plan.path) {
    waypoint.fingers.clear();
  }
  const Body body(plan.scene.object);
  const DrawList list = plan_waypoint_draw_list(plan, body, 0);
  EXPECT_TRUE(list.prisms.empty());
  ASSERT_EQ(list.solids.size(), 2U);  // goal ghost and object
  ASSERT_EQ(list.solids[1].faces.size(), 5U);
  EXPECT_EQ(list.solids[1].faces[0].size(), 4U);  // the slope
  EXPECT_EQ(list.solids[1].faces[1].size(), 3U);  // the +y side
}

// A polyhedral obstacle is drawn from its faces in the world frame, where a top view shows it.
TEST(SceneDrawList, PolyhedralObstaclesBecomeConvexSolidsWhereTheyStand) {
  Plan plan = two_waypoint_plan();
  plan.scene.obstacles.clear();
  Obstacle ramp;
  ramp.center = {70.0, 30.0};
  ramp.yaw = 0.3;
  ramp.vertices = {{0, -4, 0}, {6, -4, 0}, {6, 4, 0}, {0, 4, 0}, {6, -4, 5}, {6, 4, 5}};
  plan.scene.obstacles.push_back(ramp);
  const Body body(plan.scene.object);
  const SceneStyle style;
  const DrawList list = plan_waypoint_draw_list(plan, body, 0, style);
  ASSERT_EQ(list.solids.size(), 1U);
  ASSERT_EQ(list.solids[0].faces.size(), 5U);
  for (const auto& face : list.solids[0].faces) {
    for (const Eigen::Vector3d& corner : face) {
      EXPECT_LT((corner.head<2>() - ramp.center).norm(), std::hypot(6.0, 4.0) + 1e-9);
      EXPECT_GE(corner.z(), -1e-12);
      EXPECT_LE(corner.z(), 5.0 + 1e-12);
    }
  }
  const Camera camera = top_view(plan.scene.field.x(), plan.scene.field.y());
  Renderer renderer(RenderSettings{.width = 400, .height = 400});
  const Image image = renderer.render(list, camera);
  const Eigen::Vector3d on_slope = obstacle_frame(ramp) * Eigen::Vector3d(3.0, 0.0, 2.5);
  const Eigen::Vector2d at = camera.project(on_slope, 400, 400).pixel;
  const Rgba8 seen = image.pixel(static_cast<int>(at.x()), static_cast<int>(at.y()));
  const Eigen::Vector3d floor_point(85.0, 85.0, 0.0);
  const Eigen::Vector2d away = camera.project(floor_point, 400, 400).pixel;
  const Rgba8 floor = image.pixel(static_cast<int>(away.x()), static_cast<int>(away.y()));
  // Lit grey-blue (the obstacle colour), not the floor's colour.
  EXPECT_GT(std::abs(static_cast<int>(seen.r) - static_cast<int>(floor.r)) +
                std::abs(static_cast<int>(seen.b) - static_cast<int>(floor.b)),
            40);
  EXPECT_GT(static_cast<int>(seen.b), static_cast<int>(seen.r));
}

TEST(SceneDrawList, RenderedFingersShowTheirModeColours) {
  const Plan plan = two_waypoint_plan();
  const Body body(plan.scene.object);
  const SceneStyle style;
  const DrawList list = plan_waypoint_draw_list(plan, body, 1, style);
  const Camera camera = top_view(plan.scene.field.x(), plan.scene.field.y());
  Renderer renderer(RenderSettings{.width = 400, .height = 400});
  const Image image = renderer.render(list, camera);
  const auto pixel_above = [&](const Eigen::Vector3d& center) {
    const Eigen::Vector2d at = camera.project(center + Eigen::Vector3d(0, 0, 1), 400, 400).pixel;
    return image.pixel(static_cast<int>(at.x()), static_cast<int>(at.y()));
  };
  const Rgba8 position = pixel_above(list.spheres[0].center);
  const Rgba8 force = pixel_above(list.spheres[1].center);
  EXPECT_GT(position.b, position.r + 60);
  EXPECT_GT(force.r, force.b + 60);
  // Every waypoint is inside the perspective camera's view.
  const Camera perspective = plan_camera(plan, body, 16.0 / 9.0);
  for (const Eigen::Vector3d& point : plan_points_of_interest(plan, body)) {
    EXPECT_TRUE(perspective.project(point, 1280, 720).visible);
  }
}

}  // namespace
}  // namespace graspless::render
