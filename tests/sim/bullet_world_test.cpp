#include "graspless/sim/bullet_world.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "graspless/model/body.hpp"
#include "test_plans.hpp"

namespace graspless::sim {
namespace {

using test::reference_box_scene;

Eigen::Vector3d world_point(const Pose& pose, const Eigen::Vector3d& object_point) {
  return to_world(pose, object_point);
}

// A dynamic finger low on the box's -x face pushing it along +x with a constant force.
void push_along_x(BulletWorld& world, const Scene& scene, const Body& body, const Pose& pose,
                  double push) {
  const FingerLocation low_center{1, 0.0, -3.0};
  const int finger =
      world.add_finger(world_point(pose, body.sphere_center(low_center, scene.fingers.radius)),
                       FingerBodyMode::kDynamic);
  world.set_pre_tick_hook([finger, push](BulletWorld& w, double) {
    w.apply_finger_force(finger, Eigen::Vector3d(push, 0, 0) - w.finger_mass() * w.gravity());
  });
}

TEST(BulletWorld, BoxRestsOnTheGroundWithItsWeight) {
  const Scene scene = reference_box_scene();
  const Body body(scene.object);
  const Pose pose{30.0, 40.0, 0.3};
  BulletWorld world(scene, body, pose);
  for (int i = 0; i < 1000; ++i) world.step();
  const ObjectState state = world.object_state();
  const Eigen::Vector3d origin = state.object_to_world.translation();
  EXPECT_NEAR(origin.x(), 30.0, 1e-6);
  EXPECT_NEAR(origin.y(), 40.0, 1e-6);
  EXPECT_NEAR(origin.z(), 0.0, 1e-3);
  EXPECT_NEAR((state.object_to_world.linear() - pose_transform(pose).linear()).norm(), 0.0, 1e-6);
  const EnvironmentContact floor = world.environment_contact();
  EXPECT_EQ(floor.points, 4);
  EXPECT_NEAR(floor.normal_force, 9.8, 1e-6);
  EXPECT_NEAR(world.time(), 1.0, 1e-12);
}

TEST(BulletWorld, PrismRestsFlatWithItsFrameOnTheFloor) {
  Scene scene = reference_box_scene();
  scene.object.shape = ShapeKind::kPrism;
  scene.object.height = 6.0;
  scene.object.mass = 2.0;
  // A regular hexagon of circumradius 3, counter-clockwise, centroid at the origin.
  for (int i = 0; i < 6; ++i) {
    const double a = kPi / 3 * i + 0.2;
    scene.object.polygon.emplace_back(3 * std::cos(a), 3 * std::sin(a));
  }
  const Body body(scene.object);
  const Pose pose{50.0, 50.0, -0.7};
  BulletWorld world(scene, body, pose);
  // Six footprint vertices, more than one Bullet manifold keeps: each still carries its part at
  // every step, so the floor holds the weight without the dips a swapped point would cause.
  for (int i = 0; i < 100; ++i) world.step();
  for (int i = 100; i < 1000; ++i) {
    world.step();
    const EnvironmentContact floor = world.environment_contact();
    ASSERT_EQ(floor.points, 6) << "at step " << i;
    ASSERT_NEAR(floor.normal_force, 2.0 * 9.8, 1e-3) << "at step " << i;
  }
  const ObjectState state = world.object_state();
  EXPECT_NEAR((state.object_to_world.translation() - Eigen::Vector3d(50, 50, 0)).norm(), 0.0, 2e-3);
  EXPECT_NEAR(state.center_of_mass.z(), 3.0, 2e-3);
  EXPECT_NEAR((state.object_to_world.linear() - pose_transform(pose).linear()).norm(), 0.0, 1e-4);
}

// The reference box given by its eight corners, pushed low on its -x face by a finger moving at
// a steady 0.2 per second: once sliding, the pusher reads the floor's friction mu m g at every
// step. Bullet's own hull-box contact switched between one distance point and face clipping from
// step to step here, and the pusher's force jumped with it.
TEST(BulletWorld, AHullBlockPushedSteadilyLoadsItsPusherSteadily) {
  Scene scene = reference_box_scene();
  scene.object.shape = ShapeKind::kPolyhedron;
  for (const double z : {0.0, 10.0}) {
    for (const double x : {-2.5, 2.5}) {
      for (const double y : {-2.5, 2.5}) scene.object.vertices.emplace_back(x, y, z);
    }
  }
  const Body body(scene.object);
  BulletWorld world(scene, body, Pose{20.0, 20.0, 0.0});
  const double speed = 0.2;
  const Eigen::Vector3d start(20.0 - 2.5 - scene.fingers.radius - 0.01, 20.0, 2.0);
  const int finger = world.add_finger(start, FingerBodyMode::kKinematic);
  world.set_pre_tick_hook([finger, start, speed](BulletWorld& w, double dt) {
    w.set_finger_center(finger, start + Eigen::Vector3d(speed * (w.time() + dt), 0, 0));
  });
  while (world.time() < 1.0) world.step();
  for (int i = 0; i < 1000; ++i) {
    world.step();
    ASSERT_NEAR(world.finger_contact(finger).normal_force, 0.5 * 9.8, 0.05 * 4.9)
        << "at t = " << world.time();
    ASSERT_EQ(world.environment_contact().points, 4) << "at t = " << world.time();
  }
  EXPECT_NEAR(world.object_state().linear_velocity.x(), speed, 1e-3);
}

TEST(BulletWorld, PrismStandsOnEveryFootprintVertex) {
  Scene scene = reference_box_scene();
  scene.object.shape = ShapeKind::kPrism;
  scene.object.height = 5.0;
  scene.object.polygon = {{4.0, 0.0}, {-2.0, 3.464102}, {-2.0, -3.464102}};
  const Body body(scene.object);
  BulletWorld world(scene, body, Pose{40.0, 30.0, 0.4});
  for (int i = 0; i < 100; ++i) world.step();  // the first contacts settle
  for (int i = 100; i < 1000; ++i) {
    world.step();
    const EnvironmentContact floor = world.environment_contact();
    ASSERT_EQ(floor.vertex_loads.size(), 3u);
    for (const double load : floor.vertex_loads) {
      ASSERT_NEAR(load, 9.8 / 3, 0.01) << "at step " << i;
    }
  }
  EXPECT_NEAR(world.environment_contact().normal_force, 9.8, 1e-6);
  const ObjectState state = world.object_state();
  EXPECT_NEAR(state.object_to_world.translation().z(), 0.0, 2e-3);
  EXPECT_NEAR((state.object_to_world.linear() - pose_transform(Pose{0, 0, 0.4}).linear()).norm(),
              0.0, 1e-4);
}

// A polyhedron, the 6 x 4 wedge 3 high at x = -3, rests on its base with its frame on the floor;
// the floor presses where its centre of mass is, a third of the way from the high end (x = -1).
TEST(BulletWorld, PolyhedronRestsOnItsBaseUnderItsCentreOfMass) {
  Scene scene = reference_box_scene();
  scene.object.shape = ShapeKind::kPolyhedron;
  scene.object.vertices = {{-3, -2, 0}, {3, -2, 0}, {3, 2, 0}, {-3, 2, 0}, {-3, -2, 3}, {-3, 2, 3}};
  const Body body(scene.object);
  const Pose pose{40.0, 30.0, 0.4};
  BulletWorld world(scene, body, pose);
  for (int i = 0; i < 1000; ++i) world.step();
  const ObjectState state = world.object_state();
  EXPECT_NEAR((state.object_to_world.translation() - Eigen::Vector3d(40, 30, 0)).norm(), 0.0, 2e-3);
  EXPECT_NEAR((state.object_to_world.linear() - pose_transform(pose).linear()).norm(), 0.0, 1e-4);
  EXPECT_NEAR((state.center_of_mass - world_point(pose, {-1, 0, 1})).norm(), 0.0, 2e-3);
  const EnvironmentContact floor = world.environment_contact();
  ASSERT_EQ(floor.vertex_loads.size(), 4u);
  double total = 0.0;
  Eigen::Vector2d moment = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < 4; ++i) {
    total += floor.vertex_loads[i];
    moment += floor.vertex_loads[i] * body.footprint()[i];
  }
  EXPECT_NEAR(total, 9.8, 1e-3);
  EXPECT_NEAR((moment / total - Eigen::Vector2d(-1, 0)).norm(), 0.0, 1e-2);
}

// A box pushed into a polyhedral obstacle (a ramp whose steep face is vertical) stops where that
// face stands: the obstacle's hull keeps its faces exact despite Bullet's margin.
TEST(BulletWorld, APolyhedralObstacleStopsTheObjectAtItsFace) {
  Scene scene = reference_box_scene();
  Obstacle ramp;
  ramp.center = {24.0, 20.0};
  ramp.vertices = {{0, -10, 0}, {0, 10, 0}, {0, -10, 8}, {0, 10, 8}, {4, -10, 0}, {4, 10, 0}};
  scene.obstacles.push_back(ramp);
  const Body body(scene.object);
  const Pose pose{20.0, 20.0, 0.0};
  BulletWorld world(scene, body, pose);
  push_along_x(world, scene, body, pose, 8.0);
  while (world.time() < 3.0) world.step();
  const ObjectState state = world.object_state();
  // The box's face at +2.5 rests against the ramp's face at x = 24.
  EXPECT_NEAR(state.object_to_world.translation().x(), 21.5, 3e-3);
  EXPECT_NEAR(state.linear_velocity.norm(), 0.0, 1e-2);
  EXPECT_LT(std::abs(state.object_to_world.translation().y() - 20.0), 1e-2);
}

// A dynamic finger pushing the box with a constant force beyond mu m g: the floor's friction on the
// sliding box is exactly mu_floor m g.
TEST(BulletWorld, FloorFrictionIsTheScenesCoefficient) {
  const Scene scene = reference_box_scene();
  const Body body(scene.object);
  const Pose pose{20.0, 20.0, 0.0};
  BulletWorld world(scene, body, pose);
  push_along_x(world, scene, body, pose, 8.0);
  for (int i = 0; i < 300; ++i) world.step();
  double friction = 0.0;
  const int samples = 200;
  for (int i = 0; i < samples; ++i) {
    world.step();
    friction += world.environment_contact().force_on_object.x();
  }
  EXPECT_NEAR(friction / samples, -0.5 * 9.8, 0.01 * 4.9);
  EXPECT_GT(world.object_state().linear_velocity.x(), 0.1);
}

// A finger pressing on the top with 10 N and pulled sideways by more than 0.7 x 10 slides over the
// box, which the floor holds: the finger's friction is exactly mu_finger N.
TEST(BulletWorld, FingerFrictionIsTheScenesCoefficient) {
  const Scene scene = reference_box_scene();
  const Body body(scene.object);
  const Pose pose{20.0, 20.0, 0.0};
  BulletWorld world(scene, body, pose);
  const FingerLocation top{4, 0.0, 0.0};
  const int finger = world.add_finger(
      world_point(pose, body.sphere_center(top, scene.fingers.radius)), FingerBodyMode::kDynamic);
  world.set_pre_tick_hook([&](BulletWorld& w, double) {
    w.apply_finger_force(finger, Eigen::Vector3d(8.0, 0, -10.0) - w.finger_mass() * w.gravity());
  });
  for (int i = 0; i < 200; ++i) world.step();
  double ratio = 0.0;
  const int samples = 100;
  for (int i = 0; i < samples; ++i) {
    world.step();
    const FingerContact contact = world.finger_contact(finger);
    ratio += contact.tangential_force / contact.normal_force;
  }
  EXPECT_NEAR(ratio / samples, 0.7, 0.01 * 0.7);
  // The floor holds the box (a little creep while the finger lands is allowed).
  EXPECT_NEAR(world.object_state().object_to_world.translation().x(), 20.0, 5e-3);
}

// A top finger pressing with 50 N drags the box with a force that grows by 20 N per second: at
// 80 % of mu (m g + 50) = 29.9 the floor still holds the box, and a little above it the box slides
// against exactly that friction. (Bullet's own floor friction let it creep at 0.011 units per
// second at a third of the limit and broke away only at 1.07 times the limit.)
TEST(BulletWorld, FloorHoldsTheBoxUntilItsFrictionIsUsedUp) {
  Scene scene = reference_box_scene();
  scene.object.size = {10.0, 5.0, 5.0};  // lying, so that the drag on its top does not tip it
  const Body body(scene.object);
  const Pose pose{20.0, 20.0, 0.0};
  BulletWorld world(scene, body, pose);
  const int finger = world.add_finger(
      world_point(pose, body.sphere_center({4, -2.25, 0.67}, scene.fingers.radius)),
      FingerBodyMode::kDynamic);
  const Eigen::Vector3d direction = Eigen::Vector3d(1, 1, 0).normalized();
  double drag = 0.0;
  world.set_pre_tick_hook([&](BulletWorld& w, double dt) {
    drag += 20.0 * dt;
    w.apply_finger_force(
        finger, drag * direction - Eigen::Vector3d(0, 0, 50) - w.finger_mass() * w.gravity());
  });
  const double limit = 0.5 * (9.8 + 50.0);
  while (drag < 0.8 * limit) world.step();
  // Only the contacts' elastic give: a fraction of a thousandth, no creep.
  EXPECT_NEAR(
      (world.object_state().object_to_world.translation() - Eigen::Vector3d(20, 20, 0)).norm(), 0.0,
      1e-3);
  while (drag < 1.05 * limit) world.step();
  EXPECT_GT(world.object_state().linear_velocity.norm(), 0.01);
  EXPECT_NEAR(world.environment_contact().force_on_object.head<2>().norm(), limit, 0.01 * limit);
}

// Two kinematic fingers on adjacent faces push the box diagonally. A rigid friction solver may let
// them hold up part of its weight (Bullet's own did: a third); with compliant fingertip friction
// nothing strains them vertically, so the floor carries it all, its friction is mu m g and the box
// does not turn.
TEST(BulletWorld, FingersOnAdjacentFacesLeaveTheWeightOnTheFloor) {
  const Scene scene = reference_box_scene();
  const Body body(scene.object);
  const Pose pose{30.0, 30.0, 0.0};
  BulletWorld world(scene, body, pose);
  const FingerLocation back{1, -1.5, -3.0};
  const FingerLocation side{3, 1.5, -3.0};
  const Eigen::Vector3d start_back =
      world_point(pose, body.sphere_center(back, scene.fingers.radius));
  const Eigen::Vector3d start_side =
      world_point(pose, body.sphere_center(side, scene.fingers.radius));
  const int a = world.add_finger(start_back, FingerBodyMode::kKinematic);
  const int b = world.add_finger(start_side, FingerBodyMode::kKinematic);
  const Eigen::Vector3d direction = Eigen::Vector3d(2, 1, 0).normalized();
  for (int i = 1; i <= 3000; ++i) {
    const double t = i * world.time_step();
    const double s = t < 1.0 ? t * t / 2 : t - 0.5;  // speed up to 1, then cruise
    world.set_finger_center(a, start_back + s * direction);
    world.set_finger_center(b, start_side + s * direction);
    world.step();
  }
  const EnvironmentContact floor = world.environment_contact();
  EXPECT_NEAR(floor.normal_force, 9.8, 0.01 * 9.8);
  EXPECT_NEAR(floor.force_on_object.head<2>().norm(), 4.9, 0.01 * 4.9);
  EXPECT_NEAR(world.finger_contact(a).force_on_object.z(), 0.0, 0.05);
  const Eigen::Matrix3d r = world.object_state().object_to_world.linear();
  EXPECT_LT(std::abs(std::atan2(r(1, 0), r(0, 0))), 0.05 * kPi / 180);
}

// Runs the constant push of FloorFrictionIsTheScenesCoefficient and returns the box's x after
// `steps` steps, interleaving another world's steps when one is given.
double pushed_x(const Scene& scene, int steps, BulletWorld* other) {
  const Body body(scene.object);
  const Pose pose{20.0, 20.0, 0.0};
  BulletWorld world(scene, body, pose);
  const int finger =
      world.add_finger(world_point(pose, body.sphere_center({1, 0.0, -3.0}, scene.fingers.radius)),
                       FingerBodyMode::kDynamic);
  world.set_pre_tick_hook([&](BulletWorld& w, double) {
    w.apply_finger_force(finger, Eigen::Vector3d(8.0, 0, 0) - w.finger_mass() * w.gravity());
  });
  for (int i = 0; i < steps; ++i) {
    world.step();
    if (other) other->step();
  }
  return world.object_state().object_to_world.translation().x();
}

TEST(BulletWorld, WorldsShareNoState) {
  Scene slippery = reference_box_scene();
  slippery.friction.object_floor = 0.2;
  const double alone = pushed_x(reference_box_scene(), 300, nullptr);
  const Body body(slippery.object);
  BulletWorld other(slippery, body, {60.0, 60.0, 0.0});
  other.add_finger({55.0, 60.0, 2.0}, FingerBodyMode::kDynamic);
  const double interleaved = pushed_x(reference_box_scene(), 300, &other);
  EXPECT_EQ(alone, interleaved);
  EXPECT_GT(pushed_x(slippery, 300, nullptr), alone);
}

TEST(BulletWorld, FingerModesSwitchInPlace) {
  const Scene scene = reference_box_scene();
  const Body body(scene.object);
  BulletWorld world(scene, body, {20.0, 20.0, 0.0});
  const Eigen::Vector3d start(10.0, 10.0, 3.0);
  const int finger = world.add_finger(start, FingerBodyMode::kGhost);
  world.set_finger_center(finger, start + Eigen::Vector3d(0.001, 0, 0));
  world.step();
  EXPECT_NEAR(world.finger_state(finger).velocity.x(), 1.0, 1e-9);
  world.set_finger_mode(finger, FingerBodyMode::kDynamic);
  EXPECT_EQ(world.finger_mode(finger), FingerBodyMode::kDynamic);
  EXPECT_NEAR(world.finger_state(finger).velocity.norm(), 0.0, 1e-12);
  // Without a controller a dynamic finger falls under gravity.
  for (int i = 0; i < 100; ++i) world.step();
  EXPECT_LT(world.finger_state(finger).center.z(), 3.0 - 0.04);
  world.set_finger_mode(finger, FingerBodyMode::kKinematic);
  const double z = world.finger_state(finger).center.z();
  world.step();
  EXPECT_DOUBLE_EQ(world.finger_state(finger).center.z(), z);
  EXPECT_EQ(world.finger_contact(finger).points, 0);
}

}  // namespace
}  // namespace graspless::sim
