// The compliant Coulomb contacts of fingertips and floor corners (sim/src/contact_friction.hpp),
// without Bullet.
#include "contact_friction.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace graspless::sim {
namespace {

constexpr double kMu = 0.7;
const FrictionGains kGains{1000.0, 0.0};

// An object at rest at the origin and a fingertip of radius 1 on its top face (normal +z).
FingertipContact tip_at(const Eigen::Vector3d& contact_point, double normal_force) {
  FingertipContact contact;
  contact.normal = Eigen::Vector3d::UnitZ();
  contact.radius = 1.0;
  contact.finger_center = contact_point + contact.normal;
  contact.normal_force = normal_force;
  return contact;
}

TEST(FingerFriction, SticksWithTheSpringForceBelowTheCone) {
  FingerFriction friction(kGains, kMu);
  const ObjectState object;
  EXPECT_NEAR(friction.force(tip_at({0, 0, 5}, 10.0), object).norm(), 0.0, 1e-12);
  // Moved 1 mm along x: the tie pulls the object after it with stiffness x deflection.
  const Eigen::Vector3d force = friction.force(tip_at({0.001, 0, 5}, 10.0), object);
  EXPECT_NEAR(force.x(), 1.0, 1e-9);
  EXPECT_NEAR(force.y(), 0.0, 1e-12);
  EXPECT_NEAR(force.z(), 0.0, 1e-12);  // never along the normal
}

TEST(FingerFriction, SlidesOnACircularCone) {
  FingerFriction friction(kGains, kMu);
  const ObjectState object;
  friction.force(tip_at({0, 0, 5}, 10.0), object);
  // A diagonal deflection far beyond the cone: |f| is exactly mu N (a circle, not a square).
  const Eigen::Vector3d far(0.05, 0.05, 5);
  const Eigen::Vector3d sliding = friction.force(tip_at(far, 10.0), object);
  EXPECT_NEAR(sliding.norm(), kMu * 10.0, 1e-9);
  EXPECT_NEAR(sliding.x(), sliding.y(), 1e-12);
  // The tie followed the fingertip: a step back relaxes the spring by stiffness x step.
  const Eigen::Vector3d back = far - Eigen::Vector3d(0.001, 0.001, 0);
  const Eigen::Vector3d relaxed = friction.force(tip_at(back, 10.0), object);
  EXPECT_NEAR(relaxed.norm(), kMu * 10.0 - 1000.0 * std::sqrt(2.0) * 0.001, 1e-9);
}

TEST(FingerFriction, NoPressureNoFrictionAndReleaseForgetsTheTie) {
  FingerFriction friction(kGains, kMu);
  const ObjectState object;
  friction.force(tip_at({0, 0, 5}, 10.0), object);
  EXPECT_NEAR(friction.force(tip_at({0.002, 0, 5}, 0.0), object).norm(), 0.0, 1e-12);
  friction.release();
  EXPECT_NEAR(friction.force(tip_at({0.5, 0, 5}, 10.0), object).norm(), 0.0, 1e-12);
}

// A fingertip that holds its place on a turning face does not rub it: its contact point moves
// with the face although the sphere only translates.
TEST(FingerFriction, TurningFaceUnderAStillContactPointIsNoSlip) {
  FingerFriction friction({1000.0, 100.0}, kMu);
  ObjectState object;
  object.angular_velocity = Eigen::Vector3d(0, 0, 0.5);
  FingertipContact contact;
  contact.normal = Eigen::Vector3d::UnitX();  // a side face at x = 2.5
  contact.radius = 1.0;
  contact.finger_center = Eigen::Vector3d(3.5, 0, 2);
  // The centre moves as a point fixed to the object: omega x centre.
  contact.finger_velocity = object.angular_velocity.cross(contact.finger_center);
  contact.normal_force = 10.0;
  EXPECT_NEAR(friction.force(contact, object).norm(), 0.0, 1e-12);
}

TEST(FloorFriction, HoldsUntilMuNThenSlidesWithTheCorner) {
  FloorFriction friction(kGains, 0.5);
  const Eigen::Vector3d still = Eigen::Vector3d::Zero();
  EXPECT_NEAR(friction.force({1, 2, 0}, still, 4.0).norm(), 0.0, 1e-12);
  // Pushed 1 mm along +y: the floor pulls back along -y.
  const Eigen::Vector3d holding = friction.force({1, 2.001, 0}, still, 4.0);
  EXPECT_NEAR(holding.y(), -1.0, 1e-9);
  EXPECT_NEAR(holding.z(), 0.0, 1e-12);
  // Far beyond: exactly mu N against the motion, and the tie moves along with the corner.
  EXPECT_NEAR(friction.force({1, 3, 0}, still, 4.0).y(), -2.0, 1e-9);
  EXPECT_NEAR(friction.force({1, 3.5, 0}, still, 4.0).y(), -2.0, 1e-9);
  EXPECT_NEAR(friction.force({1, 3.499, 0}, still, 4.0).y(), -1.0, 1e-9);
}

TEST(ContactFriction, GainsAreASpringOnTheMass) {
  const FrictionGains gains = friction_gains(0.1, 300.0, 0.7);
  EXPECT_NEAR(gains.stiffness, 0.1 * 300.0 * 300.0, 1e-9);
  EXPECT_NEAR(gains.damping, 2 * 0.7 * 0.1 * 300.0, 1e-9);
}

// The load's resultant and its moments about the footprint's axes, from per-vertex loads.
Eigen::Vector3d resultant_and_moments(const std::vector<Eigen::Vector2d>& footprint,
                                      const std::vector<double>& loads) {
  Eigen::Vector3d total = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < footprint.size(); ++i) {
    total += loads[i] * Eigen::Vector3d(1.0, footprint[i].x(), footprint[i].y());
  }
  return total;
}

