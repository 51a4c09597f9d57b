#pragma once

#include <Eigen/Core>

#include "graspless/model/body.hpp"
#include "graspless/motion/schedule.hpp"
#include "graspless/sim/bullet_world.hpp"
#include "graspless/sim/replay.hpp"

namespace graspless::sim {

// Where a finger sphere is relative to the simulated face it works on.
struct FaceRelation {
  Eigen::Vector3d normal;  // outward, world
  double gap = 0.0;        // sphere surface to face plane, negative when pressed in
  double gap_rate = 0.0;   // relative to the face's material point under the finger
};

FaceRelation relate_to_face(const Body& body, int face, double radius, const FingerState& finger,
                            const ObjectState& object);

// The hybrid position/force law of a force-controlled finger. Along the face's current
// inward normal it presses with the commanded force; in the two tangential directions a stiff PD
// holds the planned path; gravity on the sphere is compensated. While approaching, the normal
// direction instead tracks the planned gap to the simulated face, so the finger touches gently.
class ForceController {
 public:
  ForceController(const Body& body, double radius, double mass, const Eigen::Vector3d& gravity,
                  const ForceFingerGains& gains, double max_normal_force);

  Eigen::Vector3d force(const motion::FingerTarget& target, const FingerState& finger,
                        const ObjectState& object) const;

 private:
  double normal_force(const motion::FingerTarget& target, const FaceRelation& relation) const;

  const Body* body_;
  double radius_;
  double mass_;
  Eigen::Vector3d gravity_;
  double tangential_stiffness_;
  double tangential_damping_;
  double normal_stiffness_;
  double normal_damping_;
  double max_normal_force_;
  // The engaged finger aims this far inside the face; the stiffness turns that into far more than
  // any command, so the commanded force is what it applies whenever it touches.
  double press_depth_;
};

}  // namespace graspless::sim
