#include "graspless/mechanics/stability.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

#include "preconditions.hpp"
#include "stability_impl.hpp"

// The fast path of docs/mechanics.md. The LPs are those of reference_stability.cpp (GLPK), solved
// with the small dense simplex of dense_simplex.hpp: per corner when the commands are fixed
// (corner_solver.hpp), and by cutting planes over the shared commands otherwise
// (command_search.hpp). Whenever a solve fails the call is answered by the GLPK reference.

namespace graspless::mechanics {

namespace {

// Two z closer than this (relative) are a tie: the GLPK reference cannot order them either.
double tie_tolerance(double z) { return 1e-9 * std::max(1.0, std::abs(z)); }

bool has_force(std::span<const ControlMode> modes) {
  return std::find(modes.begin(), modes.end(), ControlMode::kForce) != modes.end();
}

std::vector<FingerControl> controls_of(std::span<const ControlMode> modes,
                                       std::span<const double> commands) {
  std::vector<FingerControl> controls;
  for (std::size_t i = 0; i < modes.size(); ++i) {
    const bool force = modes[i] == ControlMode::kForce;
    controls.push_back({modes[i], force && !commands.empty() ? commands[i] : 0.0});
  }
  return controls;
}

// Whether every force finger of `a` is one of `b` and b has more.
bool force_fingers_strictly_inside(std::span<const ControlMode> a, std::span<const ControlMode> b) {
  bool more = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i] == ControlMode::kForce && b[i] != ControlMode::kForce) return false;
    more = more || (b[i] == ControlMode::kForce && a[i] != ControlMode::kForce);
  }
  return more;
}

// The assignments worth solving, in the rules' order. One whose force fingers strictly contain
// another's is never better: a position finger may take any normal force in [0, Nmax] at each
// corner, which includes any one shared command. It also comes later in the rules' order, so
// the reference, which keeps the first largest z, would not pick it on a tie either.
std::vector<std::vector<ControlMode>> undominated(std::vector<std::vector<ControlMode>> all) {
  std::vector<std::vector<ControlMode>> kept;
  for (const auto& modes : all) {
    const bool dominated = std::any_of(all.begin(), all.end(), [&](const auto& other) {
      return force_fingers_strictly_inside(other, modes);
    });
    if (!dominated) kept.push_back(modes);
  }
  return kept;
}

// A start for the command search: the previous step's command where that finger was
// force-controlled, else the largest force (a firm grip is the usual optimum).
std::vector<double> search_start(std::span<const ControlMode> modes,
                                 std::span<const FingerControl> previous, double max_force) {
  std::vector<double> start(modes.size(), max_force);
  for (std::size_t i = 0; i < previous.size() && i < modes.size(); ++i) {
    if (previous[i].mode == ControlMode::kForce) start[i] = previous[i].normal_force;
  }
  return start;
}

}  // namespace

// The best z for one assignment, unless it is proven to be at most `give_up_at`.
StabilityEvaluator::Impl::ModeResult StabilityEvaluator::Impl::solve_modes(
    std::span<const ControlMode> modes, double give_up_at, std::span<const FingerControl> previous,
    std::span<const double> ceilings, double enough) {
  if (!has_force(modes)) {
    const auto controls = controls_of(modes, {});
    const CornerEvaluation& e = fixed(controls, give_up_at);
    switch (e.outcome) {
      case CornerEvaluation::Outcome::kFailed:
        return {ModeResult::Outcome::kFailed, {}};
      case CornerEvaluation::Outcome::kInfeasible:
        return {ModeResult::Outcome::kSolved, {kInfeasibleZ, controls}};
      case CornerEvaluation::Outcome::kSolved:
        break;
    }
    // An early stop leaves z as the smallest corner so far: an upper bound below give_up_at.
    const auto outcome = e.complete ? ModeResult::Outcome::kSolved : ModeResult::Outcome::kGaveUp;
    return {outcome, {e.z, controls}};
  }
  const auto start = search_start(modes, previous, model.max_normal_force());
  const CommandChoice choice = search.maximize(corners, modes, start, give_up_at, ceilings, enough);
  switch (choice.outcome) {
    case CommandChoice::Outcome::kFound:
      return {ModeResult::Outcome::kSolved, {choice.z, controls_of(modes, choice.commands)}};
    case CommandChoice::Outcome::kInfeasible:
      return {ModeResult::Outcome::kSolved, {kInfeasibleZ, controls_of(modes, {})}};
    case CommandChoice::Outcome::kGaveUp:
      return {ModeResult::Outcome::kGaveUp, {choice.upper_bound, controls_of(modes, {})}};
    case CommandChoice::Outcome::kFailed:
      break;
  }
  return {ModeResult::Outcome::kFailed, {}};
}

