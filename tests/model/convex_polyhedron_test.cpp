#include "graspless/model/convex_polyhedron.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "graspless/model/body.hpp"
#include "graspless/model/scene.hpp"

namespace graspless {
namespace {

using Points = std::vector<Eigen::Vector3d>;

// A box of sides 2 x 2 x 2 standing on the floor, with a point inside and a corner twice.
Points cube_points() {
  Points points;
  for (const double x : {-1.0, 1.0}) {
    for (const double y : {-1.0, 1.0}) {
      for (const double z : {0.0, 2.0}) points.emplace_back(x, y, z);
    }
  }
  points.emplace_back(0.2, -0.3, 1.1);
  points.emplace_back(1.0, 1.0, 2.0);
  return points;
}

// A wedge: a 4 x 2 floor rectangle, a 3-high vertical back at x = 0, a slope down to x = 4.
Points wedge_points() { return {{0, 0, 0}, {4, 0, 0}, {4, 2, 0}, {0, 2, 0}, {0, 0, 3}, {0, 2, 3}}; }

// A truncated square pyramid: 4 x 4 at the floor, 2 x 2 at height 2.
Points frustum_points() {
  return {{-2, -2, 0}, {2, -2, 0}, {2, 2, 0}, {-2, 2, 0},
          {-1, -1, 2}, {1, -1, 2}, {1, 1, 2}, {-1, 1, 2}};
}

std::string error_of(const Points& points) {
  try {
    ConvexPolyhedron::from_points(points, "object.vertices");
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

TEST(ConvexPolyhedron, ACubeHasSixSquareFacesAndItsExactMassProperties) {
  const ConvexPolyhedron cube = ConvexPolyhedron::from_points(cube_points(), "cube");
  EXPECT_EQ(cube.vertices().size(), 8u);  // the inner point and the repeated corner are gone
  ASSERT_EQ(cube.faces().size(), 6u);
  for (const PolyhedronFace& face : cube.faces()) {
    EXPECT_EQ(face.vertices.size(), 4u);
    EXPECT_NEAR(face.area, 4.0, 1e-12);
    EXPECT_NEAR(face.normal.dot(face.centroid), face.offset, 1e-12);
  }
  // The documented order: the side faces by the azimuth of their normal, then top, bottom.
  const std::vector<Eigen::Vector3d> normals{Eigen::Vector3d::UnitX(),  Eigen::Vector3d::UnitY(),
                                             -Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitY(),
                                             Eigen::Vector3d::UnitZ(),  -Eigen::Vector3d::UnitZ()};
  for (std::size_t i = 0; i < normals.size(); ++i) {
    EXPECT_NEAR((cube.faces()[i].normal - normals[i]).norm(), 0.0, 1e-12) << "face " << i;
  }
  const SolidProperties& solid = cube.solid();
  EXPECT_NEAR(solid.volume, 8.0, 1e-12);
  EXPECT_NEAR((solid.centroid - Eigen::Vector3d(0, 0, 1)).norm(), 0.0, 1e-12);
  // Per unit density: V (b^2 + c^2) / 12 on each axis, no products of inertia.
  const Eigen::Matrix3d expected = Eigen::Matrix3d::Identity() * 8.0 * (4.0 + 4.0) / 12.0;
  EXPECT_NEAR((solid.inertia - expected).norm(), 0.0, 1e-11);
}

TEST(ConvexPolyhedron, FaceFramesFollowTheSideAndTopConventions) {
  const ConvexPolyhedron wedge = ConvexPolyhedron::from_points(wedge_points(), "wedge");
  ASSERT_EQ(wedge.faces().size(), 5u);
  // The slope first (azimuth 0), then +y, the back (-x), -y, and the floor face last.
  const PolyhedronFace& slope = wedge.faces()[0];
  EXPECT_NEAR((slope.normal - Eigen::Vector3d(0.6, 0, 0.8)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((slope.t1 - Eigen::Vector3d(0, 1, 0)).norm(), 0.0, 1e-12);       // normalize(z x n)
  EXPECT_NEAR((slope.t2 - Eigen::Vector3d(-0.8, 0, 0.6)).norm(), 0.0, 1e-12);  // n x t1, uphill
  EXPECT_NEAR(slope.area, 5.0 * 2.0, 1e-12);
  EXPECT_NEAR((slope.centroid - Eigen::Vector3d(2, 1, 1.5)).norm(), 0.0, 1e-12);
  const PolyhedronFace& side = wedge.faces()[1];  // +y: a right triangle 4 x 3
  EXPECT_NEAR((side.normal - Eigen::Vector3d::UnitY()).norm(), 0.0, 1e-12);
  EXPECT_NEAR(side.t2.z(), 1.0, 1e-12);
  EXPECT_NEAR(side.area, 6.0, 1e-12);
  EXPECT_NEAR((side.centroid - Eigen::Vector3d(4.0 / 3, 2, 1)).norm(), 0.0, 1e-12);
  const PolyhedronFace& bottom = wedge.faces().back();
  EXPECT_NEAR(bottom.normal.z(), -1.0, 1e-12);
  EXPECT_NEAR((bottom.t1 - Eigen::Vector3d::UnitX()).norm(), 0.0, 1e-12);
  EXPECT_NEAR((bottom.t2 + Eigen::Vector3d::UnitY()).norm(), 0.0, 1e-12);
  for (const PolyhedronFace& face : wedge.faces()) {
    EXPECT_NEAR(face.t1.cross(face.t2).dot(face.normal), 1.0, 1e-12);
    // Outline points map back onto the face's corners, counter-clockwise (positive area).
    for (std::size_t i = 0; i < face.vertices.size(); ++i) {
      const Eigen::Vector2d& p = face.outline[i];
      const Eigen::Vector3d back = face.centroid + p.x() * face.t1 + p.y() * face.t2;
      const Eigen::Vector3d& corner = wedge.vertices()[static_cast<std::size_t>(face.vertices[i])];
      EXPECT_NEAR((back - corner).norm(), 0.0, 1e-12);
    }
    EXPECT_NEAR(polygon_area(face.outline), face.area, 1e-12);
  }
  EXPECT_NEAR(wedge.solid().volume, 12.0, 1e-12);
  EXPECT_NEAR((wedge.solid().centroid - Eigen::Vector3d(4.0 / 3, 1, 1)).norm(), 0.0, 1e-12);
}

TEST(ConvexPolyhedron, ATruncatedPyramidHasTheFrustumVolumeAndCentroid) {
  const ConvexPolyhedron frustum = ConvexPolyhedron::from_points(frustum_points(), "frustum");
  ASSERT_EQ(frustum.faces().size(), 6u);
  const double low = 16.0;
  const double high = 4.0;
  const double h = 2.0;
  const double mean = std::sqrt(low * high);
  EXPECT_NEAR(frustum.solid().volume, h / 3.0 * (low + mean + high), 1e-12);
  const double z = h * (low + 2.0 * mean + 3.0 * high) / (4.0 * (low + mean + high));
  EXPECT_NEAR((frustum.solid().centroid - Eigen::Vector3d(0, 0, z)).norm(), 0.0, 1e-12);
  // Each slanted side rises 2 over a run of 1: n = (2, 0, 1) / sqrt(5) for the +x side.
  EXPECT_NEAR((frustum.faces()[0].normal - Eigen::Vector3d(2, 0, 1) / std::sqrt(5.0)).norm(), 0.0,
              1e-12);
  // Inertia about the axis: symmetric about z, no products.
  const Eigen::Matrix3d& inertia = frustum.solid().inertia;
  EXPECT_NEAR(inertia(0, 0), inertia(1, 1), 1e-11);
  EXPECT_NEAR(inertia(0, 1), 0.0, 1e-11);
  EXPECT_NEAR(inertia(0, 2), 0.0, 1e-11);
}

// The inertia of a hull against a Monte Carlo estimate over a random rotated body, so the
// products of inertia are exercised too.
TEST(ConvexPolyhedron, InertiaMatchesSamplingInsideTheHull) {
  Points points = frustum_points();
  const Eigen::Matrix3d turn = (Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()) *
                                Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()))
                                   .toRotationMatrix();
  for (Eigen::Vector3d& p : points) p = turn * p + Eigen::Vector3d(1, -2, 3);
  const ConvexPolyhedron hull = ConvexPolyhedron::from_points(points, "turned");
  Eigen::Vector3d lo = points[0];
  Eigen::Vector3d hi = points[0];
  for (const Eigen::Vector3d& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  std::mt19937 generator(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double inside = 0.0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  constexpr int kSamples = 400000;
  for (int i = 0; i < kSamples; ++i) {
    const Eigen::Vector3d p = lo + (hi - lo).cwiseProduct(Eigen::Vector3d(
                                       unit(generator), unit(generator), unit(generator)));
    const bool in =
        std::all_of(hull.faces().begin(), hull.faces().end(),
                    [&](const PolyhedronFace& f) { return f.normal.dot(p) <= f.offset; });
    if (!in) continue;
    inside += 1.0;
    first += p;
    second += p * p.transpose();
  }
  const double box = (hi - lo).prod();
  const double volume = box * inside / kSamples;
  EXPECT_NEAR(hull.solid().volume, volume, 0.01 * volume);
  const Eigen::Vector3d centroid = first / inside;
  EXPECT_NEAR((hull.solid().centroid - centroid).norm(), 0.0, 0.01);
  const Eigen::Matrix3d covariance = second / inside - centroid * centroid.transpose();
  const Eigen::Matrix3d sampled =
      volume * (covariance.trace() * Eigen::Matrix3d::Identity() - covariance);
  EXPECT_NEAR((hull.solid().inertia - sampled).norm(), 0.0, 0.02 * sampled.norm());
}

TEST(ConvexPolyhedron, TheFaceOrderDoesNotDependOnThePointOrder) {
  const ConvexPolyhedron reference = ConvexPolyhedron::from_points(frustum_points(), "frustum");
  Points shuffled = frustum_points();
  std::mt19937 generator(3);
  for (int trial = 0; trial < 5; ++trial) {
    std::shuffle(shuffled.begin(), shuffled.end(), generator);
    const ConvexPolyhedron hull = ConvexPolyhedron::from_points(shuffled, "frustum");
    ASSERT_EQ(hull.faces().size(), reference.faces().size());
    for (std::size_t i = 0; i < hull.faces().size(); ++i) {
      EXPECT_NEAR((hull.faces()[i].normal - reference.faces()[i].normal).norm(), 0.0, 1e-12);
      EXPECT_NEAR((hull.faces()[i].centroid - reference.faces()[i].centroid).norm(), 0.0, 1e-12);
    }
  }
}

TEST(ConvexPolyhedron, BadPointSetsAreErrorsNamingTheKey) {
  const std::string few = error_of({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
  EXPECT_NE(few.find("object.vertices"), std::string::npos) << few;
  EXPECT_NE(few.find("at least 4 points"), std::string::npos) << few;
  const std::string flat = error_of({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0.5, 0.2, 0}});
  EXPECT_NE(flat.find("object.vertices"), std::string::npos) << flat;
  EXPECT_NE(flat.find("on one plane"), std::string::npos) << flat;
  const std::string line = error_of({{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {3, 3, 3}});
  EXPECT_NE(line.find("on one line"), std::string::npos) << line;
  const std::string same = error_of({{1, 2, 3}, {1, 2, 3}, {1, 2, 3}, {1, 2, 3}});
  EXPECT_NE(same.find("the same point"), std::string::npos) << same;
  Points with_nan = cube_points();
  with_nan[3].y() = std::numeric_limits<double>::quiet_NaN();
  const std::string nan = error_of(with_nan);
  EXPECT_NE(nan.find("point 3"), std::string::npos) << nan;
  EXPECT_NE(nan.find("not finite"), std::string::npos) << nan;
}

}  // namespace
}  // namespace graspless
