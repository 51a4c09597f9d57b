#pragma once

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "graspless/model/body.hpp"
#include "graspless/model/control.hpp"
#include "graspless/model/pose.hpp"
#include "graspless/model/scene.hpp"
#include "graspless/model/step_outcome.hpp"

namespace graspless::mechanics {

struct StabilityResult {
  StabilityResult() = default;
  StabilityResult(double z_value, std::vector<FingerControl> chosen)
      : z(z_value), controls(std::move(chosen)) {}

  // Largest disturbance bound r (capped at kZCap); kInfeasibleZ when no equilibrium exists even
  // without disturbance.
  double z = kInfeasibleZ;
  std::vector<FingerControl> controls;  // one per finger, chosen modes and commands
  // evaluate_step only: why it was turned down, and (accepted with the determinate-forces
  // rule on) the force range at the returned controls.
  StepOutcome outcome = StepOutcome::kAccepted;
  std::optional<ForceRange> forces;
  // evaluate_step with StepZ::kAtLeastZMin only: z is z_min and stands for "at least z_min".
  bool z_is_lower_bound = false;
  bool feasible() const { return z >= 0.0; }
};

// How much of an accepted step's z evaluate_step computes.
enum class StepZ {
  kExact,  // z itself
  // Where the previous controls are kept, only that z >= z_min: each disturbance corner is shown
  // to reach z_min, none is solved for its own value. Outcome, controls and force range are those
  // of kExact (up to the last digits, where a warm start takes other pivots); evaluate_fixed()
  // gives the z when it is wanted (the search needs it only for the steps of the path it
  // returns).
  kAtLeastZMin,
};

// The quasi-static mechanics of docs/mechanics.md: equilibrium of one step and the stability z.
// Owns its LP solver; one evaluator per thread.
class StabilityEvaluator {
 public:
  StabilityEvaluator(const Scene& scene, const Body& body);
  ~StabilityEvaluator();
  StabilityEvaluator(StabilityEvaluator&&) noexcept;
  StabilityEvaluator& operator=(StabilityEvaluator&&) noexcept;

  // z with the given modes; commands of force-controlled fingers are optimised.
  StabilityResult evaluate_modes(const Pose& pose, const Eigen::Vector3d& step,
                                 std::span<const FingerLocation> fingers,
                                 std::span<const ControlMode> modes);

  // z with modes and commands fixed (what a plan checker recomputes).
  double evaluate_fixed(const Pose& pose, const Eigen::Vector3d& step,
                        std::span<const FingerLocation> fingers,
                        std::span<const FingerControl> controls);

  // Modes from the rules of docs/mechanics.md, trying each admissible choice; keeps the largest z.
  StabilityResult evaluate_auto(const Pose& pose, const Eigen::Vector3d& step,
                                std::span<const FingerLocation> fingers);

  // The planner's step check. With `previous` (controls of the step before), keeps those controls
  // when they still reach z_min, else keeps their modes when some commands under them reach z_min,
  // else chooses the modes by the largest z; the commands are then those reaching z_min closest
  // to the previous ones. When the step is accepted (z >= z_min) the returned z is the stability at
  // the returned controls. When it is rejected, z < z_min is only an upper bound on the best
  // stability (the search stops once no controls can reach z_min) and the controls need not attain
  // it.
  //
  // The planner's own rules (scene planner.step_rules, docs/mechanics.md) make it stricter than
  // z alone (z is still the model's, exact at the returned controls): the commands of fingers in
  // a pinch stay below ceilings (ContactModel::planning_command_ceilings); the undisturbed
  // equilibrium must also exist with only the horizontal part of the finger cones; and over
  // every equilibrium the model leaves open, at the planned and at strayed step directions,
  // every position finger's force stays inside (0, Nmax) by z_min (lighter commands are tried
  // before giving up). A step a rule refuses has z = kInfeasibleZ and `outcome` names the rule;
  // an accepted one carries its force range in `forces`. With StepZ::kAtLeastZMin an accepted
  // step that keeps `previous` may report z = z_min as a lower bound (z_is_lower_bound).
  StabilityResult evaluate_step(const Pose& pose, const Eigen::Vector3d& step,
                                std::span<const FingerLocation> fingers, double z_min,
                                std::span<const FingerControl> previous = {},
                                StepZ wanted = StepZ::kExact);

  // The normal-force range of every finger over the undisturbed equilibria at fixed controls,
  // with the floor and fingertip friction the planner's rules allow (what the determinate-forces
  // rule bounds, and what check-plan recomputes).
  ForceRange force_range(const Pose& pose, const Eigen::Vector3d& step,
                         std::span<const FingerLocation> fingers,
                         std::span<const FingerControl> controls);

  // The planner's rules beyond z at fixed controls, as the scene turns them on: the pinch
  // ceilings, the vertical-friction rule and the determinate-forces rule (margin >= z_min).
  // kAccepted when all hold, else the first that does not; `range` receives the force range
  // when the determinate-forces rule is on. What check-plan re-verifies.
  StepOutcome check_rules(const Pose& pose, const Eigen::Vector3d& step,
                          std::span<const FingerLocation> fingers,
                          std::span<const FingerControl> controls, double z_min,
                          std::optional<ForceRange>& range);

  // The admissible mode assignments of docs/mechanics.md for a finger set.
  std::vector<std::vector<ControlMode>> admissible_modes(
      std::span<const FingerLocation> fingers) const;
  // Whether a mode assignment obeys the rules.
  bool modes_admissible(std::span<const FingerLocation> fingers,
                        std::span<const ControlMode> modes) const;

  // Every LP solved so far: the corners, the command search, the rules' balances and force
  // ranges, and the reference's.
  std::int64_t lp_solves() const;
  // Calls the fast solver could not answer (a simplex iteration limit or a cutting-plane search
  // that did not converge) and handed to the GLPK reference formulation; expected to stay 0.
  std::int64_t reference_fallbacks() const;

 private:
  // evaluate_step() without the vertical-friction rule.
  StabilityResult step_controls(const Pose& pose, const Eigen::Vector3d& step,
                                std::span<const FingerLocation> fingers, double z_min,
                                std::span<const FingerControl> previous, StepZ wanted);

  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// One step with some fingers' modes fixed (`modes[i]` set) and the rest chosen by the rules,
// keeping the largest z (`graspless stability`). With every mode given they are evaluated as
// given, whether the rules allow them or not. Nothing when no assignment the rules allow agrees
// with the given modes.
std::optional<StabilityResult> evaluate_given_modes(
    StabilityEvaluator& evaluator, const Pose& pose, const Eigen::Vector3d& step,
    std::span<const FingerLocation> fingers, std::span<const std::optional<ControlMode>> modes);

}  // namespace graspless::mechanics