// The best admissible assignment, as the reference's evaluate_auto picks it (the first with the
// largest z), pruned by bounds. An assignment is given up once it provably cannot beat the best
// so far, or reach `z_needed`. With a threshold, the assignments are first bounded together:
// relaxing every force finger to position control bounds every assignment's z from above (see
// undominated()), and that bound is one corner set, often a single corner when it is below.
// (Without a threshold that relaxation rarely pays: measured slower on pinches.)
StabilityEvaluator::Impl::ModeSelection StabilityEvaluator::Impl::select_modes(
    std::span<const FingerLocation> fingers, double z_needed,
    std::span<const FingerControl> previous, std::span<const double> ceilings, bool any_reaching) {
  using Outcome = ModeSelection::Outcome;
  const auto candidates = undominated(model.admissible_modes(fingers));
  const auto first_controls = controls_of(candidates.front(), {});
  const bool any_force = std::any_of(candidates.begin(), candidates.end(),
                                     [](const auto& modes) { return has_force(modes); });
  const bool threshold = std::isfinite(z_needed);
  double bound = kZCap;
  if (any_force && threshold) {
    const std::vector<FingerControl> relaxed(fingers.size(), FingerControl{});
    const CornerEvaluation& e = fixed(relaxed, z_needed);
    if (e.outcome == CornerEvaluation::Outcome::kFailed) return {Outcome::kFailed, {}};
    if (e.outcome == CornerEvaluation::Outcome::kInfeasible) {  // so is every assignment
      return {threshold ? Outcome::kBelow : Outcome::kBest, {kInfeasibleZ, first_controls}};
    }
    if (e.z < z_needed) return {Outcome::kBelow, {e.z, first_controls}};
    bound = e.z;
  }
  std::optional<StabilityResult> best;
  double best_bound = kInfeasibleZ;  // over the assignments given up on
  const double enough = any_reaching ? z_needed : DenseSimplex::kInfinity;
  for (const auto& modes : candidates) {
    if (best && best->z >= bound - tie_tolerance(bound)) break;
    double give_up_at = threshold ? z_needed - tie_tolerance(z_needed) : -kZCap;
    if (best) give_up_at = std::max(give_up_at, best->z + tie_tolerance(best->z));
    ModeResult mode_result = solve_modes(modes, give_up_at, previous, ceilings, enough);
    switch (mode_result.outcome) {
      case ModeResult::Outcome::kFailed:
        return {Outcome::kFailed, {}};
      case ModeResult::Outcome::kGaveUp:
        if (!best && mode_result.result.z > best_bound) best_bound = mode_result.result.z;
        break;
      case ModeResult::Outcome::kSolved:
        if (any_reaching && mode_result.result.z >= z_needed) {
          return {Outcome::kBest, std::move(mode_result.result)};
        }
        if (!best || mode_result.result.z > best->z) best = std::move(mode_result.result);
        break;
    }
  }
  if (!best) return {Outcome::kBelow, {best_bound, first_controls}};
  const Outcome outcome = best->z < z_needed ? Outcome::kBelow : Outcome::kBest;
  return {outcome, std::move(*best)};
}

