#pragma once

// A convex polyhedron given by points: the convex hull, its faces as polygons (coplanar facets
// merged), their frames, and the exact mass properties of the solid at uniform density.

#include <Eigen/Core>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace graspless {

struct PolyhedronFace {
  Eigen::Vector3d normal;     // outward unit normal
  double offset = 0.0;        // normal . x = offset on the face's plane
  std::vector<int> vertices;  // indices into ConvexPolyhedron::vertices(), CCW about normal
  Eigen::Vector3d centroid;   // of the face polygon (area-weighted)
  double area = 0.0;
  Eigen::Vector3d t1;  // face frame: a point is centroid + u t1 + v t2
  Eigen::Vector3d t2;
  std::vector<Eigen::Vector2d> outline;  // the polygon in (u, v), counter-clockwise about normal
};

// Per unit density: volume, centroid and the inertia tensor about the centroid.
struct SolidProperties {
  double volume = 0.0;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
};

class ConvexPolyhedron {
 public:
  // The hull of `points`. Bad input throws InputError naming `key` (the scene key or file the
  // points came from): fewer than 4 points, a coordinate that is not finite, points on one plane
  // or one line, or a hull with no volume.
  static ConvexPolyhedron from_points(std::span<const Eigen::Vector3d> points,
                                      const std::string& key);

  // The hull's corners only (interior and duplicate points dropped), in input order.
  const std::vector<Eigen::Vector3d>& vertices() const { return vertices_; }
  // Faces in a fixed order that does not depend on the order of the points: faces whose normal
  // is not vertical by the azimuth of the normal (counter-clockwise from +x, ties: the more
  // upward first), then the face with normal +z if there is one, then the face with normal -z.
  const std::vector<PolyhedronFace>& faces() const { return faces_; }
  const SolidProperties& solid() const { return solid_; }
  // The face that can rest on the floor of the object frame: outward normal -z, in the plane
  // z = 0. None when the lowest face is elsewhere or not horizontal.
  std::optional<int> resting_face() const;
  // Lowest and highest z of the hull.
  double lowest_z() const;
  double highest_z() const;

 private:
  std::vector<Eigen::Vector3d> vertices_;
  std::vector<PolyhedronFace> faces_;
  SolidProperties solid_;
};

// The frame of a face with outward normal n: t1 = normalize(z x n) when n is not vertical, +x
// when it is, and t2 = n x t1, so side faces have t2 = +z and the top face (u, v) = (x, y).
void face_frame(const Eigen::Vector3d& normal, Eigen::Vector3d& t1, Eigen::Vector3d& t2);

}  // namespace graspless
