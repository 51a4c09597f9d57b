#include "contact_friction.hpp"

#include <algorithm>
#include <cassert>

namespace graspless::sim {
namespace {

Eigen::Vector3d tangential(const Eigen::Vector3d& v, const Eigen::Vector3d& normal) {
  return v - v.dot(normal) * normal;
}

}  // namespace

FrictionGains friction_gains(double mass, double bandwidth, double damping_ratio) {
  return {mass * bandwidth * bandwidth, 2 * damping_ratio * mass * bandwidth};
}

Eigen::Vector3d tie_force(const Eigen::Vector3d& deflection, const Eigen::Vector3d& rate,
                          const FrictionGains& gains, double limit, bool& sliding) {
  Eigen::Vector3d force = gains.stiffness * deflection + gains.damping * rate;
  const double magnitude = force.norm();
  limit = std::max(limit, 0.0);
  sliding = magnitude > limit;
  if (sliding) force *= magnitude > 0.0 ? limit / magnitude : 0.0;
  return force;
}

FingerFriction::FingerFriction(const FrictionGains& gains, double mu) : gains_(gains), mu_(mu) {}

Eigen::Vector3d FingerFriction::force(const FingertipContact& contact, const ObjectState& object) {
  const Eigen::Vector3d& n = contact.normal;
  // The contact point moves with the centre while the normal turns with the object.
  const Eigen::Vector3d tip = contact.finger_center - contact.radius * n;
  const Eigen::Vector3d tip_velocity =
      contact.finger_velocity - contact.radius * object.angular_velocity.cross(n);
  if (!anchor_in_object_) anchor_in_object_ = object.object_to_world.inverse() * tip;

  const Eigen::Vector3d deflection =
      tangential(tip - object.object_to_world * *anchor_in_object_, n);
  const Eigen::Vector3d rate = tangential(tip_velocity - object.point_velocity(tip), n);
  bool sliding = false;
  const Eigen::Vector3d force =
      tie_force(deflection, rate, gains_, mu_ * contact.normal_force, sliding);
  // Sliding: the object's end of the tie follows the fingertip so that the spring holds exactly
  // the force on the cone's edge.
  if (sliding) {
    anchor_in_object_ = object.object_to_world.inverse() * (tip - force / gains_.stiffness);
  }
  return force;
}

FloorFriction::FloorFriction(const FrictionGains& gains, double mu) : gains_(gains), mu_(mu) {}

Eigen::Vector3d FloorFriction::force(const Eigen::Vector3d& corner,
                                     const Eigen::Vector3d& corner_velocity, double normal_force) {
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  if (!anchor_on_floor_) anchor_on_floor_ = tangential(corner, up);
  const Eigen::Vector3d deflection = tangential(*anchor_on_floor_ - corner, up);
  bool sliding = false;
  const Eigen::Vector3d force =
      tie_force(deflection, tangential(-corner_velocity, up), gains_, mu_ * normal_force, sliding);
  // Sliding: the floor's end of the tie follows the corner.
  if (sliding) anchor_on_floor_ = tangential(corner, up) + force / gains_.stiffness;
  return force;
}

namespace {

double cross(const Eigen::Vector2d& u, const Eigen::Vector2d& v) {
  return u.x() * v.y() - u.y() * v.x();
}

// Barycentric weights of `p` in the triangle (a, b, c); negative outside it.
Eigen::Vector3d barycentric(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                            const Eigen::Vector2d& c, const Eigen::Vector2d& p) {
  const double area = cross(b - a, c - a);
  return {cross(b - p, c - p) / area, cross(c - p, a - p) / area, cross(a - p, b - p) / area};
}

}  // namespace

void add_to_footprint_vertices(const std::vector<Eigen::Vector2d>& footprint,
                               const Eigen::Vector2d& point, double load,
                               std::vector<double>& vertex_loads) {
  assert(footprint.size() >= 3 && vertex_loads.size() == footprint.size());
  // The fan triangle whose weights are least negative holds the point (or is nearest to it).
  std::size_t best = 1;
  Eigen::Vector3d best_weights = Eigen::Vector3d::Zero();
  double best_deficit = 1e300;
  for (std::size_t i = 1; i + 1 < footprint.size(); ++i) {
    const Eigen::Vector3d w = barycentric(footprint[0], footprint[i], footprint[i + 1], point);
    const double deficit = -w.cwiseMin(0.0).sum();
    if (deficit < best_deficit) {
      best_deficit = deficit;
      best = i;
      best_weights = w;
    }
  }
  // Outside the footprint: clamped to it, keeping the whole load.
  best_weights = best_weights.cwiseMax(0.0);
  best_weights /= best_weights.sum();
  vertex_loads[0] += load * best_weights[0];
  vertex_loads[best] += load * best_weights[1];
  vertex_loads[best + 1] += load * best_weights[2];
}

}  // namespace graspless::sim
