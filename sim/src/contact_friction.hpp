#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "graspless/sim/bullet_world.hpp"

// Coulomb friction (static = kinetic, an exact circular cone) of the object's contacts with the
// fingertips and the floor, as stiff tangential springs that slide at mu N.
//
// A rigid solver cannot tell how friction shares a load that other contacts could also carry: a
// pusher's friction may or may not hold up part of the weight the floor carries, an offset pinch
// may or may not resist the turn with its friction. Bullet picks some share from its iteration
// order, and its one friction row per contact cannot resist a turn and a tilt at once (measured
// with it: pinches tilted the box and let it turn 10-30 degrees away from the plan with their
// friction at a fraction of mu N; a box dragged by a top finger crept at 0.01-0.02 units per
// second under a third to a half of its static friction and broke away only at 1.07 times mu N,
// in a plan at 1.14 times). Real contacts settle the share by their compliance, so here each
// contact ties the two material points that touched with a spring-damper: the tie pulls back with
// stiffness times deflection (plus damping), and when that would exceed mu N it slides to the
// cone's edge. A contact carries load only where the motion strains it, as elastic contacts do.
// The forces are applied before each step from the normal forces Bullet solved in the last one.
namespace graspless::sim {

struct FrictionGains {
  double stiffness = 0.0;  // force per length of tangential deflection
  double damping = 0.0;    // force per speed of tangential deflection
};

// Gains of a spring of `bandwidth` (rad/s) and `damping_ratio` on `mass`.
FrictionGains friction_gains(double mass, double bandwidth, double damping_ratio);

// The tie's force for a tangential deflection and its rate, clamped to the cone of `limit`
// (= mu N). Sets `sliding` when it was clamped.
Eigen::Vector3d tie_force(const Eigen::Vector3d& deflection, const Eigen::Vector3d& rate,
                          const FrictionGains& gains, double limit, bool& sliding);

// One fingertip contact at one instant, in world coordinates.
struct FingertipContact {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // the face's, out of the object
  Eigen::Vector3d finger_center = Eigen::Vector3d::Zero();
  Eigen::Vector3d finger_velocity = Eigen::Vector3d::Zero();
  double radius = 0.0;
  double normal_force = 0.0;  // what the contact pressed with in the last step
};

// A fingertip is a point on the face: its contact point is the centre less a radius
// along the normal, whatever the sphere's spin. The tie holds that point to the object's material
// point it first touched; sliding moves the object's end of the tie.
class FingerFriction {
 public:
  FingerFriction(const FrictionGains& gains, double mu);

  // The friction force on the object (world), acting at the fingertip's contact point.
  Eigen::Vector3d force(const FingertipContact& contact, const ObjectState& object);
  // No contact: the next touch ties the fingertip afresh.
  void release() { anchor_in_object_.reset(); }

 private:
  FrictionGains gains_;
  double mu_;
  std::optional<Eigen::Vector3d> anchor_in_object_;
};

// One corner of the object's footprint on the floor (plane z = 0). The tie holds the corner to
// the floor point it stands on; sliding moves the floor's end of the tie.
class FloorFriction {
 public:
  FloorFriction(const FrictionGains& gains, double mu);

  // The friction force on the object (world, horizontal) at `corner`, a point of the object
  // moving with `corner_velocity`, pressed on the floor with `normal_force`.
  Eigen::Vector3d force(const Eigen::Vector3d& corner, const Eigen::Vector3d& corner_velocity,
                        double normal_force);
  void release() { anchor_on_floor_.reset(); }

 private:
  FrictionGains gains_;
  double mu_;
  std::optional<Eigen::Vector3d> anchor_on_floor_;
};

// Adds a floor contact's `load` at `point` (object frame, on the floor) to the footprint's
// vertices (convex, counter-clockwise), in shares with the same resultant and the same tilting
// moments: the barycentric weights of the point in the fan triangle (vertex 0, i, i + 1) that
// holds it. A point outside the footprint counts where it projects onto it. Bullet may report a
// face contact at points between the vertices; the floor friction acts at the vertices, and a
// share by nearest vertex would shift the load and so the friction's moment.
void add_to_footprint_vertices(const std::vector<Eigen::Vector2d>& footprint,
                               const Eigen::Vector2d& point, double load,
                               std::vector<double>& vertex_loads);

}  // namespace graspless::sim
