#pragma once

#include <Eigen/Core>
#include <optional>
#include <string_view>
#include <vector>

#include "graspless/model/body.hpp"
#include "graspless/model/plan.hpp"
#include "graspless/model/pose.hpp"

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

// The planned motion of a replay as a function of time: the object pose and what every
// finger slot does. Pure kinematics, no physics; the replay and the validator share it.
class Schedule {
 public:
  // Throws InputError when the plan cannot be replayed (empty path, bad faces, too many fingers).
  Schedule(const Plan& plan, const ScheduleOptions& options);
  ~Schedule();
  Schedule(const Schedule&);
  Schedule(Schedule&&) noexcept;
  Schedule& operator=(const Schedule&);
  Schedule& operator=(Schedule&&) noexcept;

  const std::vector<Segment>& segments() const { return segments_; }
  double duration() const;
  int slot_count() const { return slot_count_; }
  const ScheduleOptions& options() const { return options_; }
  // The guarded part of an approach: options().guard_distance, no more than approach_gap, and
  // zero when there is no guarded part.
  double guard_distance() const;
  // The ramp the moves use: options().ramp_time, or longer (see ScheduleOptions::ramp_time).
  double ramp_time() const { return ramp_time_; }

  // Index of the segment running at time t (clamped to the first and last).
  int segment_at(double t) const;
  Pose planned_pose(double t) const;
  FingerTarget finger_target(int slot, double t) const;

  // The planned finger of a slot during a move segment (nullopt when the slot is unused).
  std::optional<PlannedFinger> move_finger(int segment, int slot) const;

 private:
  struct Motion;
  struct Transition;
  struct Phase;

  Pose move_pose(const Motion& motion, double local_time) const;
  FingerTarget transition_target(const Transition& transition, int slot, double local_time) const;
  double approach_gap(const Transition& transition, double local_time) const;
  FingerTarget engaged_target(const Pose& pose, const PlannedFinger& finger, double force) const;
  FingerTarget moving_target(const Pose& pose, const PlannedFinger& finger, FingerPhase phase,
                             double gap) const;
  FingerTarget target_at(int slot, double t) const;
  Eigen::Vector3d sphere_center_world(const Pose& pose, const PlannedFinger& finger,
                                      double gap) const;
  void add_transition(SegmentKind kind, int waypoint,
                      const std::vector<std::optional<PlannedFinger>>& to);
  Eigen::Vector3d slot_start(const Transition& transition, std::size_t slot) const;
  void time_phases(Transition& transition, SegmentKind kind) const;
  void push_segment(SegmentKind kind, int first, int last, double duration, int detail);
  void add_legs(Motion& motion) const;
  void add_move(int first, int last);
  void add_final_hold(int waypoint);
  void build(const Plan& plan);

  ScheduleOptions options_;
  Body body_;
  double finger_radius_ = 0.0;
  Eigen::Vector3d weights_;
  double ramp_time_ = 0.0;  // the ramp moves use (see ScheduleOptions::ramp_time)
  int slot_count_ = 0;
  std::vector<Waypoint> path_;
  std::vector<Segment> segments_;
  // Per segment: exactly one of these is used (moves use Motion, the others Transition).
  std::vector<int> detail_index_;
  std::vector<Motion> motions_;
  std::vector<Transition> transitions_;
  // While building: the fingers on the object, where unused slots wait, and the time so far.
  std::vector<std::optional<PlannedFinger>> current_;
  std::vector<std::optional<Eigen::Vector3d>> parks_;
  double clock_ = 0.0;
};

// Smooth start, cruise and stop along a path of length `length` (the replay: quasi-static speed).
// The speed rises from 0 to `speed` over `ramp_time` with a smoothstep profile (continuous
// acceleration), cruises and comes down the same way; a path too short to reach `speed` uses the
// same peak acceleration and never cruises.
class MotionProfile {
 public:
  MotionProfile() = default;
  MotionProfile(double length, double speed, double ramp_time);

  double duration() const { return duration_; }
  double length() const { return length_; }
  double peak_speed() const { return peak_speed_; }
  // Distance travelled after time t (0 before, length after).
  double distance_at(double t) const;

 private:
  double length_ = 0.0;
  double peak_speed_ = 0.0;
  double ramp_ = 0.0;
  double duration_ = 0.0;
};

// Smoothstep 3x^2 - 2x^3 of x clamped to [0, 1].
double smoothstep(double x);

}  // namespace graspless::motion
