#include "object_geometry.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "graspless/model/convex_polyhedron.hpp"

namespace graspless::sim {
namespace {

// Bullet's distance queries (fingertips) add the margin around the shrunk hull, its face clipping
// (the floor) uses the shrunk hull itself; a margin this thin keeps both within a thousandth of a
// unit of the true faces. Capped so that the shrunk hull of a tiny prism stays a healthy solid.
double hull_margin_for(const std::vector<Eigen::Vector2d>& polygon, double height) {
  double shortest_edge = height;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    shortest_edge =
        std::min(shortest_edge, (polygon[(i + 1) % polygon.size()] - polygon[i]).norm());
  }
  return std::min(0.001, 0.05 * shortest_edge);
}

// The hull with every face moved inwards by `offset`. Each corner moves to where its faces'
// planes, moved, meet: exactly where three faces meet, in the least-squares sense where more do
// (an apex); the faces then stand within a fraction of `offset` of where they belong.
std::vector<Eigen::Vector3d> shrink_hull(const ConvexPolyhedron& hull, double offset) {
  std::vector<std::vector<int>> faces_at(hull.vertices().size());
  for (std::size_t f = 0; f < hull.faces().size(); ++f) {
    for (const int v : hull.faces()[f].vertices) {
      faces_at[static_cast<std::size_t>(v)].push_back(static_cast<int>(f));
    }
  }
  std::vector<Eigen::Vector3d> shrunk;
  shrunk.reserve(hull.vertices().size());
  for (std::size_t v = 0; v < hull.vertices().size(); ++v) {
    const std::vector<int>& faces = faces_at[v];
    Eigen::MatrixXd normals(faces.size(), 3);
    Eigen::VectorXd offsets(faces.size());
    for (std::size_t i = 0; i < faces.size(); ++i) {
      const PolyhedronFace& face = hull.faces()[static_cast<std::size_t>(faces[i])];
      normals.row(static_cast<Eigen::Index>(i)) = face.normal.transpose();
      offsets(static_cast<Eigen::Index>(i)) = face.offset - offset;
    }
    shrunk.push_back(normals.colPivHouseholderQr().solve(offsets));
  }
  return shrunk;
}

double shortest_hull_edge(const ConvexPolyhedron& hull) {
  double shortest = std::numeric_limits<double>::infinity();
  for (const PolyhedronFace& face : hull.faces()) {
    for (std::size_t i = 0; i < face.vertices.size(); ++i) {
      const Eigen::Vector3d& a = hull.vertices()[static_cast<std::size_t>(face.vertices[i])];
      const Eigen::Vector3d& b =
          hull.vertices()[static_cast<std::size_t>(face.vertices[(i + 1) % face.vertices.size()])];
      shortest = std::min(shortest, (b - a).norm());
    }
  }
  return shortest;
}

// Centre of mass and principal axes from the hull's exact inertia at uniform density.
ObjectGeometry polyhedron_geometry(const ObjectSpec& spec) {
  const ConvexPolyhedron hull = ConvexPolyhedron::from_points(spec.vertices, "object.vertices");
  const SolidProperties& solid = hull.solid();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> principal(spec.mass / solid.volume *
                                                                 solid.inertia);
  Eigen::Matrix3d axes = principal.eigenvectors();
  if (axes.determinant() < 0) axes.col(2) = -axes.col(2);
  ObjectGeometry geometry;
  geometry.principal_inertia = principal.eigenvalues();
  geometry.body_in_object = Eigen::Translation3d(solid.centroid) * Eigen::Quaterniond(axes);
  const Eigen::Isometry3d object_to_body = geometry.body_in_object.inverse();
  ShrunkHull shrunk = shrunk_hull(hull);
  geometry.hull_margin = shrunk.margin;
  for (const Eigen::Vector3d& p : shrunk.points) {
    geometry.hull_points_in_body.push_back(object_to_body * p);
  }
  return geometry;
}

}  // namespace

