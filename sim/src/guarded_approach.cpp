// The last stretch of a position finger's approach after a regrasp: a guarded move that creeps
// onto the face where the object actually is and stops at first contact.
#include <algorithm>
#include <cmath>

#include "replayer.hpp"

namespace graspless::sim {

// Sphere centre at the planned contact, at the planned pose, riding with the object's height.
Eigen::Vector3d planned_contact_center(const Body& body, double radius, const Pose& planned,
                                       const FingerLocation& location,
                                       const Eigen::Vector3d& height) {
  const Face& face = body.face(location.face);
  return to_world(planned, body.location_point(location) + radius * face.normal) + height;
}

void Replayer::hold_where_it_is(int s, const Pose& planned, const Eigen::Vector3d& height) {
  Slot& slot = slots_[static_cast<std::size_t>(s)];
  slot.guarding = false;
  const FingerLocation& location = slot.target.finger->location;
  const Eigen::Vector3d center = world_.finger_state(s).center;
  const Eigen::Vector3d shift =
      center - planned_contact_center(body_, plan_.scene.fingers.radius, planned, location, height);
  slot.guard = Slot::Guard{location, center, pose_transform(planned).linear().transpose() * shift};
}

void Replayer::stop_guard(int s, double t, const Pose& planned, const Eigen::Vector3d& height,
                          bool contact) {
  hold_where_it_is(s, planned, height);
  const Slot::Guard& guard = *slots_[static_cast<std::size_t>(s)].guard;
  const Eigen::Matrix3d rotation = pose_transform(planned).linear();
  const Eigen::Vector3d shift = rotation * guard.shift;
  const double remaining = shift.dot(rotation * body_.face(guard.location.face).normal);
  guarded_stops_.push_back({t, s, schedule_.segment_at(t), remaining, shift.norm(), contact});
}

// Creeps along the normal of the simulated face (blending over from the planned approach line on
// the way down to the guard distance) and holds where it first touches.
void Replayer::guarded_approach(int s, double t, const Pose& planned, const ObjectState& object,
                                const Eigen::Vector3d& height) {
  Slot& slot = slots_[static_cast<std::size_t>(s)];
  if (slot.guard) {
    slot.target.center = slot.guard->stop_center;
    return;
  }
  slot.guarding = true;
  const FingerLocation& location = slot.target.finger->location;
  const Face& face = body_.face(location.face);
  const double radius = plan_.scene.fingers.radius;
  // Aimed a hair inside the face, so that touching, not the end of the approach, stops it.
  const double gap = slot.target.gap - 2 * options_.guard_tolerance;
  const Eigen::Vector3d on_object =
      object.object_to_world * (body_.location_point(location) + (radius + gap) * face.normal);
  const double guard = schedule_.guard_distance();
  const double descent = options_.schedule.approach_gap - guard;
  const double blend =
      descent > 0.0
          ? std::clamp((options_.schedule.approach_gap - slot.target.gap) / descent, 0.0, 1.0)
          : 1.0;
  slot.target.center += blend * (on_object - slot.target.center);
  const FaceRelation relation =
      relate_to_face(body_, location.face, radius, world_.finger_state(s), object);
  const bool touching =
      slot.contact_points > 0 && slot.contact_distance <= options_.guard_tolerance;
  if (touching || relation.gap <= options_.guard_tolerance) {
    stop_guard(s, t, planned, height, true);
    slot.target.center = slot.guard->stop_center;
  }
}

void Replayer::guard_target(int s, double t, const Pose& planned, const ObjectState& object,
                            const Eigen::Vector3d& height) {
  Slot& slot = slots_[static_cast<std::size_t>(s)];
  const motion::FingerTarget& target = slot.target;
  const bool on_face = target.finger && (target.phase == motion::FingerPhase::kApproach ||
                                         target.phase == motion::FingerPhase::kEngaged ||
                                         target.phase == motion::FingerPhase::kLift);
  if (!on_face || (slot.guard && !(slot.guard->location == target.finger->location))) {
    slot.guard.reset();
    slot.guarding = false;
  }
  if (!on_face) return;
  if (target.phase == motion::FingerPhase::kApproach && !target.force_controlled()) {
    guarded_approach(s, t, planned, object, height);
    return;
  }
  if (slot.guarding) stop_guard(s, t, planned, height, false);  // the approach ran out of time
  if (slot.guard) slot.target.center += pose_transform(planned).linear() * slot.guard->shift;
}

}  // namespace graspless::sim