StabilityEvaluator::StabilityEvaluator(const Scene& scene, const Body& body)
    : impl_(std::make_unique<Impl>(scene, body)) {}
StabilityEvaluator::~StabilityEvaluator() = default;
StabilityEvaluator::StabilityEvaluator(StabilityEvaluator&&) noexcept = default;
StabilityEvaluator& StabilityEvaluator::operator=(StabilityEvaluator&&) noexcept = default;

std::int64_t StabilityEvaluator::lp_solves() const {
  return impl_->corners.solves() + impl_->planar_corners.solves() + impl_->drag_corners.solves() +
         impl_->search.master_solves() + impl_->spread_solver.solves() + impl_->reference_solves;
}

std::int64_t StabilityEvaluator::reference_fallbacks() const { return impl_->fallbacks; }

double StabilityEvaluator::evaluate_fixed(const Pose& pose, const Eigen::Vector3d& step,
                                          std::span<const FingerLocation> fingers,
                                          std::span<const FingerControl> controls) {
  require_one_per_finger(fingers.size(), controls.size(), "evaluate_fixed: controls");
  impl_->load(pose, step, fingers);
  const CornerEvaluation& e = impl_->fixed(controls, -1.0);
  switch (e.outcome) {
    case CornerEvaluation::Outcome::kSolved:
      return e.z;
    case CornerEvaluation::Outcome::kInfeasible:
      return kInfeasibleZ;
    case CornerEvaluation::Outcome::kFailed:
      break;
  }
  return impl_->with_reference([&](ReferenceStabilityEvaluator& reference) {
    return reference.evaluate_fixed(pose, step, fingers, controls);
  });
}

StabilityResult StabilityEvaluator::evaluate_modes(const Pose& pose, const Eigen::Vector3d& step,
                                                   std::span<const FingerLocation> fingers,
                                                   std::span<const ControlMode> modes) {
  require_one_per_finger(fingers.size(), modes.size(), "evaluate_modes: modes");
  impl_->load(pose, step, fingers);
  auto mode_result = impl_->solve_modes(modes, -kZCap, {}, {});
  if (mode_result.outcome == Impl::ModeResult::Outcome::kSolved) {
    return std::move(mode_result.result);
  }
  return impl_->with_reference([&](ReferenceStabilityEvaluator& reference) {
    return reference.evaluate_modes(pose, step, fingers, modes);
  });
}

StabilityResult StabilityEvaluator::evaluate_auto(const Pose& pose, const Eigen::Vector3d& step,
                                                  std::span<const FingerLocation> fingers) {
  impl_->load(pose, step, fingers);
  auto selection = impl_->select_modes(fingers, -DenseSimplex::kInfinity, {}, {});
  if (selection.outcome == Impl::ModeSelection::Outcome::kBest) return std::move(selection.result);
  return impl_->with_reference([&](ReferenceStabilityEvaluator& reference) {
    return reference.evaluate_auto(pose, step, fingers);
  });
}

