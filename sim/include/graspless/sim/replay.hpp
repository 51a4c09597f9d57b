#pragma once

#include <functional>

#include "graspless/model/plan.hpp"
#include "graspless/motion/command_trajectory.hpp"
#include "graspless/motion/schedule.hpp"
#include "graspless/motion/trace.hpp"

// Replay of a plan in Bullet.
//
// The timeline comes from Schedule: a settle (fingers approach and press on), one segment per run
// of moves with the same fingers and modes (smooth start, cruise at `schedule.speed` d-units per
// second, smooth stop, and a smooth stop and start at every corner of its path), a regrasp segment
// wherever fingers change (force-controlled fingers unload, moving fingers lift off, travel
// touching nothing, approach and press on; fingers that only change mode switch in place) and a
// final hold. Trace finger i is finger slot i: a finger that stays where it is across a regrasp
// keeps its slot, whatever order the plan lists it in.
namespace graspless::sim {

// Gains of the hybrid position/force controller of a force-controlled finger. Given as
// bandwidths of the finger sphere alone, so they scale with its mass.
struct ForceFingerGains {
  double tangential_bandwidth = 150.0;  // rad/s, stiff PD on the planned path along the face
  double normal_bandwidth = 60.0;       // rad/s, limits how fast the finger closes a gap
  double damping_ratio = 1.0;
};

// When a replay counts as blown up and stops (recorded in the trace, never a crash).
struct BlowUpLimits {
  double max_object_speed = 25.0;          // length units per second
  double max_object_angular_speed = 50.0;  // rad/s
  // The finger's sphere reaching further than this share of its radius into the object.
  double max_finger_penetration = 0.5;
  // A finger pressing with more than this many times the scene's max_normal_force: a kinematic
  // finger is squeezing the object against something (an obstacle, another finger) and would
  // push through it.
  double max_finger_force_factor = 20.0;
  // Allowed distance of the object frame's origin outside the field, in footprint radii.
  double field_margin = 1.0;
};

struct ReplayOptions {
  double time_step = 1e-3;
  int solver_iterations = 100;
  double sample_rate = 100.0;  // trace samples per simulated second
  double finger_mass = 0.1;    // of a force-controlled finger sphere
  // A finger counts as in contact up to this distance from the face. Position-controlled fingers
  // follow the plan while the object lags it by millimetres, so a strict zero would report those
  // hairline gaps as contact loss.
  double contact_tolerance = 0.01;
  // Position-controlled fingers approach guarded (see ScheduleOptions::guard_distance): they
  // creep along the normal of the face where the simulated object is, stop at first contact (a
  // contact point or a gap below guard_tolerance) and from then on follow their planned path
  // shifted by where they stopped. Off, they approach the planned face open-loop.
  bool guarded_approach = true;
  double guard_tolerance = 1e-4;
  motion::ScheduleOptions schedule;
  ForceFingerGains gains;
  BlowUpLimits limits;
  double max_wall_time_s = 0.0;      // stop (recorded) after this long; 0 means no limit
  double progress_interval_s = 1.0;  // simulated seconds between progress reports
};

struct ReplayProgress {
  double sim_time = 0.0;
  double duration = 0.0;  // total simulated time of the replay
  int segment = 0;
  int segment_count = 0;
  double wall_time_s = 0.0;
};

using ProgressCallback = std::function<void(const ReplayProgress&)>;

// Replays a plan in Bullet and records the trace. A blow-up stops the replay and is
// recorded in the trace; a plan that cannot be replayed (e.g. an empty path) throws InputError.
motion::Trace replay_plan(const Plan& plan, const ReplayOptions& options = {},
                          const ProgressCallback& progress = {});

// Replays the commands of an exported trajectory instead of the plan's own schedule: what a
// robot would execute from the exported file. The trajectory must come from this plan and be
// sampled at the replay's tick rate (1 / options.time_step); then the trace is the one
// replay_plan records with the trajectory's timing. Throws InputError naming the key otherwise.
motion::Trace replay_commands(const Plan& plan, const motion::CommandTrajectory& commands,
                              ReplayOptions options = {}, const ProgressCallback& progress = {});

}  // namespace graspless::sim
