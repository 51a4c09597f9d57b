#pragma once

#include <Eigen/Core>
#include <optional>

#include "graspless/sim/bullet_world.hpp"

namespace graspless::sim {

// Stiffness and damping of the tangential contact spring of a fingertip.
struct FingerFrictionGains {
  double stiffness = 0.0;  // force per length of tangential deflection
  double damping = 0.0;    // force per speed of tangential deflection
};

// Gains for a spring of `bandwidth` (rad/s) and `damping_ratio` acting on the lighter of the
// finger sphere and the object's effective mass at a contact (a quarter of its mass: a box's
// rotational inertia about a point on a side face makes it about that light there).
FingerFrictionGains finger_friction_gains(double finger_mass, double object_mass,
                                          double bandwidth, double damping_ratio);

// One fingertip contact at one instant, in world coordinates.
struct FingertipContact {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // the face's, out of the object
  Eigen::Vector3d finger_center = Eigen::Vector3d::Zero();
  Eigen::Vector3d finger_velocity = Eigen::Vector3d::Zero();
  double radius = 0.0;
  double normal_force = 0.0;  // what the contact pressed with in the last step
};

// Coulomb friction (static = kinetic, an exact circular cone) between a fingertip and the object.
//
// A rigid solver cannot tell how friction shares a load that other contacts could also carry (a
// pusher's friction may or may not hold up part of the weight the floor carries; an offset pinch
// may or may not resist the turn with its friction), and Bullet's one friction row per contact
// cannot resist a turn and a tilt at once (measured: pinches tilted the box and let it turn 10-30
// degrees away from the plan with the friction at a fraction of mu N). Real fingertips settle
// this by their compliance, so this is a stiff tangential spring-damper: the fingertip's contact
// point is tied to the object's material point it first touched, the tie pulls back with
// stiffness times deflection (plus damping), and when that would exceed mu N the tie slides to
// the cone's edge. Contact forces are therefore carried only where the motion strains a contact,
// as elastic contacts do, and the fingertip sticks where the plan says it does.
class FingerFriction {
 public:
  FingerFriction(const FingerFrictionGains& gains, double mu);

  // The friction force on the object (world), acting at the fingertip's contact point
  // finger_center - radius * normal. Updates the tie when the contact slides.
  Eigen::Vector3d force(const FingertipContact& contact, const ObjectState& object);
  // No contact: the next touch ties the fingertip afresh.
  void release() { anchor_in_object_.reset(); }

 private:
  FingerFrictionGains gains_;
  double mu_;
  // The object's material point the fingertip is tied to, in the object frame.
  std::optional<Eigen::Vector3d> anchor_in_object_;
};

}  // namespace graspless::sim
