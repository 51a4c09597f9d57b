#pragma once

#include <Eigen/Core>
#include <optional>
#include <string_view>
#include <vector>

#include "graspless/model/plan.hpp"

// The vocabulary of a replay's timing: segments, finger phases and targets.
namespace graspless::motion {

// Timing of a replay. Everything the validator needs to recompute the planned motion at a trace
// time; it is stored in the trace.
struct ScheduleOptions {
  double speed = 1.0;  // cruise speed of a move, in the planner's metric d per second
  // s to reach (and to leave) cruise speed, smoothly; at least the ramp whose peak inertial
  // force m a = 1.5 m speed / ramp stays within the planner's disturbance margin z_min, so
  // that the motion is quasi-static in the sense the plan was checked for.
  double ramp_time = 1.0;
  // A move comes to rest (smoothly) wherever its path turns by more than this in the planner's
  // metric: rounding such a corner at cruise speed would change the velocity within one tick, a
  // knock no quasi-static plan accounts for (a 147-degree corner gave a finger 175 N).
  double corner_angle_deg = 1.0;
  double approach_gap = 0.5;   // fingers approach a face from this distance off it
  double lift_distance = 0.5;  // and lift off it by this distance
  double unload_time = 0.3;    // s to ramp force-controlled fingers down before a regrasp
  double lift_time = 0.3;
  double travel_speed = 5.0;  // length units per second while carried to the new location
  double min_travel_time = 0.3;
  double approach_time = 0.5;  // s to come from approach_gap to guard_distance off the face
  // The last guard_distance of an approach is a guarded move at guard_speed: the finger creeps
  // onto the face of the object where it actually is and stops at first contact, so a slightly
  // displaced object is touched, not hit. Zero for either gives the plain approach.
  double guard_distance = 0.05;
  double guard_speed = 0.1;  // length units per second
  double press_time = 0.5;   // s to ramp force-controlled fingers up to their command
  double hold_time = 0.3;    // s of rest after the fingers are placed
  double final_hold_time = 0.5;
};

enum class SegmentKind {
  kSettle,   // fingers approach and press on at the start
  kMove,     // consecutive moves with the same fingers and modes
  kRegrasp,  // fingers change (a regrasp waypoint, or a change of mode between moves)
  kHold,     // rest at the end
};

const char* to_string(SegmentKind kind);
std::optional<SegmentKind> segment_kind_from_string(std::string_view text);

struct Segment {
  int index = 0;
  SegmentKind kind = SegmentKind::kSettle;
  double start_time = 0.0;
  double end_time = 0.0;
  // Plan waypoints the segment covers: for a move the moves themselves, for the others the waypoint
  // at which the object rests.
  int first_waypoint = 0;
  int last_waypoint = 0;

  double duration() const { return end_time - start_time; }
};

// What one finger slot is asked to do at one instant.
enum class FingerPhase {
  kAbsent,    // no finger: parked, touching nothing
  kLift,      // leaving its old location along the face normal
  kTravel,    // carried to the new location, touching nothing
  kApproach,  // moving onto the face along its normal
  kEngaged,   // on the face: position-controlled, or pressing with its commanded force
};

const char* to_string(FingerPhase phase);

struct FingerTarget {
  FingerPhase phase = FingerPhase::kAbsent;
  // The finger the slot is working for: its old location while lifting, else the new one.
  std::optional<PlannedFinger> finger;
  // Where the centre should be (world): the planned contact point's sphere centre moved `gap` along
  // the face normal, at the planned object pose; velocity is its time derivative. While
  // approaching, gap falls from approach_gap to guard_distance and then, at guard_speed, to zero.
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  double gap = 0.0;
  // Commanded normal force now (force-controlled and engaged; ramped while pressing or unloading).
  double normal_force = 0.0;

  bool force_controlled() const { return finger && finger->control.mode == ControlMode::kForce; }
};

}  // namespace graspless::motion
