#pragma once

#include <optional>
#include <span>
#include <vector>

#include "graspless/mechanics/stability.hpp"
#include "graspless/model/body.hpp"
#include "graspless/model/collision.hpp"
#include "graspless/model/plan.hpp"
#include "graspless/model/scene.hpp"
#include "graspless/model/step_outcome.hpp"

namespace graspless::planner {

enum class MoveStop {
  kReached,          // every step was connectable
  kObjectCollision,  // the object would leave the field or hit an obstacle
  kFingerCollision,  // a finger sphere would hit the floor, an obstacle or another finger
  kUnstable,         // z below z_min (or no equilibrium at all)
  kFailedReplay,     // a step banned after a physics replay failed on it
};
const char* to_string(MoveStop stop);

// One connectable step: the pose it reaches and the controls and stability of the step.
struct MoveStep {
  Pose pose;
  std::vector<FingerControl> controls;
  // Unset when the check only showed z >= z_min (mechanics::StepZ::kAtLeastZMin).
  std::optional<double> z;
  std::optional<ForceRange> forces;  // with the determinate-forces rule
};

// The plan waypoint of one step, with the force ranges the step check found (and no z where
// the step has none).
Waypoint move_waypoint(std::span<const FingerLocation> fingers, const MoveStep& step);

struct MoveResult {
  int steps_planned = 0;                           // n = ceil(d / Delta)
  Eigen::Vector3d step = Eigen::Vector3d::Zero();  // s, what each step was checked with
  std::vector<MoveStep> steps;                     // the connectable prefix
  MoveStop stop = MoveStop::kReached;
  int steps_done() const { return static_cast<int>(steps.size()); }
  double failure_rate() const {
    return steps_planned == 0 ? 0.0 : 1.0 - static_cast<double>(steps_done()) / steps_planned;
  }
};

// A step the planner may no longer take because the physics replay of an earlier plan failed on
// it. It covers every step with the same fingers that starts within `radius` (in d) of `from` and,
// when `to` is set, ends within `radius` of it: a nearby step with those fingers would meet the
// same physics. Without `to` it covers every step leaving `from` with those fingers (the fingers
// could not be placed there). With `direction_tolerance` (radians, and `to` set) it covers, in
// addition, every step with those fingers anywhere whose direction in the object's frame is within
// that angle of the banned step's: the floor is the same everywhere and no plan touches an
// obstacle, so the same fingers moving the object the same way meet the same contact forces.
struct StepBan {
  Pose from;
  std::optional<Pose> to;
  std::vector<FingerLocation> fingers;
  double radius = 0.0;
  std::optional<double> direction_tolerance;

  bool covers(const Eigen::Vector3d& weights, const Pose& step_from, const Pose& step_to,
              std::span<const FingerLocation> step_fingers) const;
  // The part of the ban around `from` alone (what the replay actually showed).
  bool covers_nearby(const Eigen::Vector3d& weights, const Pose& step_from, const Pose& step_to,
                     std::span<const FingerLocation> step_fingers) const;
};

// A step's direction in the frame of the object at its start, scaled by the metric's weights.
Eigen::Vector3d step_direction_in_object(const Eigen::Vector3d& weights, const Pose& from,
                                         const Pose& to);

// Checks a straight move of the object with the fingers fixed on it, step by step, as far as it
// is connectable (the role of a motion validator).
class MoveChecker {
 public:
  MoveChecker(const Scene& scene, const Body& body, const CollisionChecker& collision,
              mechanics::StabilityEvaluator& stability);

  // Steps X_i = from + i s, s = (to - from) / n; the last step lands exactly on `to`.
  // `previous` are the controls in force before the move (empty when none). With
  // StepZ::kAtLeastZMin a step's z may be left unset (see MoveStep::z): exact_z() computes it.
  MoveResult check(const Pose& from, const Pose& to, std::span<const FingerLocation> fingers,
                   std::span<const FingerControl> previous,
                   mechanics::StepZ z = mechanics::StepZ::kExact);
  // The z of a step checked from `before` with step vector `step` (MoveResult::step) at the
  // controls it chose: what check() with StepZ::kExact reports, up to the last digits (another
  // warm start takes other pivots).
  double exact_z(const Pose& before, const Eigen::Vector3d& step,
                 std::span<const FingerLocation> fingers, std::span<const FingerControl> controls);

  // From now on, steps the ban covers fail (counted as StepOutcome::kFailedReplay).
  void ban(StepBan ban) { bans_.push_back(std::move(ban)); }
  const std::vector<StepBan>& bans() const { return bans_; }
  bool banned(const Pose& from, const Pose& to, std::span<const FingerLocation> fingers) const;
  bool banned_nearby(const Pose& from, const Pose& to,
                     std::span<const FingerLocation> fingers) const;

  std::int64_t step_checks() const { return outcomes_.total(); }
  // Time spent in the stability evaluator's step checks so far (PlanStats::step_check_s).
  double step_check_seconds() const { return step_check_seconds_; }
  // Every step check so far, by how it ended.
  const StepOutcomeCounts& step_outcomes() const { return outcomes_; }

 private:
  const Scene* scene_;
  const CollisionChecker* collision_;
  mechanics::StabilityEvaluator* stability_;
  StepOutcomeCounts outcomes_;
  std::vector<StepBan> bans_;
  double step_check_seconds_ = 0.0;
};

}  // namespace graspless::planner
