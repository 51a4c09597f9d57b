#include "reference_stability.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace graspless::mechanics {
namespace {

constexpr double kClosestCommandsMargin = 1e-9;  // relative, above z_min

std::vector<FingerControl> controls_with_zero_commands(std::span<const ControlMode> modes) {
  std::vector<FingerControl> controls;
  for (ControlMode mode : modes) controls.push_back({mode, 0.0});
  return controls;
}

}  // namespace

ReferenceStabilityEvaluator::ReferenceStabilityEvaluator(const Scene& scene, const Body& body)
    : model_(scene, body) {}

// One corner at a time, commands fixed: columns [r, generators...], rows [6 equilibrium,
// one normal-force row per finger].
void ReferenceStabilityEvaluator::load_corner_lp(std::span<const FingerControl> controls) {
  const int finger_count = static_cast<int>(controls.size());
  const int rows = kWrenchRows + finger_count;
  const int columns = 1 + static_cast<int>(generators_.size());
  std::vector<LinearProgram::Entry> entries;
  entries.reserve(generators_.size() * 7 + 6);
  for (std::size_t g = 0; g < generators_.size(); ++g) {
    const int column = 1 + static_cast<int>(g);
    for (int row = 0; row < kWrenchRows; ++row) {
      const double value = generators_[g].wrench[row];
      if (value != 0.0) entries.push_back({row, column, value});
    }
    if (generators_[g].finger >= 0) {
      entries.push_back({kWrenchRows + generators_[g].finger, column, 1.0});
    }
  }
  corner_lp_.reset(rows, columns, entries);
  const Wrench b = model_.load();
  for (int row = 0; row < kWrenchRows; ++row) corner_lp_.set_row_bounds(row, b[row], b[row]);
  for (int i = 0; i < finger_count; ++i) {
    const FingerControl& control = controls[static_cast<std::size_t>(i)];
    if (control.mode == ControlMode::kForce) {
      corner_lp_.set_row_bounds(kWrenchRows + i, control.normal_force, control.normal_force);
    } else {
      corner_lp_.set_row_bounds(kWrenchRows + i, 0.0, model_.max_normal_force());
    }
  }
  corner_lp_.set_column_bounds(0, 0.0, kZCap);
  corner_lp_.set_objective(0, 1.0);
}

void ReferenceStabilityEvaluator::set_corner(const Wrench& d) {
  std::vector<int> rows;
  std::vector<double> values;
  for (int row = 0; row < kWrenchRows; ++row) {
    if (d[row] != 0.0) {
      rows.push_back(row);
      values.push_back(d[row]);
    }
  }
  corner_lp_.set_column(0, rows, values);
}

// min over corners of the largest r; stops early once a corner falls below `stop_below`.
double ReferenceStabilityEvaluator::solve_corners(double stop_below) {
  double z = kZCap;
  for (const Wrench& d : model_.corners()) {
    set_corner(d);
    const auto status = corner_lp_.maximize();
    if (status != LinearProgram::Status::kOptimal) return kInfeasibleZ;
    // r >= 0 is a column bound; GLPK may report -1e-16 for an optimum at 0.
    z = std::min(z, std::max(0.0, corner_lp_.objective_value()));
    if (z < stop_below) break;
  }
  return z;
}

// All corners in one LP with the commands of force-controlled fingers shared. Rows: 16 blocks
// of (6 equilibrium + one per finger), then one distance row per force finger when a target is
// given (the objective is then the L1 distance of the commands to it, with r >= r_min).
ReferenceStabilityEvaluator::CoupledLayout ReferenceStabilityEvaluator::load_coupled_lp(
    std::span<const ControlMode> modes, std::span<const double> target, double r_min,
    std::span<const double> ceilings) {
  const int finger_count = static_cast<int>(modes.size());
  CoupledLayout layout;
  int column = 1;
  for (ControlMode mode : modes) {
    layout.command_column.push_back(mode == ControlMode::kForce ? column++ : -1);
  }
  const int force_count = column - 1;
  const bool with_target = !target.empty();
  layout.distance_columns_begin = column;
  if (with_target) column += 2 * force_count;
  layout.blocks_begin = column;
  const int block_columns = static_cast<int>(generators_.size());
  const int block_rows = kWrenchRows + finger_count;
  const int rows = kCorners * block_rows + (with_target ? force_count : 0);
  const int columns = column + kCorners * block_columns;

  std::vector<LinearProgram::Entry> entries;
  entries.reserve(static_cast<std::size_t>(kCorners) * (generators_.size() * 7 + 8));
  add_coupled_entries(modes, layout, target, entries);
  coupled_lp_.reset(rows, columns, entries);
  set_coupled_bounds(modes, layout, target, r_min, ceilings);
  return layout;
}

