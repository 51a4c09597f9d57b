#pragma once

// The replay loop's state (replay.cpp) and its guarded approaches (guarded_approach.cpp).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "force_controller.hpp"
#include "graspless/model/body.hpp"
#include "graspless/model/thread_cpu_time.hpp"
#include "graspless/sim/bullet_world.hpp"
#include "graspless/sim/replay.hpp"

namespace graspless::sim {

using Clock = std::chrono::steady_clock;

inline FingerBodyMode body_mode_for(const motion::FingerTarget& target) {
  switch (target.phase) {
    case motion::FingerPhase::kAbsent:
    case motion::FingerPhase::kTravel:
      return FingerBodyMode::kGhost;
    case motion::FingerPhase::kLift:
      return FingerBodyMode::kKinematic;
    case motion::FingerPhase::kApproach:
    case motion::FingerPhase::kEngaged:
      return target.force_controlled() ? FingerBodyMode::kDynamic : FingerBodyMode::kKinematic;
  }
  return FingerBodyMode::kGhost;
}

inline motion::Pose6 pose6_of(const Eigen::Isometry3d& object_to_world) {
  const Eigen::Matrix3d r = object_to_world.linear();
  const Eigen::Vector3d p = object_to_world.translation();
  motion::Pose6 pose;
  pose.x = p.x();
  pose.y = p.y();
  pose.z = p.z();
  pose.yaw = std::atan2(r(1, 0), r(0, 0));
  pose.pitch = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  pose.roll = std::atan2(r(2, 1), r(2, 2));
  return pose;
}

inline bool finite(const Eigen::Vector3d& v) { return v.allFinite(); }

// Per finger slot: the body's current mode, what the schedule asks of it, and what has been
// measured since the last trace sample.
struct Slot {
  motion::FingerTarget target;
  // Without the guarded approach, a finger that leaves force control starts its kinematic path
  // where it actually is and blends onto the planned path, so the switch gives the object no
  // kick. With it, the finger holds where it is (Guard below).
  Eigen::Vector3d handover_offset = Eigen::Vector3d::Zero();
  double handover_start = 0.0;
  // Slip reference: where on the face the finger first touched in the current segment (and at
  // the current location: a regrasp changes it within its segment).
  int reference_segment = -1;
  FingerLocation reference_location;
  std::optional<Eigen::Vector2d> reference_uv;
  // Guarded approach: where the finger stopped, and its shift from the planned contact in the
  // planned object frame. Both hold while the finger stays at this location on the object.
  struct Guard {
    FingerLocation location;
    Eigen::Vector3d stop_center;
    Eigen::Vector3d shift;
  };
  std::optional<Guard> guard;
  bool guarding = false;  // creeping onto the face, no contact yet
  int contact_points = 0;
  double contact_distance = 1e300;
  // Accumulated since the last sample.
  double normal_sum = 0.0;
  double tangential_sum = 0.0;
  Eigen::Vector3d friction_sum = Eigen::Vector3d::Zero();
  int contact_ticks = 0;
  int ticks = 0;
  bool in_contact = false;
  double last_normal_force = 0.0;  // of the last step
};

class Replayer {
 public:
  // `commands` (a Schedule of the plan, or a trajectory exported from one) must outlive the
  // replayer.
  Replayer(const Plan& plan, const motion::CommandSource& commands, const ReplayOptions& options,
           const ProgressCallback& progress);
  motion::Trace run();

 private:
  void prepare_tick(double t_next);
  void guard_target(int slot, double t, const Pose& planned, const ObjectState& object,
                    const Eigen::Vector3d& height);
  void guarded_approach(int slot, double t, const Pose& planned, const ObjectState& object,
                        const Eigen::Vector3d& height);
  // Keeps the finger where it is relative to the object for as long as it stays at this
  // location (the planned contact shifted, as after a guarded stop).
  void hold_where_it_is(int slot, const Pose& planned, const Eigen::Vector3d& height);
  void stop_guard(int slot, double t, const Pose& planned, const Eigen::Vector3d& height,
                  bool contact);
  void apply_forces();
  void measure_contacts();
  std::optional<std::string> blow_up_reason() const;
  motion::TraceSample take_sample(double t);
  motion::FingerSample sample_finger(int slot, int segment, const ObjectState& object);
  void report_progress(double t, Clock::time_point started);

  const Plan& plan_;
  ReplayOptions options_;
  const ProgressCallback& progress_;
  Body body_;
  const motion::CommandSource& schedule_;
  BulletWorld world_;
  ForceController controller_;
  std::vector<Slot> slots_;
  std::vector<motion::GuardedStop> guarded_stops_;
};

}  // namespace graspless::sim
