#include "graspless/model/body.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "graspless/model/convex_polyhedron.hpp"

namespace graspless {

namespace {
constexpr double kModeRuleTolerance = 1e-6;
}  // namespace

bool presses_from_above(const Face& face) { return face.normal.z() >= 0.5 - kModeRuleTolerance; }

bool faces_pinch(const Face& a, const Face& b) {
  return a.normal.dot(b.normal) <= -0.5 + kModeRuleTolerance;
}
namespace {

const Eigen::Vector3d kUp = Eigen::Vector3d::UnitZ();

std::vector<Eigen::Vector2d> box_footprint(const Eigen::Vector3d& size) {
  const double hx = size.x() / 2;
  const double hy = size.y() / 2;
  return {{hx, -hy}, {hx, hy}, {-hx, hy}, {-hx, -hy}};
}

std::vector<Eigen::Vector2d> rectangle_outline(double length, double height) {
  return {{-length / 2, -height / 2},
          {length / 2, -height / 2},
          {length / 2, height / 2},
          {-length / 2, height / 2}};
}

// A vertical side face through `center` with horizontal outward normal `normal`.
Face side_face(const Eigen::Vector3d& center, const Eigen::Vector3d& normal, double length,
               double height) {
  Face face;
  face.center = center;
  face.normal = normal;
  face.t1 = kUp.cross(normal);
  face.t2 = kUp;
  face.outline = rectangle_outline(length, height);
  return face;
}

Face make_top_face(const std::vector<Eigen::Vector2d>& footprint, double height) {
  Face face;
  face.center = {0.0, 0.0, height};
  face.normal = kUp;
  face.t1 = Eigen::Vector3d::UnitX();
  face.t2 = Eigen::Vector3d::UnitY();
  face.outline = footprint;
  return face;
}

Face make_bottom_face(const std::vector<Eigen::Vector2d>& footprint) {
  Face face;
  face.center = Eigen::Vector3d::Zero();
  face.normal = -kUp;
  face.t1 = Eigen::Vector3d::UnitX();
  face.t2 = -Eigen::Vector3d::UnitY();
  // (u, v) = (x, -y) mirrors the footprint; reversing keeps the outline counter-clockwise.
  for (auto it = footprint.rbegin(); it != footprint.rend(); ++it) {
    face.outline.emplace_back(it->x(), -it->y());
  }
  face.is_bottom = true;
  return face;
}

// Smallest signed distance from `point` to the edges of a convex CCW polygon (positive inside).
double inset_distance(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& point) {
  double smallest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d edge = polygon[(i + 1) % polygon.size()] - a;
    const Eigen::Vector2d inward(-edge.y(), edge.x());
    smallest = std::min(smallest, inward.dot(point - a) / inward.norm());
  }
  return smallest;
}

}  // namespace

double polygon_area(std::span<const Eigen::Vector2d> polygon) {
  double twice_area = 0.0;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[(i + 1) % polygon.size()];
    twice_area += a.x() * b.y() - b.x() * a.y();
  }
  return twice_area / 2;
}

Body::Body(const ObjectSpec& spec) : height_(spec.object_height()), mass_(spec.mass) {
  if (spec.shape == ShapeKind::kPolyhedron) {
    build_from_hull(ConvexPolyhedron::from_points(spec.vertices, "object.vertices"));
  } else {
    build_prism(spec);
  }
  for (const auto& vertex : footprint_) {
    footprint_radius_ = std::max(footprint_radius_, vertex.norm());
  }
}

void Body::build_prism(const ObjectSpec& spec) {
  if (spec.shape == ShapeKind::kBox) {
    const Eigen::Vector3d& s = spec.size;
    const double h = s.z();
    footprint_ = box_footprint(s);
    faces_.push_back(side_face({s.x() / 2, 0, h / 2}, Eigen::Vector3d::UnitX(), s.y(), h));
    faces_.push_back(side_face({-s.x() / 2, 0, h / 2}, -Eigen::Vector3d::UnitX(), s.y(), h));
    faces_.push_back(side_face({0, s.y() / 2, h / 2}, Eigen::Vector3d::UnitY(), s.x(), h));
    faces_.push_back(side_face({0, -s.y() / 2, h / 2}, -Eigen::Vector3d::UnitY(), s.x(), h));
  } else {
    footprint_ = spec.polygon;
    for (std::size_t i = 0; i < footprint_.size(); ++i) {
      const Eigen::Vector2d a = footprint_[i];
      const Eigen::Vector2d b = footprint_[(i + 1) % footprint_.size()];
      const Eigen::Vector2d edge = b - a;
      const Eigen::Vector3d normal = Eigen::Vector3d(edge.y(), -edge.x(), 0.0).normalized();
      const Eigen::Vector2d middle = (a + b) / 2;
      faces_.push_back(
          side_face({middle.x(), middle.y(), height_ / 2}, normal, edge.norm(), height_));
    }
  }
  top_face_ = static_cast<int>(faces_.size());
  faces_.push_back(make_top_face(footprint_, height_));
  bottom_face_ = static_cast<int>(faces_.size());
  faces_.push_back(make_bottom_face(footprint_));
  // The footprint's centroid is the origin, so the solid's centre is straight above it.
  center_of_mass_ = {0.0, 0.0, height_ / 2};
}