TEST(FootprintLoads, APointInsideKeepsTheResultantAndTheMoments) {
  // A regular hexagon: the point falls in one of four fan triangles.
  std::vector<Eigen::Vector2d> hexagon;
  for (int i = 0; i < 6; ++i) {
    hexagon.emplace_back(3 * std::cos(i * kPi / 3), 3 * std::sin(i * kPi / 3));
  }
  for (const Eigen::Vector2d& point :
       {Eigen::Vector2d(0.3, -0.2), Eigen::Vector2d(-2.0, 1.1), Eigen::Vector2d(1.0, 2.4)}) {
    std::vector<double> loads(6, 0.0);
    add_to_footprint_vertices(hexagon, point, 5.0, loads);
    const Eigen::Vector3d expected(5.0, 5.0 * point.x(), 5.0 * point.y());
    EXPECT_NEAR((resultant_and_moments(hexagon, loads) - expected).norm(), 0.0, 1e-12);
    for (const double load : loads) EXPECT_GE(load, 0.0);
  }
}

TEST(FootprintLoads, AVertexOrAnEdgeKeepsTheLoadOnItsOwnVertices) {
  const std::vector<Eigen::Vector2d> square = {{1, 1}, {-1, 1}, {-1, -1}, {1, -1}};
  std::vector<double> loads(4, 0.0);
  add_to_footprint_vertices(square, {-1, -1}, 2.0, loads);
  EXPECT_NEAR(loads[2], 2.0, 1e-12);
  add_to_footprint_vertices(square, {1, 0.5}, 4.0, loads);  // on the edge from vertex 3 to 0
  EXPECT_NEAR(loads[0], 3.0, 1e-12);
  EXPECT_NEAR(loads[3], 1.0, 1e-12);
  EXPECT_NEAR(loads[1], 0.0, 1e-12);
}

TEST(FootprintLoads, APointJustOutsideCountsOnTheNearestEdgeWithTheWholeLoad) {
  const std::vector<Eigen::Vector2d> triangle = {{4, 0}, {-2, 3.464102}, {-2, -3.464102}};
  std::vector<double> loads(3, 0.0);
  add_to_footprint_vertices(triangle, {-2.001, 0.0}, 3.0, loads);
  EXPECT_NEAR(loads[0], 0.0, 1e-3);
  EXPECT_NEAR(loads[1], 1.5, 1e-3);
  EXPECT_NEAR(loads[2], 1.5, 1e-3);
  EXPECT_NEAR(loads[0] + loads[1] + loads[2], 3.0, 1e-12);
}

}  // namespace
}  // namespace graspless::sim
