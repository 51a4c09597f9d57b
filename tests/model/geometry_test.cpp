#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "graspless/model/body.hpp"
#include "graspless/model/candidates.hpp"
#include "graspless/model/collision.hpp"
#include "graspless/model/pose.hpp"

namespace graspless {
namespace {

void expect_vector(const Eigen::Vector3d& actual, const Eigen::Vector3d& expected) {
  EXPECT_NEAR((actual - expected).norm(), 0.0, 1e-12) << actual.transpose();
}

TEST(BoxFaces, FollowTheSpecConventions) {
  const Body body(ObjectSpec{});  // 5 x 5 x 10
  ASSERT_EQ(body.face_count(), 6);
  expect_vector(body.face(0).normal, {1, 0, 0});
  expect_vector(body.face(1).normal, {-1, 0, 0});
  expect_vector(body.face(2).normal, {0, 1, 0});
  expect_vector(body.face(3).normal, {0, -1, 0});
  expect_vector(body.face(4).normal, {0, 0, 1});
  expect_vector(body.face(5).normal, {0, 0, -1});
  expect_vector(body.face(1).center, {-2.5, 0, 5});
  expect_vector(body.face(4).center, {0, 0, 10});
  for (const Face& face : body.faces()) {
    expect_vector(face.t1.cross(face.t2), face.normal);
    if (std::abs(face.normal.z()) < 0.5) {
      expect_vector(face.t1, Eigen::Vector3d::UnitZ().cross(face.normal));
      expect_vector(face.t2, Eigen::Vector3d::UnitZ());
    }
  }
  expect_vector(body.face(4).t1, {1, 0, 0});
  expect_vector(body.face(5).t2, {0, -1, 0});
  EXPECT_EQ(body.top_face(), 4);
  EXPECT_EQ(body.bottom_face(), 5);
  EXPECT_NEAR(body.footprint_radius(), std::hypot(2.5, 2.5), 1e-12);
}

TEST(BoxFaces, LocationPointsAndSphereCentres) {
  const Body body(ObjectSpec{});
  // Face 1 (-x): t1 = z x (-x) = -y, so u = 1.5 lies at y = -1.5.
  expect_vector(body.location_point({1, 1.5, -3}), {-2.5, -1.5, 2});
  expect_vector(body.sphere_center({1, 1.5, -3}, 1.0), {-3.5, -1.5, 2});
  expect_vector(body.sphere_center({4, 1, 2}, 1.0), {1, 2, 11});
}

TEST(PrismFaces, SidesFollowEdgeOrder) {
  ObjectSpec spec;
  spec.shape = ShapeKind::kPrism;
  // Triangle with its centroid at the origin.
  spec.polygon = {{-2, -1}, {4, -1}, {-2, 2}};
  spec.height = 3;
  const Body body(spec);
  ASSERT_EQ(body.face_count(), 5);
  EXPECT_EQ(body.top_face(), 3);
  EXPECT_EQ(body.bottom_face(), 4);
  expect_vector(body.face(0).normal, {0, -1, 0});  // edge 0 runs along +x
  expect_vector(body.face(0).t1, {1, 0, 0});
  expect_vector(body.face(0).center, {1, -1, 1.5});
  expect_vector(body.face(2).normal, {-1, 0, 0});
  for (const Face& face : body.faces()) expect_vector(face.t1.cross(face.t2), face.normal);
}

TEST(Usability, MarginsFloorAndBottom) {
  const Body body(ObjectSpec{});
  const FingerSpec fingers;  // radius 1, margin 0.5
  EXPECT_TRUE(body.location_on_usable_area({1, 0, -3}, fingers));
  EXPECT_TRUE(body.location_on_usable_area({1, 2.0, 4.5}, fingers));  // exactly at the margin
  EXPECT_FALSE(body.location_on_usable_area({1, 2.1, 0}, fingers));   // within 0.5 of an edge
  EXPECT_FALSE(body.location_on_usable_area({1, 0, -4.2}, fingers));  // sphere into the floor
  EXPECT_TRUE(body.location_on_usable_area({1, 0, -4.0}, fingers));   // sphere touches the floor
  EXPECT_FALSE(body.location_on_usable_area({5, 0, 0}, fingers));     // bottom face
  EXPECT_FALSE(body.location_on_usable_area({6, 0, 0}, fingers));     // no such face
  const UvBox side = body.usable_box(1, fingers);
  EXPECT_DOUBLE_EQ(side.lo.y(), -4.0);
  EXPECT_DOUBLE_EQ(side.hi.y(), 4.5);
  EXPECT_TRUE(body.usable_box(5, fingers).empty());
}

TEST(Halton, FirstPoints) {
  EXPECT_DOUBLE_EQ(halton_point(1).x(), 0.5);
  EXPECT_NEAR(halton_point(1).y(), 1.0 / 3, 1e-15);
  EXPECT_DOUBLE_EQ(halton_point(2).x(), 0.25);
  EXPECT_NEAR(halton_point(2).y(), 2.0 / 3, 1e-15);
  EXPECT_DOUBLE_EQ(halton_point(3).x(), 0.75);
  EXPECT_NEAR(halton_point(3).y(), 1.0 / 9, 1e-15);
}

TEST(Candidates, GrowNestedAsSquares) {
  const Body body(ObjectSpec{});
  const FingerSpec fingers;
  CandidateSet candidates(body, fingers, 4);
  std::vector<std::vector<FingerLocation>> before;
  for (int face = 0; face < 5; ++face) {
    EXPECT_EQ(candidates.on_face(face).size(), 4u) << face;
    before.push_back(candidates.on_face(face));
  }
  EXPECT_TRUE(candidates.on_face(5).empty());
  for (int k = 1; k <= 3; ++k) {
    candidates.add_locations();
    for (int face = 0; face < 5; ++face) {
      const auto& now = candidates.on_face(face);
      ASSERT_EQ(now.size(), static_cast<std::size_t>((k + 2) * (k + 2)));
      for (std::size_t i = 0; i < before[face].size(); ++i) EXPECT_EQ(now[i], before[face][i]);
      for (const auto& location : now) EXPECT_TRUE(body.location_on_usable_area(location, fingers));
      before[face] = now;
    }
  }
  EXPECT_DOUBLE_EQ(candidates.mean_per_face(), 25.0);
}

TEST(Pose, WrapAndDifference) {
  EXPECT_NEAR(wrap_angle(3 * kPi / 2), -kPi / 2, 1e-12);
  EXPECT_NEAR(wrap_angle(-kPi), kPi, 1e-12);  // (-pi, pi]
  EXPECT_NEAR(pose_difference({0, 0, 3.0}, {0, 0, -3.0}).z(), 2 * kPi - 6.0, 1e-12);
  const Eigen::Vector3d world = to_world({10, 20, kPi / 2}, {1, 0, 3});
  EXPECT_NEAR((world - Eigen::Vector3d(10, 21, 3)).norm(), 0.0, 1e-12);
}

class CollisionTest : public ::testing::Test {
 protected:
  CollisionTest() { scene_.obstacles.push_back({{50, 35}, {40, 5, 10}, 0.0}); }
  Scene scene_;
  Body body_{scene_.object};
};

TEST_F(CollisionTest, ObjectAgainstFieldAndObstacle) {
  const CollisionChecker collision(scene_, body_);
  EXPECT_TRUE(collision.object_free({50, 10, 0}));
  EXPECT_FALSE(collision.object_free({50, 35, 0}));
  EXPECT_FALSE(collision.object_free({50, 30.1, 0}));  // overlaps the obstacle by 0.1
  EXPECT_TRUE(collision.object_free({50, 29.9, 0}));
  EXPECT_FALSE(collision.object_free({50, 30.2, kPi / 4}));  // the rotated corner reaches in
  EXPECT_FALSE(collision.object_inside_field({1, 50, 0}));
  EXPECT_TRUE(collision.object_inside_field({2.5, 50, 0}));
  EXPECT_NEAR(collision.object_obstacle_distance({50, 20, 0}), 10.0, 1e-6);
}

TEST_F(CollisionTest, FingerSpheres) {
  const CollisionChecker collision(scene_, body_);
  const std::vector<FingerLocation> pushers{{1, -1.5, -3}, {1, 1.5, -3}};
  EXPECT_TRUE(collision.fingers_free({50, 10, 0}, pushers));
  // Spheres 1 apart on the same face overlap each other.
  const std::vector<FingerLocation> crowded{{1, -0.5, -3}, {1, 0.5, -3}};
  EXPECT_FALSE(collision.fingers_free({50, 10, 0}, crowded));
  // A finger on the +y face of an object just below the obstacle hits it.
  const std::vector<FingerLocation> front{{2, 0, 0}};
  EXPECT_TRUE(collision.fingers_free({50, 20, 0}, front));
  EXPECT_FALSE(collision.fingers_free({50, 29.0, 0}, front));
  EXPECT_FALSE(collision.sphere_free({10, 10, 0.5}));  // below the floor
}

}  // namespace
}  // namespace graspless
