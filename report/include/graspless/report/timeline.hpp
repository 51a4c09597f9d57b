#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "graspless/model/control.hpp"
#include "graspless/model/plan.hpp"
#include "graspless/motion/schedule.hpp"
#include "graspless/motion/trace.hpp"

namespace graspless::report {

// One finger slot at one instant, as the pictures show it.
struct FingerState {
  bool present = false;  // false: the slot holds no finger (nothing is drawn)
  motion::FingerPhase phase = motion::FingerPhase::kAbsent;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  std::optional<ControlMode> mode;
  // On its face (position-controlled or pressing), as opposed to lifting, travelling or
  // approaching during a regrasp.
  bool on_face = false;
  // The simulated normal force (a replay) or the commanded one (the planned motion).
  double normal_force = 0.0;
  std::optional<double> commanded_force;  // force-controlled fingers only
};

struct MotionState {
  double time = 0.0;
  int segment = 0;
  motion::Pose6 object;   // what is shown: the simulated pose of a replay, else the planned one
  motion::Pose6 planned;  // the plan's pose at this time
  std::vector<FingerState> fingers;  // one per finger slot
};

// The motion a video shows, as a function of time: the replay of a trace (interpolated between its
// samples), or, without a trace, the planned motion at the replay's timing (motion::Schedule: moves
// at 1 d-unit per second of the scene's planner.weights metric with smooth starts and stops,
// regrasps lifting, carrying and pressing the fingers on). Keeps references to the plan and the
// trace, which must outlive it.
class MotionTimeline {
 public:
  // Throws InputError when the plan cannot be scheduled or the trace does not belong to it.
  MotionTimeline(const Plan& plan, const motion::Trace* trace);

  bool replayed() const { return trace_ != nullptr; }
  const Plan& plan() const { return *plan_; }
  const motion::Trace* trace() const { return trace_; }
  const motion::Schedule& schedule() const { return schedule_; }
  // The trace's segments for a replay (which may have stopped early), else the schedule's.
  const std::vector<motion::Segment>& segments() const;
  double duration() const;

  // The state at time t (clamped to [0, duration()]).
  MotionState at(double t) const;
  // Object positions (footprint centroid) of the replay from the start up to time t, thinned to
  // steps of a small fraction of the field; empty for the planned motion.
  std::vector<Eigen::Vector2d> simulated_path_until(double t) const;
  // "settle", "move", "regrasp" or "hold".
  std::string action_at(double t) const;

 private:
  MotionState planned_state(double t) const;
  MotionState replayed_state(double t) const;

  const Plan* plan_;
  const motion::Trace* trace_;
  motion::Schedule schedule_;
  // Thinned simulated path and the time of each point.
  std::vector<Eigen::Vector2d> path_points_;
  std::vector<double> path_times_;
};

// Object frame to world of a 6-D pose (ZYX Euler angles).
Eigen::Isometry3d pose6_transform(const motion::Pose6& pose);

// Bounds on a video, checked before its first frame is drawn. Speeds outside [1e-3, 1e3] seconds
// of motion per second of video are no use to anyone watching (and the frame count of the slow
// end overflows); half an hour of video at 30 fps is 54,000 frames, about an hour of software
// rendering, the most a report should ever ask for.
inline constexpr double kMinPlaybackSpeed = 1e-3;
inline constexpr double kMaxPlaybackSpeed = 1e3;
inline constexpr double kMaxVideoSeconds = 1800.0;
// Without a chosen speed a video lasts at most this long: a long replay plays faster.
inline constexpr double kDefaultVideoSeconds = 30.0;

// Real time for motions up to kDefaultVideoSeconds, else the speed that plays them in that long.
double default_playback_speed(double motion_s);

// Empty when a video of `motion_s` seconds of motion played at `playback_speed` stays within those
// bounds, else why not (with the speed that would fit).
std::string video_length_problem(double motion_s, double playback_speed);

// Frames of a video of `duration_s` seconds at `fps`: one at t = 0, 1/fps, ... and one more if the
// last of those falls short of the end, so the final state is always shown.
int video_frame_count(double duration_s, int fps);
// Time shown by frame `index` of such a video.
double video_frame_time(int index, double duration_s, int fps);

}  // namespace graspless::report