void ReferenceStabilityEvaluator::add_coupled_entries(
    std::span<const ControlMode> modes, const CoupledLayout& layout, std::span<const double> target,
    std::vector<LinearProgram::Entry>& entries) const {
  const int finger_count = static_cast<int>(modes.size());
  const int block_columns = static_cast<int>(generators_.size());
  const int block_rows = kWrenchRows + finger_count;
  for (int k = 0; k < kCorners; ++k) {
    const int row0 = k * block_rows;
    const int column0 = layout.blocks_begin + k * block_columns;
    for (int row = 0; row < kWrenchRows; ++row) {
      const double d = model_.corners()[static_cast<std::size_t>(k)][row];
      if (d != 0.0) entries.push_back({row0 + row, 0, d});
    }
    for (int g = 0; g < block_columns; ++g) {
      const Generator& generator = generators_[static_cast<std::size_t>(g)];
      for (int row = 0; row < kWrenchRows; ++row) {
        const double value = generator.wrench[row];
        if (value != 0.0) entries.push_back({row0 + row, column0 + g, value});
      }
      if (generator.finger >= 0) {
        entries.push_back({row0 + kWrenchRows + generator.finger, column0 + g, 1.0});
      }
    }
    for (int i = 0; i < finger_count; ++i) {
      const int command = layout.command_column[static_cast<std::size_t>(i)];
      if (command >= 0) entries.push_back({row0 + kWrenchRows + i, command, -1.0});
    }
  }
  if (target.empty()) return;
  int f = 0;
  for (int i = 0; i < finger_count; ++i) {
    const int command = layout.command_column[static_cast<std::size_t>(i)];
    if (command < 0) continue;
    const int row = kCorners * block_rows + f;
    entries.push_back({row, command, 1.0});
    entries.push_back({row, layout.distance_columns_begin + 2 * f, -1.0});
    entries.push_back({row, layout.distance_columns_begin + 2 * f + 1, 1.0});
    ++f;
  }
}

void ReferenceStabilityEvaluator::set_coupled_bounds(std::span<const ControlMode> modes,
                                                     const CoupledLayout& layout,
                                                     std::span<const double> target, double r_min,
                                                     std::span<const double> ceilings) {
  const int finger_count = static_cast<int>(modes.size());
  const int block_rows = kWrenchRows + finger_count;
  const Wrench b = model_.load();
  for (int k = 0; k < kCorners; ++k) {
    const int row0 = k * block_rows;
    for (int row = 0; row < kWrenchRows; ++row) {
      coupled_lp_.set_row_bounds(row0 + row, b[row], b[row]);
    }
    for (int i = 0; i < finger_count; ++i) {
      if (modes[static_cast<std::size_t>(i)] == ControlMode::kForce) {
        coupled_lp_.set_row_bounds(row0 + kWrenchRows + i, 0.0, 0.0);
      } else {
        coupled_lp_.set_row_bounds(row0 + kWrenchRows + i, 0.0, model_.max_normal_force());
      }
    }
  }
  for (int i = 0; i < finger_count; ++i) {
    const int command = layout.command_column[static_cast<std::size_t>(i)];
    if (command >= 0) {
      coupled_lp_.set_column_bounds(command, 0.0, ceiling(ceilings, static_cast<std::size_t>(i)));
    }
  }
  coupled_lp_.set_column_bounds(0, r_min, kZCap);
  if (target.empty()) {
    coupled_lp_.set_objective(0, 1.0);
    return;
  }
  for (std::size_t f = 0; f < target.size(); ++f) {
    const int row = kCorners * block_rows + static_cast<int>(f);
    coupled_lp_.set_row_bounds(row, target[f], target[f]);
    coupled_lp_.set_objective(layout.distance_columns_begin + 2 * static_cast<int>(f), -1.0);
    coupled_lp_.set_objective(layout.distance_columns_begin + 2 * static_cast<int>(f) + 1, -1.0);
  }
}

double ReferenceStabilityEvaluator::ceiling(std::span<const double> ceilings,
                                            std::size_t finger) const {
  return ceilings.empty() ? model_.max_normal_force() : ceilings[finger];
}

