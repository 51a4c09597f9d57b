#pragma once

#include <vector>

#include "graspless/model/pose.hpp"
#include "graspless/motion/schedule_types.hpp"

namespace graspless::motion {

// What a replay executes, as a robot controller would be told it: at every instant the planned
// object pose and each finger slot's target (phase, location, mode, centre, velocity, commanded
// force). The Schedule computes it from a plan; a CommandTrajectory reads it back from an
// exported file, so both drive the same replay.
class CommandSource {
 public:
  virtual ~CommandSource() = default;

  virtual const std::vector<Segment>& segments() const = 0;
  virtual double duration() const = 0;
  virtual int slot_count() const = 0;
  virtual const ScheduleOptions& options() const = 0;
  // The guarded part of an approach (see ScheduleOptions::guard_distance).
  virtual double guard_distance() const = 0;
  virtual int segment_at(double t) const = 0;
  virtual Pose planned_pose(double t) const = 0;
  virtual FingerTarget finger_target(int slot, double t) const = 0;

 protected:
  CommandSource() = default;
  CommandSource(const CommandSource&) = default;
  CommandSource(CommandSource&&) = default;
  CommandSource& operator=(const CommandSource&) = default;
  CommandSource& operator=(CommandSource&&) = default;
};

}  // namespace graspless::motion
