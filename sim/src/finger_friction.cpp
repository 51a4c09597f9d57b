#include "finger_friction.hpp"

#include <algorithm>
#include <cmath>

namespace graspless::sim {

FingerFrictionGains finger_friction_gains(double finger_mass, double object_mass,
                                          double bandwidth, double damping_ratio) {
  const double mass = std::min(finger_mass, object_mass / 4);
  return {mass * bandwidth * bandwidth, 2 * damping_ratio * mass * bandwidth};
}

FingerFriction::FingerFriction(const FingerFrictionGains& gains, double mu)
    : gains_(gains), mu_(mu) {}

Eigen::Vector3d FingerFriction::force(const FingertipContact& contact, const ObjectState& object) {
  const Eigen::Vector3d& n = contact.normal;
  auto tangential = [&](const Eigen::Vector3d& v) -> Eigen::Vector3d { return v - v.dot(n) * n; };
  // The fingertip is a point on the face (SPEC 2): its contact point moves with the centre while
  // the normal turns with the object.
  const Eigen::Vector3d tip = contact.finger_center - contact.radius * n;
  const Eigen::Vector3d tip_velocity =
      contact.finger_velocity - contact.radius * object.angular_velocity.cross(n);
  if (!anchor_in_object_) anchor_in_object_ = object.object_to_world.inverse() * tip;

  const Eigen::Vector3d deflection = tangential(tip - object.object_to_world * *anchor_in_object_);
  const Eigen::Vector3d deflection_rate = tangential(tip_velocity - object.point_velocity(tip));
  Eigen::Vector3d force = gains_.stiffness * deflection + gains_.damping * deflection_rate;

  const double limit = mu_ * std::max(contact.normal_force, 0.0);
  const double magnitude = force.norm();
  if (magnitude > limit) {
    // Sliding: the force sits on the cone's edge and the tie follows the fingertip so that its
    // spring holds exactly that force.
    force *= magnitude > 0.0 ? limit / magnitude : 0.0;
    anchor_in_object_ = object.object_to_world.inverse() * (tip - force / gains_.stiffness);
  }
  return force;
}

}  // namespace graspless::sim