std::vector<FingerControl> ReferenceStabilityEvaluator::read_commands(
    std::span<const ControlMode> modes, const CoupledLayout& layout,
    std::span<const double> ceilings) const {
  std::vector<FingerControl> controls;
  for (std::size_t i = 0; i < modes.size(); ++i) {
    FingerControl control{modes[i], 0.0};
    if (layout.command_column[i] >= 0) {
      const double value = coupled_lp_.column_value(layout.command_column[i]);
      control.normal_force = std::clamp(value, 0.0, ceiling(ceilings, i));
    }
    controls.push_back(control);
  }
  return controls;
}

double ReferenceStabilityEvaluator::evaluate_fixed(const Pose& pose, const Eigen::Vector3d& step,
                                                   std::span<const FingerLocation> fingers,
                                                   std::span<const FingerControl> controls) {
  assert(fingers.size() == controls.size());
  model_.build_generators(pose, step, fingers, generators_);
  load_corner_lp(controls);
  return solve_corners(-1.0);
}

StabilityResult ReferenceStabilityEvaluator::evaluate_modes(const Pose& pose,
                                                            const Eigen::Vector3d& step,
                                                            std::span<const FingerLocation> fingers,
                                                            std::span<const ControlMode> modes) {
  return best_commands(pose, step, fingers, modes, false);
}

StabilityResult ReferenceStabilityEvaluator::best_commands(const Pose& pose,
                                                           const Eigen::Vector3d& step,
                                                           std::span<const FingerLocation> fingers,
                                                           std::span<const ControlMode> modes,
                                                           bool planning) {
  assert(fingers.size() == modes.size());
  const bool any_force = std::find(modes.begin(), modes.end(), ControlMode::kForce) != modes.end();
  if (!any_force) {
    std::vector<FingerControl> controls = controls_with_zero_commands(modes);
    return {evaluate_fixed(pose, step, fingers, controls), controls};
  }
  model_.build_generators(pose, step, fingers, generators_);
  std::vector<double> ceilings;
  if (planning) ceilings = model_.planning_command_ceilings(fingers);
  const auto layout = load_coupled_lp(modes, {}, 0.0, ceilings);
  if (coupled_lp_.maximize() != LinearProgram::Status::kOptimal) {
    return {kInfeasibleZ, controls_with_zero_commands(modes)};
  }
  return {std::max(0.0, coupled_lp_.objective_value()), read_commands(modes, layout, ceilings)};
}

StabilityResult ReferenceStabilityEvaluator::evaluate_auto(
    const Pose& pose, const Eigen::Vector3d& step, std::span<const FingerLocation> fingers) {
  return best_modes(pose, step, fingers, false);
}

StabilityResult ReferenceStabilityEvaluator::best_modes(const Pose& pose,
                                                        const Eigen::Vector3d& step,
                                                        std::span<const FingerLocation> fingers,
                                                        bool planning) {
  StabilityResult best;
  for (const auto& modes : model_.admissible_modes(fingers)) {
    StabilityResult result = best_commands(pose, step, fingers, modes, planning);
    if (best.controls.empty() || result.z > best.z) best = std::move(result);
  }
  return best;
}

StabilityResult ReferenceStabilityEvaluator::evaluate_step(
    const Pose& pose, const Eigen::Vector3d& step, std::span<const FingerLocation> fingers,
    double z_min, std::span<const FingerControl> previous) {
  const StepRules& rules = model_.rules();
  StabilityResult result = step_controls(pose, step, fingers, z_min, previous);
  if (result.z < z_min) return result;
  if (rules.horizontal_finger_friction &&
      !holds_without_vertical_friction(pose, step, fingers, result.controls)) {
    result.z = kInfeasibleZ;
    result.outcome = StepOutcome::kVerticalFriction;
    return result;
  }
  const bool pressing = std::any_of(fingers.begin(), fingers.end(),
                                    [&](const FingerLocation& f) { return model_.on_top_face(f); });
  const auto drag_carried = [&](std::span<const FingerControl> controls) {
    return !rules.pushers_carry_the_drag || !pressing ||
           holds_without_pressing_friction(pose, step, fingers, controls);
  };
  const bool drag_fails = !drag_carried(result.controls);
  if (!drag_fails && !rules.determinate_forces) return result;
  ForceRange range;
  bool holds = !drag_fails;
  if (holds) {
    range = force_range(pose, step, fingers, result.controls);
    holds = range.margin >= z_min;
  }
  // The same lighter commands as the fast path tries, in the same order.
  const bool any_force =
      std::any_of(result.controls.begin(), result.controls.end(),
                  [](const FingerControl& c) { return c.mode == ControlMode::kForce; });
  for (const double scale : {0.7, 0.5, 0.35, 0.25, 0.15}) {
    if (holds || !any_force) break;
    std::vector<FingerControl> lighter = result.controls;
    for (FingerControl& c : lighter) c.normal_force *= scale;
    const double z = evaluate_fixed(pose, step, fingers, lighter);
    if (z < z_min) continue;
    if (rules.horizontal_finger_friction &&
        !holds_without_vertical_friction(pose, step, fingers, lighter)) {
      continue;
    }
    if (!drag_carried(lighter)) continue;
    ForceRange lighter_range;
    if (rules.determinate_forces) {
      lighter_range = force_range(pose, step, fingers, lighter);
      if (lighter_range.margin < z_min) continue;
    }
    result = StabilityResult(z, std::move(lighter));
    range = std::move(lighter_range);
    holds = true;
  }
  if (!holds) {
    result.z = kInfeasibleZ;
    result.outcome = drag_fails ? StepOutcome::kPressingDrag : StepOutcome::kIndeterminate;
    return result;
  }
  if (rules.determinate_forces) result.forces = std::move(range);
  return result;
}

