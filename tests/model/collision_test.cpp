// The collision checker's obstacle queries go through an AABB tree. Here they are held to a
// second, independent test written from the geometry: an object standing on the floor overlaps a
// box obstacle exactly when their footprints (convex polygons) overlap, which the separating-axis
// test decides; a sphere overlaps a box when the box's nearest point is closer than the radius.
#include "graspless/model/collision.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "graspless/model/body.hpp"
#include "graspless/model/pose.hpp"
#include "graspless/model/scene.hpp"

namespace graspless {
namespace {

using Polygon = std::vector<Eigen::Vector2d>;

Polygon obstacle_footprint(const Obstacle& o) {
  const Eigen::Rotation2Dd turn(o.yaw);
  Polygon corners;
  for (const auto& [sx, sy] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
    corners.push_back(o.center + turn * Eigen::Vector2d(sx * o.size.x() / 2, sy * o.size.y() / 2));
  }
  return corners;
}

bool separated_along_edges(const Polygon& a, const Polygon& b) {
  for (std::size_t i = 0; i < a.size(); ++i) {
    const Eigen::Vector2d edge = a[(i + 1) % a.size()] - a[i];
    const Eigen::Vector2d axis(-edge.y(), edge.x());
    double a_lo = 1e300, a_hi = -1e300, b_lo = 1e300, b_hi = -1e300;
    for (const auto& p : a) a_lo = std::min(a_lo, p.dot(axis)), a_hi = std::max(a_hi, p.dot(axis));
    for (const auto& p : b) b_lo = std::min(b_lo, p.dot(axis)), b_hi = std::max(b_hi, p.dot(axis));
    if (a_hi < b_lo || b_hi < a_lo) return true;
  }
  return false;
}

bool polygons_overlap(const Polygon& a, const Polygon& b) {
  return !separated_along_edges(a, b) && !separated_along_edges(b, a);
}

// How far the overlap (or the gap) is from a touch: poses this close to one are left out, where
// the two tests may round differently.
double clearance(const Polygon& a, const Polygon& b) {
  double best = 1e300;
  for (const Polygon* p : {&a, &b}) {
    const Polygon& x = *p;
    const Polygon& y = p == &a ? b : a;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const Eigen::Vector2d edge = x[(i + 1) % x.size()] - x[i];
      const Eigen::Vector2d axis = Eigen::Vector2d(-edge.y(), edge.x()).normalized();
      double x_lo = 1e300, x_hi = -1e300, y_lo = 1e300, y_hi = -1e300;
      for (const auto& q : x)
        x_lo = std::min(x_lo, q.dot(axis)), x_hi = std::max(x_hi, q.dot(axis));
      for (const auto& q : y)
        y_lo = std::min(y_lo, q.dot(axis)), y_hi = std::max(y_hi, q.dot(axis));
      best = std::min({best, std::fabs(x_hi - y_lo), std::fabs(y_hi - x_lo)});
    }
  }
  return best;
}

Scene cluttered_scene(int obstacles, std::mt19937& random) {
  Scene scene;
  scene.object.shape = ShapeKind::kBox;
  scene.object.size = {5.0, 3.0, 4.0};
  std::uniform_real_distribution<double> coordinate(2.0, 98.0);
  std::uniform_real_distribution<double> side(0.5, 4.0);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  for (int i = 0; i < obstacles; ++i) {
    scene.obstacles.push_back({{coordinate(random), coordinate(random)},
                               {side(random), side(random), side(random)},
                               angle(random)});
  }
  return scene;
}

TEST(Collision, TheTreeAgreesWithTheSeparatingAxisTestOnRandomPoses) {
  std::mt19937 random(7);
  const Scene scene = cluttered_scene(300, random);
  const Body body(scene.object);
  const CollisionChecker collision(scene, body);
  std::uniform_real_distribution<double> coordinate(0.0, 100.0);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  int hits = 0;
  int compared = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const Pose pose{coordinate(random), coordinate(random), angle(random)};
    Polygon object;
    for (const Eigen::Vector2d& corner : body.footprint()) {
      object.push_back(to_world(pose, {corner.x(), corner.y(), 0.0}).head<2>());
    }
    bool expected = false;
    bool near_touch = false;
    for (const Obstacle& obstacle : scene.obstacles) {
      const Polygon box = obstacle_footprint(obstacle);
      expected = expected || polygons_overlap(object, box);
      near_touch = near_touch || clearance(object, box) < 1e-6;
    }
    if (near_touch) continue;
    ++compared;
    hits += expected ? 1 : 0;
    ASSERT_EQ(collision.object_clear_of_obstacles(pose), !expected)
        << "pose (" << pose.x << ", " << pose.y << ", " << pose.theta << ")";
  }
  EXPECT_GT(hits, 100);
  EXPECT_GT(compared - hits, 100);
}