void Body::build_from_hull(const ConvexPolyhedron& hull) {
  const std::optional<int> resting = hull.resting_face();
  // The scene reader refuses a hull without one, with the file and key.
  if (!resting) throw std::invalid_argument("object.vertices: no face rests in z = 0");
  top_face_ = -1;
  for (std::size_t i = 0; i < hull.faces().size(); ++i) {
    const PolyhedronFace& hull_face = hull.faces()[i];
    Face face;
    face.center = hull_face.centroid;
    face.normal = hull_face.normal;
    face.t1 = hull_face.t1;
    face.t2 = hull_face.t2;
    face.outline = hull_face.outline;
    face.is_bottom = static_cast<int>(i) == *resting;
    if (hull_face.normal.z() > 1.0 - 1e-9) top_face_ = static_cast<int>(i);
    faces_.push_back(std::move(face));
  }
  bottom_face_ = *resting;
  // The resting face's corners run counter-clockwise about -z; seen from above, reversed.
  const std::vector<int>& corners = hull.faces()[static_cast<std::size_t>(*resting)].vertices;
  for (auto it = corners.rbegin(); it != corners.rend(); ++it) {
    const Eigen::Vector3d& corner = hull.vertices()[static_cast<std::size_t>(*it)];
    footprint_.emplace_back(corner.x(), corner.y());
  }
  center_of_mass_ = hull.solid().centroid;
}

const Face& Body::face(int index) const {
  if (index < 0 || index >= face_count()) {
    throw std::invalid_argument("face " + std::to_string(index) + " does not exist; the body has " +
                                std::to_string(face_count()) + " faces (0 to " +
                                std::to_string(face_count() - 1) + ")");
  }
  return faces_[static_cast<std::size_t>(index)];
}

std::vector<Eigen::Vector3d> Body::face_corners(int index) const {
  const Face& f = face(index);
  std::vector<Eigen::Vector3d> corners;
  corners.reserve(f.outline.size());
  for (const Eigen::Vector2d& uv : f.outline)
    corners.push_back(f.center + uv.x() * f.t1 + uv.y() * f.t2);
  return corners;
}

Eigen::Vector3d Body::location_point(const FingerLocation& location) const {
  const Face& f = face(location.face);
  return f.center + location.u * f.t1 + location.v * f.t2;
}

Eigen::Vector3d Body::sphere_center(const FingerLocation& location, double radius) const {
  return location_point(location) + radius * face(location.face).normal;
}

std::optional<std::string> Body::unusable_reason(int index) const {
  const Face& f = face(index);
  if (f.is_bottom) return "the resting face, on the floor";
  if (f.normal.z() < kOverhangNormalZ) {
    return "it hangs over the floor (normal z " + std::to_string(f.normal.z()) + " < " +
           std::to_string(kOverhangNormalZ) + ")";
  }
  return std::nullopt;
}

bool Body::location_on_usable_area(const FingerLocation& location,
                                   const FingerSpec& fingers) const {
  if (location.face < 0 || location.face >= face_count()) return false;
  if (unusable_reason(location.face)) return false;
  const Face& f = face(location.face);
  constexpr double kTolerance = 1e-9;
  if (inset_distance(f.outline, {location.u, location.v}) < fingers.edge_margin - kTolerance) {
    return false;
  }
  return sphere_center(location, fingers.radius).z() >= fingers.radius - kTolerance;
}

UvBox Body::usable_box(int index, const FingerSpec& fingers) const {
  const Face& f = face(index);
  UvBox box{Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity()),
            Eigen::Vector2d::Constant(-std::numeric_limits<double>::infinity())};
  if (unusable_reason(index)) return {Eigen::Vector2d::Ones(), Eigen::Vector2d::Zero()};
  for (const auto& p : f.outline) {
    box.lo = box.lo.cwiseMin(p);
    box.hi = box.hi.cwiseMax(p);
  }
  box.lo.array() += fingers.edge_margin;
  box.hi.array() -= fingers.edge_margin;
  // On a face that is not horizontal t1 is horizontal and t2 climbs, so the sphere centre's
  // height c.z + v t2.z + radius n.z must stay >= radius: a lower bound on v.
  if (f.t2.z() > 1e-9) {
    const double lowest_v = (fingers.radius * (1.0 - f.normal.z()) - f.center.z()) / f.t2.z();
    box.lo.y() = std::max(box.lo.y(), lowest_v);
  }
  return box;
}

}  // namespace graspless
