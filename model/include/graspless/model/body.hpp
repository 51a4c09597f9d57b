#pragma once

#include <Eigen/Core>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "graspless/model/scene.hpp"

namespace graspless {

class ConvexPolyhedron;

// A fingertip location on a face: the point c + u t1 + v t2 of that face, in the object frame.
struct FingerLocation {
  int face = 0;
  double u = 0.0;
  double v = 0.0;

  friend bool operator==(const FingerLocation&, const FingerLocation&) = default;
};

struct Face {
  Eigen::Vector3d center;  // centroid of the face polygon, object frame
  Eigen::Vector3d normal;  // outward unit normal
  Eigen::Vector3d t1;      // tangent axes, t1 x t2 = normal
  Eigen::Vector3d t2;
  std::vector<Eigen::Vector2d> outline;  // face polygon in (u, v), counter-clockwise about normal
  bool is_bottom = false;
};

// The mode rules' two tests on faces. A face presses from above when its normal has n_z >= 0.5;
// two faces pinch when their normals have n_a . n_b <= -0.5. Both hold within 1e-6 of the
// boundary: normals computed from coordinates written with six digits fall on either side of it
// (a regular triangle's sides so written give -0.49999992 and -0.50000004), and the rules must
// treat every such pair alike.
bool presses_from_above(const Face& face);
bool faces_pinch(const Face& a, const Face& b);

// Signed area of a polygon (positive when counter-clockwise).
double polygon_area(std::span<const Eigen::Vector2d> polygon);

// Rectangle in face coordinates; the Halton candidates are mapped onto it.
struct UvBox {
  Eigen::Vector2d lo;
  Eigen::Vector2d hi;
  bool empty() const { return (hi.array() < lo.array()).any(); }
};

// The rigid object's geometry in its own frame (origin at the footprint centroid on the floor).
class Body {
 public:
  explicit Body(const ObjectSpec& spec);

  const std::vector<Face>& faces() const { return faces_; }
  int face_count() const { return static_cast<int>(faces_.size()); }
  const Face& face(int index) const;
  // The face with normal +z, or -1 when the object has none (a polyhedron may end in an edge).
  int top_face() const { return top_face_; }
  int bottom_face() const { return bottom_face_; }

  // Footprint vertices (CCW), i.e. the floor contacts.
  const std::vector<Eigen::Vector2d>& footprint() const { return footprint_; }
  double height() const { return height_; }
  double mass() const { return mass_; }
  Eigen::Vector3d center_of_mass() const { return center_of_mass_; }
  // Radius of the smallest circle about the object frame's origin holding the footprint (the
  // footprint's centroid for a box or prism).
  double footprint_radius() const { return footprint_radius_; }

  // The corners of a face in the object frame, counter-clockwise about its outward normal.
  std::vector<Eigen::Vector3d> face_corners(int face) const;

  // Object-frame point of a finger location, and the finger sphere's centre.
  Eigen::Vector3d location_point(const FingerLocation& location) const;
  Eigen::Vector3d sphere_center(const FingerLocation& location, double radius) const;

  // Pose-independent part of usability: a finger may go there (not the bottom, not a face that
  // hangs over the floor, inside the face by edge_margin, sphere centre at least `radius` above
  // the floor).
  bool location_on_usable_area(const FingerLocation& location, const FingerSpec& fingers) const;
  // Bounding rectangle of a face's usable area; empty when the face can carry no finger.
  UvBox usable_box(int face, const FingerSpec& fingers) const;
  // Why a face can carry no finger at all, or nothing when it can.
  std::optional<std::string> unusable_reason(int face) const;

  // A face whose outward normal points this far down (n_z below it) hangs over the floor: a
  // fingertip under it would have to push up into the object, which the contact model does not
  // allow for, so no finger goes there.
  static constexpr double kOverhangNormalZ = -0.2;

 private:
  void build_prism(const ObjectSpec& spec);
  void build_from_hull(const ConvexPolyhedron& hull);

  std::vector<Face> faces_;
  std::vector<Eigen::Vector2d> footprint_;
  double height_ = 0.0;
  double mass_ = 0.0;
  Eigen::Vector3d center_of_mass_ = Eigen::Vector3d::Zero();
  double footprint_radius_ = 0.0;
  int top_face_ = 0;
  int bottom_face_ = 0;
};

}  // namespace graspless