StabilityResult StabilityEvaluator::step_controls(const Pose& pose, const Eigen::Vector3d& step,
                                                  std::span<const FingerLocation> fingers,
                                                  double z_min,
                                                  std::span<const FingerControl> previous,
                                                  StepZ wanted) {
  using Outcome = Impl::ModeSelection::Outcome;
  const auto fall_back = [&] {
    return impl_->with_reference([&](ReferenceStabilityEvaluator& reference) {
      return reference.step_controls(pose, step, fingers, z_min, previous);
    });
  };
  const bool keep_previous =
      !previous.empty() && impl_->model.planning_controls_admissible(
                               fingers, previous, impl_->planning_ceilings(fingers));
  impl_->load(pose, step, fingers);
  // Shown with a margin above z_min, so that the exact z the branch below finds is at least
  // z_min too and both keep the previous controls; otherwise that branch decides. (The corner
  // searches need a cap inside (0, kZCap).)
  if (keep_previous && wanted == StepZ::kAtLeastZMin && z_min > 0.0 && z_min < kZCap / 2) {
    impl_->corners.set_controls(previous);
    if (impl_->corners.every_corner_reaches(z_min + tie_tolerance(z_min))) {
      StabilityResult kept(z_min, std::vector<FingerControl>(previous.begin(), previous.end()));
      kept.z_is_lower_bound = true;
      return kept;
    }
  }
  const std::vector<double>& ceilings = impl_->planning_ceilings(fingers);
  if (keep_previous) {
    const CornerEvaluation& e = impl_->fixed(previous, z_min);
    if (e.outcome == CornerEvaluation::Outcome::kFailed) return fall_back();
    if (e.outcome == CornerEvaluation::Outcome::kSolved && e.complete && e.z >= z_min) {
      return {e.z, std::vector<FingerControl>(previous.begin(), previous.end())};
    }
    // The previous modes stay while some commands under them reach z_min (the closest to the
    // previous ones): a finger switching between position and force control in the middle of a
    // move is a jolt the model does not see, and choosing the modes again costs several times
    // more.
    std::vector<ControlMode> modes;
    std::vector<double> target;
    for (const FingerControl& control : previous) {
      modes.push_back(control.mode);
      target.push_back(control.normal_force);
    }
    if (has_force(modes)) {
      // A copy: the search's own evaluations overwrite the corner solver's.
      const CornerEvaluation at_previous = e;
      const CommandChoice choice =
          impl_->search.closest(impl_->corners, modes, target, z_min, &at_previous, ceilings);
      if (choice.outcome == CommandChoice::Outcome::kFailed) return fall_back();
      if (choice.outcome == CommandChoice::Outcome::kFound) {
        return {choice.z, controls_of(modes, choice.commands)};
      }
    }
  }
  auto selection = impl_->select_modes(fingers, z_min, previous, ceilings);
  if (selection.outcome == Outcome::kFailed) return fall_back();
  StabilityResult& best = selection.result;
  if (selection.outcome == Outcome::kBelow || !keep_previous) return std::move(best);

  std::vector<ControlMode> modes;
  std::vector<double> target;
  for (std::size_t i = 0; i < best.controls.size(); ++i) {
    modes.push_back(best.controls[i].mode);
    const bool same_force = modes.back() == ControlMode::kForce && previous[i].mode == modes.back();
    target.push_back(same_force ? previous[i].normal_force : best.controls[i].normal_force);
  }
  if (!has_force(modes)) return std::move(best);
  // Under the previous modes the search above already found no commands reaching z_min: `best`
  // reaches it only within rounding.
  const bool same_modes = std::equal(
      modes.begin(), modes.end(), previous.begin(), previous.end(),
      [](ControlMode mode, const FingerControl& control) { return mode == control.mode; });
  if (same_modes) return std::move(best);
  const CommandChoice choice =
      impl_->search.closest(impl_->corners, modes, target, z_min, nullptr, ceilings);
  switch (choice.outcome) {
    case CommandChoice::Outcome::kFound:
      return {choice.z, controls_of(modes, choice.commands)};
    case CommandChoice::Outcome::kInfeasible:  // only `best` reaches z_min, within rounding
    case CommandChoice::Outcome::kGaveUp:
      return std::move(best);
    case CommandChoice::Outcome::kFailed:
      break;
  }
  return fall_back();
}

std::vector<std::vector<ControlMode>> StabilityEvaluator::admissible_modes(
    std::span<const FingerLocation> fingers) const {
  return impl_->model.admissible_modes(fingers);
}

bool StabilityEvaluator::modes_admissible(std::span<const FingerLocation> fingers,
                                          std::span<const ControlMode> modes) const {
  return impl_->model.modes_admissible(fingers, modes);
}

}  // namespace graspless::mechanics
