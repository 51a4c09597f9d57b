// The reference's forms of the planner's rules beyond z: the force range over the undisturbed
// equilibria (determinate forces) and the balance with horizontal fingertip friction only.
#include <algorithm>
#include <cassert>
#include <cmath>

#include "reference_stability.hpp"

namespace graspless::mechanics {

ForceRange ReferenceStabilityEvaluator::force_range(const Pose& pose, const Eigen::Vector3d& step,
                                                    std::span<const FingerLocation> fingers,
                                                    std::span<const FingerControl> controls) {
  std::optional<ForceRange> combined;
  for (const Eigen::Vector3d& strayed : model_.strayed_steps(step)) {
    merge_force_ranges(combined, force_range_at(pose, strayed, fingers, controls));
  }
  merge_force_ranges(combined, force_range_at(pose, step, fingers, controls));
  return *combined;
}

ForceRange ReferenceStabilityEvaluator::force_range_at(const Pose& pose,
                                                       const Eigen::Vector3d& step,
                                                       std::span<const FingerLocation> fingers,
                                                       std::span<const FingerControl> controls) {
  model_.build_generators(pose, step, fingers, generators_, model_.balance_friction());
  const auto& vertices = model_.body().footprint();
  const int vertex_count = static_cast<int>(vertices.size());
  std::vector<int> force_row(controls.size(), -1);
  int rows = kWrenchRows;
  for (std::size_t i = 0; i < controls.size(); ++i) {
    if (controls[i].mode == ControlMode::kForce) force_row[i] = rows++;
  }
  const int load_rows = rows;
  rows += 2 * vertex_count;  // load >= 0, and a pivot's cone sum (left free when it slides)
  std::vector<int> sliding_generator(static_cast<std::size_t>(vertex_count), -1);
  std::vector<LinearProgram::Entry> entries;
  int column = 3;
  for (std::size_t g = 0; g < generators_.size(); ++g) {
    const Generator& generator = generators_[g];
    const bool pivot_cone =
        generator.vertex >= 0 &&
        std::count_if(generators_.begin(), generators_.end(),
                      [&](const auto& o) { return o.vertex == generator.vertex; }) > 1;
    if (generator.vertex >= 0 && !pivot_cone) {
      sliding_generator[static_cast<std::size_t>(generator.vertex)] = static_cast<int>(g);
      continue;
    }
    for (int row = 0; row < kWrenchRows; ++row) {
      if (generator.wrench[row] != 0.0) entries.push_back({row, column, generator.wrench[row]});
    }
    if (generator.finger >= 0 && force_row[static_cast<std::size_t>(generator.finger)] >= 0) {
      entries.push_back({force_row[static_cast<std::size_t>(generator.finger)], column, 1.0});
    }
    if (pivot_cone) entries.push_back({load_rows + vertex_count + generator.vertex, column, 1.0});
    ++column;
  }
  const int columns = column;
  // The sliding vertices' friction and normal forces, as wrenches of a, b and c summed over the
  // vertices (GLPK takes each matrix entry once).
  Eigen::Matrix<double, kWrenchRows, 3> sliding_wrenches =
      Eigen::Matrix<double, kWrenchRows, 3>::Zero();
  for (int j = 0; j < vertex_count; ++j) {
    const Eigen::Vector2d& p = vertices[static_cast<std::size_t>(j)];
    const Eigen::Vector3d pattern(1.0, p.x(), p.y());
    const int sliding = sliding_generator[static_cast<std::size_t>(j)];
    for (int k = 0; k < 3; ++k) {
      entries.push_back({load_rows + j, k, pattern[k]});
      if (sliding < 0) entries.push_back({load_rows + vertex_count + j, k, -pattern[k]});
    }
    if (sliding >= 0) {
      sliding_wrenches +=
          generators_[static_cast<std::size_t>(sliding)].wrench * pattern.transpose();
    }
  }
  for (int row = 0; row < kWrenchRows; ++row) {
    for (int k = 0; k < 3; ++k) {
      if (sliding_wrenches(row, k) != 0.0) entries.push_back({row, k, sliding_wrenches(row, k)});
    }
  }
  range_lp_.reset(rows, columns, entries);
  const Wrench b = model_.load();
  for (int row = 0; row < kWrenchRows; ++row) range_lp_.set_row_bounds(row, b[row], b[row]);
  for (std::size_t i = 0; i < controls.size(); ++i) {
    if (force_row[i] >= 0) {
      range_lp_.set_row_bounds(force_row[i], controls[i].normal_force, controls[i].normal_force);
    }
  }
  // With the determinate support, a sliding vertex's load is left free here and its lowest
  // value over the splits is asked for below.
  const bool free_sliding_loads = model_.rules().determinate_support;
  for (int j = 0; j < vertex_count; ++j) {
    const bool pivot = sliding_generator[static_cast<std::size_t>(j)] < 0;
    range_lp_.set_row_bounds(load_rows + j,
                             free_sliding_loads && !pivot ? -LinearProgram::kInfinity : 0.0,
                             LinearProgram::kInfinity);
    range_lp_.set_row_bounds(load_rows + vertex_count + j, pivot ? 0.0 : -LinearProgram::kInfinity,
                             pivot ? 0.0 : LinearProgram::kInfinity);
  }
  for (int k = 0; k < 3; ++k) {
    range_lp_.set_column_bounds(k, -LinearProgram::kInfinity, LinearProgram::kInfinity);
  }
  // Whether any equilibrium exists (zero objective), before the bounds of each finger.
  for (int c = 3; c < columns; ++c) range_lp_.set_objective(c, 0.0);
  if (range_lp_.maximize() == LinearProgram::Status::kInfeasible) return ForceRange{};
  ForceRange range;
  range.lowest.assign(controls.size(), 0.0);
  range.highest.assign(controls.size(), 0.0);
  range.margin = kZCap;
  range.equilibrium = true;
  // The support: over the splits, the footprint's load away from each edge, sum_j N_j d_j / w
  // with d_j the vertex's distance inside the edge and w the largest, as a row over a, b and c.
  for (int e = 0; e < vertex_count && free_sliding_loads; ++e) {
    const Eigen::Vector2d& from = vertices[static_cast<std::size_t>(e)];
    const Eigen::Vector2d along =
        (vertices[static_cast<std::size_t>((e + 1) % vertex_count)] - from).normalized();
    const double inside_sign = (along.x() * -from.y() - along.y() * -from.x()) > 0.0 ? 1.0 : -1.0;
    Eigen::Vector3d away = Eigen::Vector3d::Zero();
    double width = 0.0;
    for (const Eigen::Vector2d& v : vertices) {
      const Eigen::Vector2d r = v - from;
      const double distance = inside_sign * (along.x() * r.y() - along.y() * r.x());
      away += distance * Eigen::Vector3d(1.0, v.x(), v.y());
      width = std::max(width, distance);
    }
    for (int c = 0; c < columns; ++c) range_lp_.set_objective(c, c < 3 ? -away[c] / width : 0.0);
    const auto status = range_lp_.maximize();
    if (status == LinearProgram::Status::kInfeasible) return ForceRange{};
    const double lowest = status == LinearProgram::Status::kOptimal ? -range_lp_.objective_value()
                                                                    : -LinearProgram::kInfinity;
    range.support = std::min(range.support.value_or(kZCap), lowest);
    range.margin = std::min(range.margin, lowest);
  }
  for (int c = 0; c < 3; ++c) range_lp_.set_objective(c, 0.0);
  for (std::size_t i = 0; i < controls.size(); ++i) {
    if (controls[i].mode == ControlMode::kForce) {
      range.lowest[i] = range.highest[i] = controls[i].normal_force;
      range.margin = std::min(range.margin, controls[i].normal_force);
      continue;
    }
    for (const double sign : {-1.0, 1.0}) {
      int c = 3;
      for (const Generator& generator : generators_) {
        const bool sliding = generator.vertex >= 0 &&
                             sliding_generator[static_cast<std::size_t>(generator.vertex)] >= 0;
        if (sliding) continue;
        range_lp_.set_objective(c++, generator.finger == static_cast<int>(i) ? sign : 0.0);
      }
      const auto status = range_lp_.maximize();
      if (status == LinearProgram::Status::kInfeasible) return ForceRange{};
      const double value = status == LinearProgram::Status::kOptimal
                               ? sign * range_lp_.objective_value()
                               : (sign > 0 ? LinearProgram::kInfinity : 0.0);
      (sign < 0 ? range.lowest[i] : range.highest[i]) = value;
    }
    range.margin =
        std::min({range.margin, range.lowest[i], model_.max_normal_force() - range.highest[i]});
  }
  return range;
}

bool ReferenceStabilityEvaluator::holds_without_vertical_friction(
    const Pose& pose, const Eigen::Vector3d& step, std::span<const FingerLocation> fingers,
    std::span<const FingerControl> controls) {
  return undisturbed_equilibrium(pose, step, fingers, controls,
                                 ContactModel::FingerFriction::kHorizontal);
}

bool ReferenceStabilityEvaluator::holds_without_pressing_friction(
    const Pose& pose, const Eigen::Vector3d& step, std::span<const FingerLocation> fingers,
    std::span<const FingerControl> controls) {
  return undisturbed_equilibrium(pose, step, fingers, controls,
                                 ContactModel::FingerFriction::kHorizontalWithoutPressingFriction);
}

bool ReferenceStabilityEvaluator::undisturbed_equilibrium(const Pose& pose,
                                                          const Eigen::Vector3d& step,
                                                          std::span<const FingerLocation> fingers,
                                                          std::span<const FingerControl> controls,
                                                          ContactModel::FingerFriction friction) {
  model_.build_generators(pose, step, fingers, generators_, friction);
  load_corner_lp(controls);
  // Every corner: one corner's disturbance may itself balance the object, but no pair of
  // opposite corners can unless the undisturbed equilibrium exists (their solutions average).
  return solve_corners(-1.0) >= 0.0;
}

}  // namespace graspless::mechanics