TEST(Collision, SpheresAgreeWithTheNearestPointOfEveryBox) {
  std::mt19937 random(11);
  const Scene scene = cluttered_scene(300, random);
  const Body body(scene.object);
  const CollisionChecker collision(scene, body);
  std::uniform_real_distribution<double> coordinate(0.0, 100.0);
  std::uniform_real_distribution<double> height(1.0, 6.0);
  const double radius = scene.fingers.radius;
  int hits = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const Eigen::Vector3d center(coordinate(random), coordinate(random), height(random));
    double nearest = 1e300;
    for (const Obstacle& o : scene.obstacles) {
      const Eigen::Vector2d local2 = Eigen::Rotation2Dd(-o.yaw) * (center.head<2>() - o.center);
      const Eigen::Vector3d local(local2.x(), local2.y(), center.z() - o.size.z() / 2);
      const Eigen::Vector3d half = o.size / 2;
      const Eigen::Vector3d closest = local.cwiseMax(-half).cwiseMin(half);
      nearest = std::min(nearest, (local - closest).norm());
    }
    if (std::fabs(nearest - radius) < 1e-6) continue;
    hits += nearest < radius ? 1 : 0;
    ASSERT_EQ(collision.sphere_free(center), nearest >= radius)
        << "centre (" << center.transpose() << ")";
  }
  EXPECT_GT(hits, 100);
}

TEST(Collision, DistanceToTheNearestObstacleIsTheSmallestOverAll) {
  Scene scene;
  scene.object.shape = ShapeKind::kBox;
  scene.object.size = {2.0, 2.0, 2.0};
  scene.obstacles = {{{20.0, 10.0}, {2.0, 2.0, 2.0}, 0.0}, {{10.0, 30.0}, {2.0, 2.0, 2.0}, 0.0}};
  const Body body(scene.object);
  const CollisionChecker collision(scene, body);
  // 10 - 1 - 1 to the first, 20 - 2 to the second.
  EXPECT_NEAR(collision.object_obstacle_distance({10.0, 10.0, 0.0}), 8.0, 1e-6);
  const CollisionChecker empty(Scene{}, body);
  EXPECT_GT(empty.object_obstacle_distance({10.0, 10.0, 0.0}), 1e100);
}

}  // namespace
}  // namespace graspless

namespace graspless {
namespace {

// Each box obstacle of a cluttered scene given as a polyhedron of its eight corners: FCL's convex
// query must agree with its box query, for the object and for finger spheres.
TEST(Collision, ABoxGivenByItsCornersCollidesAsTheBoxDoes) {
  std::mt19937 random(5);
  const Scene boxes = cluttered_scene(100, random);
  Scene corners = boxes;
  for (Obstacle& obstacle : corners.obstacles) {
    const Eigen::Vector3d h = obstacle.size / 2;
    for (const double x : {-h.x(), h.x()}) {
      for (const double y : {-h.y(), h.y()}) {
        for (const double z : {0.0, obstacle.size.z()}) obstacle.vertices.emplace_back(x, y, z);
      }
    }
  }
  const Body body(boxes.object);
  const CollisionChecker box_check(boxes, body);
  const CollisionChecker corner_check(corners, body);
  std::uniform_real_distribution<double> coordinate(0.0, 100.0);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  std::uniform_real_distribution<double> height(1.0, 6.0);
  int hits = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const Pose pose{coordinate(random), coordinate(random), angle(random)};
    if (std::abs(box_check.object_obstacle_distance(pose)) < 1e-6) continue;
    hits += box_check.object_clear_of_obstacles(pose) ? 0 : 1;
    ASSERT_EQ(corner_check.object_clear_of_obstacles(pose),
              box_check.object_clear_of_obstacles(pose))
        << "pose (" << pose.x << ", " << pose.y << ", " << pose.theta << ")";
    const Eigen::Vector3d center(coordinate(random), coordinate(random), height(random));
    ASSERT_EQ(corner_check.sphere_free(center), box_check.sphere_free(center))
        << "centre (" << center.transpose() << ")";
  }
  EXPECT_GT(hits, 100);
}

// A ramp rising along x from the floor to 4 over 4: a finger sphere of radius 1 over the slope,
// inside the ramp's bounding box, is free when it keeps its distance from the slope's plane.
TEST(Collision, ARampBlocksOnlyUnderItsSlope) {
  Scene scene;
  Obstacle ramp;
  ramp.center = {50.0, 50.0};
  ramp.vertices = {{0, -2, 0}, {4, -2, 0}, {4, 2, 0}, {0, 2, 0}, {4, -2, 4}, {4, 2, 4}};
  scene.obstacles.push_back(ramp);
  const Body body(scene.object);
  const CollisionChecker collision(scene, body);
  // Distance to the plane x = z: |x - z| / sqrt(2).
  EXPECT_TRUE(collision.sphere_free({51.0, 50.0, 3.0}));   // 1.41 above the slope
  EXPECT_FALSE(collision.sphere_free({52.0, 50.0, 2.5}));  // 0.35 above it
  EXPECT_FALSE(collision.sphere_free({53.0, 50.0, 1.5}));  // inside
  EXPECT_TRUE(collision.sphere_free({55.2, 50.0, 2.0}));   // 1.2 beyond the vertical back
  // The object (5 x 5 x 10 box) next to the ramp's low edge is clear; overlapping the slope it
  // is not.
  EXPECT_TRUE(collision.object_clear_of_obstacles({47.4, 50.0, 0.0}));
  EXPECT_FALSE(collision.object_clear_of_obstacles({48.0, 50.0, 0.0}));
}

}  // namespace
}  // namespace graspless
