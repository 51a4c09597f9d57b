#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <set>
#include <vector>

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

ObjectSpec polyhedron(std::vector<Eigen::Vector3d> vertices) {
  ObjectSpec spec;
  spec.shape = ShapeKind::kPolyhedron;
  spec.vertices = std::move(vertices);
  return spec;
}

// The 6 x 4 wedge, 3 high at x = -3 and sloping down to the floor at x = 3.
ObjectSpec wedge() {
  return polyhedron({{-3, -2, 0}, {3, -2, 0}, {3, 2, 0}, {-3, 2, 0}, {-3, -2, 3}, {-3, 2, 3}});
}

// A box given as a polyhedron is numbered in the hull's order (by the normals' azimuth, then
// top and bottom), with the same face frames as the box.
TEST(PolyhedronFaces, ABoxIsNumberedByAzimuth) {
  std::vector<Eigen::Vector3d> corners;
  for (double x : {-2.5, 2.5})
    for (double y : {-2.5, 2.5})
      for (double z : {0.0, 10.0}) corners.emplace_back(x, y, z);
  const Body body(polyhedron(corners));
  const Body box(ObjectSpec{});
  ASSERT_EQ(body.face_count(), 6);
  const int box_face_of[] = {0, 2, 1, 3, 4, 5};  // +x, +y, -x, -y, top, bottom
  for (int i = 0; i < 6; ++i) {
    const Face& face = body.face(i);
    const Face& same = box.face(box_face_of[i]);
    expect_vector(face.normal, same.normal);
    expect_vector(face.center, same.center);
    expect_vector(face.t1, same.t1);
    expect_vector(face.t2, same.t2);
  }
  EXPECT_EQ(body.top_face(), 4);
  EXPECT_EQ(body.bottom_face(), 5);
  expect_vector(body.center_of_mass(), {0, 0, 5});
  EXPECT_DOUBLE_EQ(body.height(), 10.0);
  EXPECT_NEAR(body.footprint_radius(), std::hypot(2.5, 2.5), 1e-12);
  EXPECT_NEAR(polygon_area(body.footprint()), 25.0, 1e-12);  // counter-clockwise from above
}

TEST(PolyhedronFaces, AWedgeHasASlopeAndNoTop) {
  const Body body(wedge());
  // +x slope, +y side, -x back, -y side, then the base.
  ASSERT_EQ(body.face_count(), 5);
  const Eigen::Vector3d slope = Eigen::Vector3d(1, 0, 2).normalized();
  expect_vector(body.face(0).normal, slope);
  expect_vector(body.face(0).t1, {0, 1, 0});
  expect_vector(body.face(0).t2, slope.cross(Eigen::Vector3d::UnitY()));
  expect_vector(body.face(2).normal, {-1, 0, 0});
  EXPECT_EQ(body.top_face(), -1);
  EXPECT_EQ(body.bottom_face(), 4);
  expect_vector(body.center_of_mass(), {-1, 0, 1});
  EXPECT_EQ(body.footprint().size(), 4u);
  EXPECT_NEAR(polygon_area(body.footprint()), 24.0, 1e-12);
  FingerSpec fingers;  // radius 1
  fingers.edge_margin = 0.0;
  // On the slope the sphere centre rises by t2.z per unit of v and sits r n_z above the face:
  // the lowest usable v keeps it at least r above the floor (here before the edge does).
  const UvBox on_slope = body.usable_box(0, fingers);
  ASSERT_FALSE(on_slope.empty());
  const double lowest_v = on_slope.lo.y();
  EXPECT_NEAR(body.sphere_center({0, 0.0, lowest_v}, fingers.radius).z(), fingers.radius, 1e-9);
  EXPECT_TRUE(body.location_on_usable_area({0, 0.0, lowest_v + 0.01}, fingers));
  EXPECT_FALSE(body.location_on_usable_area({0, 0.0, lowest_v - 0.01}, fingers));
  EXPECT_FALSE(body.unusable_reason(0).has_value());
  EXPECT_TRUE(body.unusable_reason(4).has_value());
}

// A frustum standing on its small face: its sides lean out over the floor and carry no finger.
TEST(PolyhedronFaces, FacesOverTheFloorAreRefused) {
  const Body body(polyhedron({{-1, -1, 0},
                              {1, -1, 0},
                              {1, 1, 0},
                              {-1, 1, 0},
                              {-3, -3, 2},
                              {3, -3, 2},
                              {3, 3, 2},
                              {-3, 3, 2}}));
  ASSERT_EQ(body.face_count(), 6);
  const FingerSpec fingers;
  for (int side = 0; side < 4; ++side) {
    EXPECT_LT(body.face(side).normal.z(), Body::kOverhangNormalZ);
    ASSERT_TRUE(body.unusable_reason(side).has_value());
    EXPECT_NE(body.unusable_reason(side)->find("hangs over the floor"), std::string::npos);
    EXPECT_TRUE(body.usable_box(side, fingers).empty());
    EXPECT_FALSE(body.location_on_usable_area({side, 0, 0}, fingers));
  }
  EXPECT_TRUE(body.location_on_usable_area({body.top_face(), 0, 0}, fingers));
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

TEST(Pose, WrapAngleIsTheExactRemainderToTheBit) {
  const auto reference = [](double angle) {
    double wrapped = std::remainder(angle, 2 * kPi);
    if (wrapped <= -kPi) wrapped += 2 * kPi;
    return wrapped;
  };
  std::vector<double> angles{0.0,        -0.0,    kPi,      -kPi,   2 * kPi, -2 * kPi, 2.5 * kPi,
                             -2.5 * kPi, 3 * kPi, -3 * kPi, 1e-300, 1e6,     -1e6};
  for (const double edge : {kPi, 2 * kPi, 2.5 * kPi, 3 * kPi}) {
    angles.push_back(std::nextafter(edge, 0.0));
    angles.push_back(std::nextafter(edge, 10.0));
    angles.push_back(-std::nextafter(edge, 0.0));
    angles.push_back(-std::nextafter(edge, 10.0));
  }
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> within(-4 * kPi, 4 * kPi);
  for (int i = 0; i < 100000; ++i) angles.push_back(within(random));
  for (const double angle : angles) {
    const double expected = reference(angle);
    const double actual = wrap_angle(angle);
    EXPECT_EQ(std::memcmp(&expected, &actual, sizeof(double)), 0)
        << std::hexfloat << angle << " -> " << actual << ", remainder gives " << expected;
  }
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

// The wedge (6 x 4, 3 high at x = -3) against the obstacle whose face is at y = 32.5.
TEST_F(CollisionTest, PolyhedronAgainstAnObstacle) {
  scene_.object = wedge();
  const Body body(scene_.object);
  const CollisionChecker collision(scene_, body);
  EXPECT_NEAR(collision.object_obstacle_distance({50, 30, 0}), 0.5, 1e-6);
  EXPECT_TRUE(collision.object_free({50, 30.4, 0}));
  EXPECT_FALSE(collision.object_free({50, 30.6, 0}));
  // Turned a quarter: the 6 long side now spans y, its slope's foot at y + 3.
  EXPECT_NEAR(collision.object_obstacle_distance({50, 29, kPi / 2}), 0.5, 1e-6);
  EXPECT_FALSE(collision.object_free({50, 29.6, kPi / 2}));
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
