#pragma once

// The parts a Schedule is built from (schedule_build.cpp) and evaluated on (schedule.cpp).
#include <Eigen/Core>
#include <algorithm>
#include <optional>
#include <vector>

#include "graspless/motion/schedule.hpp"

namespace graspless::motion {

using Slots = std::vector<std::optional<PlannedFinger>>;

// A move segment: the object slides along the waypoints' poses, leg by leg.
struct Schedule::Motion {
  // A stretch of the path between corners, with its own smooth start and stop.
  struct Leg {
    double start_time = 0.0;      // after the start of the move segment
    double start_distance = 0.0;  // path distance d where it starts
    MotionProfile profile;
  };

  std::vector<Leg> legs;
  std::vector<Pose> poses;                      // poses[0] is where the segment starts
  std::vector<double> distance;                 // cumulative d at each pose
  std::vector<double> theta;                    // unwrapped heading at each pose
  Slots fingers;                                // locations and modes; controls of the first step
  std::vector<std::vector<double>> step_force;  // [slot][step] commanded normal force
  std::vector<Eigen::Vector3d> park;            // where unused slots wait

  double duration() const {
    return legs.empty() ? 0.0 : legs.back().start_time + legs.back().profile.duration();
  }

  // Path distance covered after `local_time`.
  double distance_at(double local_time) const {
    if (legs.empty()) return 0.0;
    auto leg = std::upper_bound(legs.begin(), legs.end(), local_time,
                                [](double t, const Leg& l) { return t < l.start_time; });
    if (leg != legs.begin()) --leg;
    return leg->start_distance + leg->profile.distance_at(local_time - leg->start_time);
  }
};

// A settle, regrasp or hold: the object rests at `pose` while fingers change.
struct Schedule::Transition {
  Pose pose;
  Slots from;
  Slots to;
  std::vector<bool> changing;
  // Where each slot's finger starts travelling from (its lift-off point or park position); a
  // slot that ends unused waits there.
  std::vector<Eigen::Vector3d> travel_start;
  double unload_end = 0, lift_end = 0, travel_end = 0, approach_end = 0, press_end = 0, end = 0;
  double guard_start = 0;  // where the approach turns into the guarded creep
};

}  // namespace graspless::motion
