#pragma once

#include <Eigen/Core>
#include <optional>
#include <string_view>
#include <vector>

#include "graspless/model/body.hpp"
#include "graspless/model/plan.hpp"
#include "graspless/model/pose.hpp"
#include "graspless/motion/command_source.hpp"
#include "graspless/motion/schedule_types.hpp"

namespace graspless::motion {

// The planned motion of a replay as a function of time: the object pose and what every
// finger slot does. Pure kinematics, no physics; the replay and the validator share it.
class Schedule final : public CommandSource {
 public:
  // Throws InputError when the plan cannot be replayed (empty path, bad faces, too many fingers).
  Schedule(const Plan& plan, const ScheduleOptions& options);
  ~Schedule() override;
  Schedule(const Schedule&);
  Schedule(Schedule&&) noexcept;
  Schedule& operator=(const Schedule&);
  Schedule& operator=(Schedule&&) noexcept;

  const std::vector<Segment>& segments() const override { return segments_; }
  double duration() const override;
  int slot_count() const override { return slot_count_; }
  const ScheduleOptions& options() const override { return options_; }
  // The guarded part of an approach: options().guard_distance, no more than approach_gap, and
  // zero when there is no guarded part.
  double guard_distance() const override;
  // The ramp the moves use: options().ramp_time, or longer (see ScheduleOptions::ramp_time).
  double ramp_time() const { return ramp_time_; }

  // Index of the segment running at time t (clamped to the first and last).
  int segment_at(double t) const override;
  Pose planned_pose(double t) const override;
  FingerTarget finger_target(int slot, double t) const override;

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
