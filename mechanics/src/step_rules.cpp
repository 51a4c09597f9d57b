// The planner's step rules beyond z (docs/mechanics.md, "What the planner requires beyond z"):
// the horizontal fingertip friction, the determinate forces over the planned and strayed step
// directions, and lighter commands when the chosen ones leave too much to chance.
#include <algorithm>
#include <array>

#include "preconditions.hpp"
#include "stability_impl.hpp"

namespace graspless::mechanics {

void StabilityEvaluator::Impl::load_planar(const Pose& pose, const Eigen::Vector3d& step,
                                           std::span<const FingerLocation> fingers) {
  load_planar_fingers(fingers);
  load_planar_step(WorldToObject(pose), step);
}

void StabilityEvaluator::Impl::load_planar_fingers(std::span<const FingerLocation> fingers) {
  planar_finger_generators.clear();
  model.append_finger_generators(fingers, planar_finger_generators, model.balance_friction());
  planar_finger_count = static_cast<int>(fingers.size());
}

void StabilityEvaluator::Impl::load_planar_step(const WorldToObject& to_object,
                                                const Eigen::Vector3d& step) {
  model.build_floor_generators(to_object, step, planar_generators);
  planar_generators.insert(planar_generators.end(), planar_finger_generators.begin(),
                           planar_finger_generators.end());
}

std::optional<bool> StabilityEvaluator::Impl::planar_equilibrium(
    std::span<const FingerControl> controls) {
  planar_corners.load_step(planar_generators, planar_finger_count);
  planar_corners.set_controls(controls);
  const CornerEvaluation::Outcome outcome = planar_corners.undisturbed();
  if (outcome == CornerEvaluation::Outcome::kFailed) return std::nullopt;
  return outcome == CornerEvaluation::Outcome::kSolved;
}

bool StabilityEvaluator::Impl::force_range(std::span<const FingerControl> controls,
                                           double stop_below, ForceRange& range) {
  SpreadModel spread_model;
  spread_model.free_sliding_loads = scene.planner.rules.determinate_support;
  const ForceSpread& spread =
      spread_solver.solve(planar_generators, controls, spread_model, stop_below);
  range.equilibrium = spread.outcome == ForceSpread::Outcome::kSolved;
  range.margin = range.equilibrium ? spread.margin : kInfeasibleZ;
  range.lowest.clear();
  range.highest.clear();
  range.support.reset();
  if (range.equilibrium) {
    range.lowest.assign(spread.lowest.begin(), spread.lowest.end());
    range.highest.assign(spread.highest.begin(), spread.highest.end());
    range.support = spread.lowest_support;
  }
  return spread.nonnegative_point;
}

ForceRange StabilityEvaluator::Impl::step_force_range(const Pose& pose, const Eigen::Vector3d& step,
                                                      std::span<const FingerLocation> fingers,
                                                      std::span<const FingerControl> controls,
                                                      double stop_below) {
  ForceRange& combined = combined_range_scratch;
  ForceRange& range = force_range_scratch;
  bool started = false;
  const auto widen = [&] {
    if (started) {
      merge_force_ranges(combined, range);
    } else {
      combined = range;
      started = true;
    }
  };
  planned_balance_shown = false;
  load_planar_fingers(fingers);
  const WorldToObject to_object(pose);
  for (const Eigen::Vector3d& strayed : model.strayed_steps(step)) {
    load_planar_step(to_object, strayed);
    force_range(controls, stop_below, range);
    widen();
    if (combined.margin < stop_below) break;
  }
  load_planar_step(to_object, step);
  if (started && combined.margin < stop_below) return combined;
  planned_balance_shown = force_range(controls, stop_below, range);
  widen();
  return combined;
}

bool StabilityEvaluator::Impl::holds_with_horizontal_friction(
    const Pose& pose, const Eigen::Vector3d& step, std::span<const FingerLocation> fingers,
    std::span<const FingerControl> controls) {
  load_planar(pose, step, fingers);
  if (const std::optional<bool> holds = planar_equilibrium(controls)) return *holds;
  return with_reference([&](ReferenceStabilityEvaluator& reference) {
    return reference.holds_without_vertical_friction(pose, step, fingers, controls);
  });
}

bool StabilityEvaluator::Impl::presses_from_above(std::span<const FingerLocation> fingers) const {
  return std::any_of(fingers.begin(), fingers.end(),
                     [&](const FingerLocation& f) { return model.on_top_face(f); });
}

bool StabilityEvaluator::Impl::drag_carried_by_pushers(const Pose& pose,
                                                       const Eigen::Vector3d& step,
                                                       std::span<const FingerLocation> fingers,
                                                       std::span<const FingerControl> controls) {
  model.build_generators(pose, step, fingers, drag_generators,
                         ContactModel::FingerFriction::kHorizontalWithoutPressingFriction);
  drag_corners.load_step(drag_generators, static_cast<int>(fingers.size()));
  drag_corners.set_controls(controls);
  const CornerEvaluation::Outcome outcome = drag_corners.undisturbed();
  if (outcome != CornerEvaluation::Outcome::kFailed) {
    return outcome == CornerEvaluation::Outcome::kSolved;
  }
  return with_reference([&](ReferenceStabilityEvaluator& reference) {
    return reference.holds_without_pressing_friction(pose, step, fingers, controls);
  });
}

bool StabilityEvaluator::Impl::undisturbed_rules_hold(const Pose& pose, const Eigen::Vector3d& step,
                                                      std::span<const FingerLocation> fingers,
                                                      std::span<const FingerControl> controls) {
  const StepRules& rules = scene.planner.rules;
  if (rules.horizontal_finger_friction &&
      !holds_with_horizontal_friction(pose, step, fingers, controls)) {
    return false;
  }
  return !rules.pushers_carry_the_drag || !presses_from_above(fingers) ||
         drag_carried_by_pushers(pose, step, fingers, controls);
}

bool StabilityEvaluator::Impl::lighter_commands(const Pose& pose, const Eigen::Vector3d& step,
                                                std::span<const FingerLocation> fingers,
                                                double z_min, StabilityResult& result,
                                                ForceRange& range) {
  constexpr std::array<double, 5> kScales = {0.7, 0.5, 0.35, 0.25, 0.15};
  const bool any_force = std::any_of(result.controls.begin(), result.controls.end(),
                                     [](const auto& c) { return c.mode == ControlMode::kForce; });
  if (!any_force) return false;
  load(pose, step, fingers);
  for (const double scale : kScales) {
    std::vector<FingerControl> lighter = result.controls;
    for (FingerControl& c : lighter) c.normal_force *= scale;
    const CornerEvaluation& e = fixed(lighter, z_min);
    if (e.outcome != CornerEvaluation::Outcome::kSolved || !e.complete || e.z < z_min) continue;
    const double z = e.z;
    if (!undisturbed_rules_hold(pose, step, fingers, lighter)) continue;
    ForceRange lighter_range;
    if (scene.planner.rules.determinate_forces) {
      lighter_range = step_force_range(pose, step, fingers, lighter, z_min);
      if (lighter_range.margin < z_min) continue;
    }
    result = StabilityResult(z, std::move(lighter));
    range = std::move(lighter_range);
    return true;
  }
  return false;
}

bool StabilityEvaluator::Impl::ceilings_bind(std::span<const FingerLocation> fingers) {
  const std::vector<double>& bounds = planning_ceilings(fingers);
  return std::any_of(bounds.begin(), bounds.end(),
                     [&](double c) { return c < model.max_normal_force(); });
}

const std::vector<double>& StabilityEvaluator::Impl::planning_ceilings(
    std::span<const FingerLocation> fingers) {
  if (!std::equal(fingers.begin(), fingers.end(), ceiling_fingers.begin(), ceiling_fingers.end())) {
    ceilings = model.planning_command_ceilings(fingers);
    ceiling_fingers.assign(fingers.begin(), fingers.end());
  }
  return ceilings;
}

bool StabilityEvaluator::Impl::reaches_without_ceilings(const Pose& pose,
                                                        const Eigen::Vector3d& step,
                                                        std::span<const FingerLocation> fingers,
                                                        double z_min) {
  load(pose, step, fingers);
  const auto selection = select_modes(fingers, z_min, {}, {}, /*any_reaching=*/true);
  return selection.outcome == ModeSelection::Outcome::kBest && selection.result.z >= z_min;
}

StabilityResult StabilityEvaluator::evaluate_step(const Pose& pose, const Eigen::Vector3d& step,
                                                  std::span<const FingerLocation> fingers,
                                                  double z_min,
                                                  std::span<const FingerControl> previous,
                                                  StepZ wanted) {
  const StepRules& rules = impl_->scene.planner.rules;
  StabilityResult result = step_controls(pose, step, fingers, z_min, previous, wanted);
  const auto refuse = [&](StepOutcome outcome) {
    result.z = kInfeasibleZ;
    result.z_is_lower_bound = false;
    result.outcome = outcome;
    return result;
  };
  if (result.z < z_min) {
    result.outcome = result.z < 0.0 ? StepOutcome::kNoEquilibrium : StepOutcome::kBelowZMin;
    if (impl_->ceilings_bind(fingers) &&
        impl_->reaches_without_ceilings(pose, step, fingers, z_min)) {
      result.outcome = StepOutcome::kPinchCeiling;
    }
    return result;
  }
  const bool drag_rule = rules.pushers_carry_the_drag && impl_->presses_from_above(fingers);
  // Without the drag rule the force range comes first: the balance it solves for the planned
  // step, when it is a determinate one without pulling loads and the margin holds, is one the
  // vertical-friction rule's LP has, and that LP is not solved. The outcome is the same.
  std::optional<ForceRange> range;
  if (rules.determinate_forces && !drag_rule) {
    range = impl_->step_force_range(pose, step, fingers, result.controls, z_min);
  }
  // (The margin at least 0 too: it keeps each position finger's force within [0, Nmax].)
  const bool friction_shown =
      range && range->margin >= std::max(z_min, 0.0) && impl_->planned_balance_shown;
  if (rules.horizontal_finger_friction && !friction_shown &&
      !impl_->holds_with_horizontal_friction(pose, step, fingers, result.controls)) {
    return refuse(StepOutcome::kVerticalFriction);
  }
  // Pushers that cannot carry the drag alone at the chosen commands may at lighter ones, which
  // lower the floor friction a press adds.
  if (drag_rule && !impl_->drag_carried_by_pushers(pose, step, fingers, result.controls)) {
    ForceRange lighter_range;
    if (!impl_->lighter_commands(pose, step, fingers, z_min, result, lighter_range)) {
      return refuse(StepOutcome::kPressingDrag);
    }
    if (rules.determinate_forces) result.forces = std::move(lighter_range);
    return result;
  }
  if (rules.determinate_forces) {
    if (!range) range = impl_->step_force_range(pose, step, fingers, result.controls, z_min);
    if (range->margin < z_min &&
        !impl_->lighter_commands(pose, step, fingers, z_min, result, *range)) {
      return refuse(StepOutcome::kIndeterminate);
    }
    result.forces = std::move(*range);
  }
  return result;
}
StepOutcome StabilityEvaluator::check_rules(const Pose& pose, const Eigen::Vector3d& step,
                                            std::span<const FingerLocation> fingers,
                                            std::span<const FingerControl> controls, double z_min,
                                            std::optional<ForceRange>& range) {
  const StepRules& rules = impl_->scene.planner.rules;
  range.reset();
  if (!impl_->model.planning_controls_admissible(fingers, controls,
                                                 impl_->planning_ceilings(fingers))) {
    return StepOutcome::kPinchCeiling;
  }
  if (rules.horizontal_finger_friction &&
      !impl_->holds_with_horizontal_friction(pose, step, fingers, controls)) {
    return StepOutcome::kVerticalFriction;
  }
  if (rules.pushers_carry_the_drag && impl_->presses_from_above(fingers) &&
      !impl_->drag_carried_by_pushers(pose, step, fingers, controls)) {
    return StepOutcome::kPressingDrag;
  }
  if (!rules.determinate_forces) return StepOutcome::kAccepted;
  range = impl_->step_force_range(pose, step, fingers, controls, -kZCap);
  return range->margin < z_min ? StepOutcome::kIndeterminate : StepOutcome::kAccepted;
}
ForceRange StabilityEvaluator::force_range(const Pose& pose, const Eigen::Vector3d& step,
                                           std::span<const FingerLocation> fingers,
                                           std::span<const FingerControl> controls) {
  require_one_per_finger(fingers.size(), controls.size(), "force_range: controls");
  return impl_->step_force_range(pose, step, fingers, controls, -kZCap);
}

}  // namespace graspless::mechanics