// Columns: [a, b, c] (free), then the generators of the fingers and of any vertex the rotation
// centre sits on; the floor load of vertex j is a + b x_j + c y_j. Rows: 6 equilibrium, one per
// force finger (its command), per vertex its load >= 0 and, for a pivot vertex, its cone's
// multipliers summing to that load.
StabilityResult ReferenceStabilityEvaluator::step_controls(
    const Pose& pose, const Eigen::Vector3d& step, std::span<const FingerLocation> fingers,
    double z_min, std::span<const FingerControl> previous) {
  const bool keep_previous =
      !previous.empty() && model_.planning_controls_admissible(fingers, previous);
  std::vector<ControlMode> previous_modes;
  std::vector<double> previous_commands;
  for (const auto& control : previous) {
    previous_modes.push_back(control.mode);
    if (control.mode == ControlMode::kForce) previous_commands.push_back(control.normal_force);
  }
  if (keep_previous) {
    const double z = evaluate_fixed(pose, step, fingers, previous);
    if (z >= z_min) return {z, std::vector<FingerControl>(previous.begin(), previous.end())};
    if (auto kept =
            closest_commands(pose, step, fingers, previous_modes, previous_commands, z_min)) {
      return std::move(*kept);
    }
  }
  StabilityResult best = best_modes(pose, step, fingers, true);
  if (best.z < z_min || !keep_previous) return best;
  std::vector<ControlMode> modes;
  std::vector<double> target;
  for (std::size_t i = 0; i < best.controls.size(); ++i) {
    modes.push_back(best.controls[i].mode);
    if (modes.back() == ControlMode::kForce) {
      const bool same_mode = previous_modes[i] == ControlMode::kForce;
      target.push_back(same_mode ? previous[i].normal_force : best.controls[i].normal_force);
    }
  }
  // Under the previous modes no commands reach z_min (above): `best` then reaches it only within
  // rounding.
  if (modes == previous_modes) return best;
  auto closest = closest_commands(pose, step, fingers, modes, target, z_min);
  return closest ? std::move(*closest) : best;
}

std::optional<StabilityResult> ReferenceStabilityEvaluator::closest_commands(
    const Pose& pose, const Eigen::Vector3d& step, std::span<const FingerLocation> fingers,
    std::span<const ControlMode> modes, std::span<const double> target, double z_min) {
  if (target.empty()) return std::nullopt;
  model_.build_generators(pose, step, fingers, generators_);
  // Aim a hair above z_min: the LP's optimum sits on r = z_min, and recomputed at fixed commands
  // it lands on either side of it by rounding, which would discard the closest commands.
  const double r_min = z_min + kClosestCommandsMargin * std::max(1.0, std::abs(z_min));
  const auto ceilings = model_.planning_command_ceilings(fingers);
  const auto layout = load_coupled_lp(modes, target, r_min, ceilings);
  if (coupled_lp_.maximize() != LinearProgram::Status::kOptimal) return std::nullopt;
  std::vector<FingerControl> closest = read_commands(modes, layout, ceilings);
  const double z = evaluate_fixed(pose, step, fingers, closest);
  if (z < z_min) return std::nullopt;
  return StabilityResult(z, std::move(closest));
}

}  // namespace graspless::mechanics