ShrunkHull shrunk_hull(const ConvexPolyhedron& hull) {
  ShrunkHull shrunk;
  shrunk.margin = std::min(0.001, 0.05 * shortest_hull_edge(hull));
  shrunk.points = shrink_hull(hull, shrunk.margin);
  return shrunk;
}

Eigen::Vector3d polygon_second_moments(const std::vector<Eigen::Vector2d>& polygon) {
  double xx = 0.0;
  double yy = 0.0;
  double xy = 0.0;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[(i + 1) % polygon.size()];
    const double cross = a.x() * b.y() - b.x() * a.y();
    xx += cross * (a.x() * a.x() + a.x() * b.x() + b.x() * b.x());
    yy += cross * (a.y() * a.y() + a.y() * b.y() + b.y() * b.y());
    xy += cross * (a.x() * b.y() + 2 * a.x() * a.y() + 2 * b.x() * b.y() + b.x() * a.y());
  }
  return {xx / 12, yy / 12, xy / 24};
}

std::vector<Eigen::Vector2d> shrink_polygon(const std::vector<Eigen::Vector2d>& polygon,
                                            double offset) {
  const std::size_t n = polygon.size();
  auto outward_normal = [&](std::size_t edge) {
    const Eigen::Vector2d d = polygon[(edge + 1) % n] - polygon[edge];
    return Eigen::Vector2d(d.y(), -d.x()).normalized();
  };
  std::vector<Eigen::Vector2d> shrunk;
  shrunk.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d before = outward_normal((i + n - 1) % n);
    const Eigen::Vector2d after = outward_normal(i);
    // The shift w with w.before = w.after = -offset moves both adjacent edges inwards.
    const double denominator = 1.0 + before.dot(after);
    if (denominator < 1e-6) throw std::invalid_argument("shrink_polygon: degenerate vertex");
    shrunk.push_back(polygon[i] - offset * (before + after) / denominator);
  }
  return shrunk;
}

ObjectGeometry object_geometry(const ObjectSpec& spec, const Body& body) {
  if (spec.shape == ShapeKind::kPolyhedron) return polyhedron_geometry(spec);
  const double mass = body.mass();
  const double height = body.height();
  ObjectGeometry geometry;
  if (spec.shape == ShapeKind::kBox) {
    const Eigen::Vector3d& s = spec.size;
    geometry.body_in_object.translation() = Eigen::Vector3d(0, 0, height / 2);
    geometry.principal_inertia =
        mass / 12 *
        Eigen::Vector3d(s.y() * s.y() + s.z() * s.z(), s.x() * s.x() + s.z() * s.z(),
                        s.x() * s.x() + s.y() * s.y());
    return geometry;
  }
  const std::vector<Eigen::Vector2d>& polygon = body.footprint();
  const double area = polygon_area(polygon);
  const Eigen::Vector3d moments = polygon_second_moments(polygon);
  // Principal axes of the footprint: rotate the body frame by phi about z so the product vanishes.
  const double phi = 0.5 * std::atan2(2 * moments.z(), moments.x() - moments.y());
  const double c = std::cos(phi);
  const double s = std::sin(phi);
  const double along = c * c * moments.x() + 2 * c * s * moments.z() + s * s * moments.y();
  const double across = s * s * moments.x() - 2 * c * s * moments.z() + c * c * moments.y();
  const double per_area = mass / area;
  geometry.principal_inertia =
      Eigen::Vector3d(per_area * across + mass * height * height / 12,
                      per_area * along + mass * height * height / 12, per_area * (along + across));
  geometry.body_in_object =
      Eigen::Translation3d(0, 0, height / 2) * Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitZ());
  const Eigen::Isometry3d object_to_body = geometry.body_in_object.inverse();

  geometry.hull_margin = hull_margin_for(polygon, height);
  const double m = geometry.hull_margin;
  for (const Eigen::Vector2d& p : shrink_polygon(polygon, m)) {
    for (double z : {m, height - m}) {
      geometry.hull_points_in_body.push_back(object_to_body * Eigen::Vector3d(p.x(), p.y(), z));
    }
  }
  return geometry;
}

}  // namespace graspless::sim
