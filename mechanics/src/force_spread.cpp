#include "force_spread.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cassert>
#include <cmath>

namespace graspless::mechanics {
namespace {

// Multipliers are normal forces; none of a feasible equilibrium comes near this, and a bound
// that is reached shows an unbounded internal force (reported as a margin far below zero).
double multiplier_bound(const ContactModel& model) {
  return 1e3 * (model.max_normal_force() + model.load()[2]);
}

// The floor-load patterns a compliant floor cannot produce: directions w over the support
// vertices orthogonal to 1, x and y (loads linear in position are the only ones it makes).
Eigen::MatrixXd non_linear_load_patterns(const std::vector<Eigen::Vector2d>& vertices) {
  const auto n = static_cast<Eigen::Index>(vertices.size());
  Eigen::MatrixXd linear(3, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    linear(0, j) = 1.0;
    linear(1, j) = vertices[static_cast<std::size_t>(j)].x();
    linear(2, j) = vertices[static_cast<std::size_t>(j)].y();
  }
  Eigen::FullPivLU<Eigen::MatrixXd> lu(linear);
  return lu.kernel();  // n x (n - rank); a zero column when the kernel is trivial
}

// A balance this well conditioned is solved to far below the tolerances the spread is held to;
// a worse one is left to the LPs.
constexpr double kPointConditioning = 1e-7;
// A multiplier this close outside its bound is accepted, as the simplex accepts it.
constexpr double kBoundTolerance = 1e-9;
// Past this far outside (relative to the loads), the one solution surely breaks the bound.
constexpr double kSurelyOutside = 1e-6;

// Per footprint vertex, how many floor generators it has: a sliding vertex has one, a vertex at
// the rotation centre one per cone edge.
void count_vertex_generators(std::span<const Generator> generators, std::size_t vertices,
                             std::vector<int>& counts) {
  counts.assign(vertices, 0);
  for (const Generator& g : generators) {
    if (g.vertex >= 0) ++counts[static_cast<std::size_t>(g.vertex)];
  }
}

bool is_sliding(const Generator& g, const std::vector<int>& counts) {
  return g.vertex >= 0 && counts[static_cast<std::size_t>(g.vertex)] == 1;
}

}  // namespace

// Columns: the generators, then (with free sliding loads) one mirror per sliding vertex that
// carries the negative part of its load. Rows: the six equilibrium rows, one per force finger
// (its command), then the floor-compliance rows.
void ForceSpreadSolver::load(std::span<const Generator> generators,
                             std::span<const FingerControl> controls, const SpreadModel& spread) {
  feasible_basis_ = false;  // until a phase 1 finds one
  columns_.assign(generators.begin(), generators.end());
  controls_.assign(controls.begin(), controls.end());
  compliant_floor_ = spread.compliant_floor;
  free_sliding_loads_ = spread.free_sliding_loads;
  mirrored_.clear();
  if (spread.free_sliding_loads) {
    count_vertex_generators(generators, model_->body().footprint().size(), vertex_generators_);
    for (std::size_t c = 0; c < generators.size(); ++c) {
      if (is_sliding(generators[c], vertex_generators_)) mirrored_.push_back(c);
    }
  }
  const Eigen::MatrixXd& patterns = load_patterns(spread);
  lay_out_rows(controls, patterns.cols(), layout_);
  const int column_count = static_cast<int>(columns_.size() + mirrored_.size());
  simplex_.reset(layout_.rows, column_count);
  row_rhs(controls, layout_, column_);
  for (int row = 0; row < layout_.rows; ++row) {
    simplex_.set_rhs(row, column_[static_cast<std::size_t>(row)]);
  }
  const double bound = multiplier_bound(*model_);
  for (int c = 0; c < column_count; ++c) {
    structural_column(static_cast<std::size_t>(c), patterns, column_);
    for (std::size_t row = 0; row < column_.size(); ++row) {
      if (column_[row] != 0.0) simplex_.set_coefficient(static_cast<int>(row), c, column_[row]);
    }
    simplex_.set_bounds(c, 0.0, bound);
  }
}

void ForceSpreadSolver::structural_column(std::size_t c, const Eigen::MatrixXd& patterns,
                                          std::vector<double>& values) const {
  if (c < columns_.size()) {
    column_values(columns_[c], patterns, layout_, values);
    return;
  }
  column_values(columns_[mirrored_[c - columns_.size()]], patterns, layout_, values);
  for (double& v : values) v = -v;
}

void ForceSpreadSolver::lay_out_rows(std::span<const FingerControl> controls, Eigen::Index patterns,
                                     RowLayout& layout) {
  layout.force_row.assign(controls.size(), -1);
  int row = kWrenchRows;
  for (std::size_t i = 0; i < controls.size(); ++i) {
    if (controls[i].mode == ControlMode::kForce) layout.force_row[i] = row++;
  }
  layout.pattern_row = row;
  layout.rows = row + static_cast<int>(patterns);
}

void ForceSpreadSolver::row_rhs(std::span<const FingerControl> controls, const RowLayout& layout,
                                std::vector<double>& rhs) const {
  rhs.assign(static_cast<std::size_t>(layout.rows), 0.0);
  const Wrench load = model_->load();
  for (int row = 0; row < kWrenchRows; ++row) rhs[static_cast<std::size_t>(row)] = load[row];
  for (std::size_t i = 0; i < controls.size(); ++i) {
    const int row = layout.force_row[i];
    if (row >= 0) rhs[static_cast<std::size_t>(row)] = controls[i].normal_force;
  }
}

void ForceSpreadSolver::column_values(const Generator& g, const Eigen::MatrixXd& patterns,
                                      const RowLayout& layout, std::vector<double>& values) {
  values.assign(static_cast<std::size_t>(layout.rows), 0.0);
  for (int row = 0; row < kWrenchRows; ++row) values[static_cast<std::size_t>(row)] = g.wrench[row];
  if (g.finger >= 0) {
    const int row = layout.force_row[static_cast<std::size_t>(g.finger)];
    if (row >= 0) values[static_cast<std::size_t>(row)] = 1.0;
  }
  // A floor generator's multiplier is its vertex's share of the normal load.
  for (Eigen::Index p = 0; p < patterns.cols() && g.vertex >= 0; ++p) {
    values[static_cast<std::size_t>(layout.pattern_row + p)] = patterns(g.vertex, p);
  }
}

// The strayed directions of a step, and the steps of a move, differ only in the floor
// generators' friction: when the controls and the generators' fingers and vertices are those
// loaded, the changed columns are swapped into the last feasible basis. The bounds' optimal
// values do not depend on the basis a solve starts from, only the pivots do. A mirror changes
// only with its generator, and takes the negation of the generator's new tableau column.
bool ForceSpreadSolver::reload_columns(std::span<const Generator> generators,
                                       std::span<const FingerControl> controls,
                                       const SpreadModel& spread) {
  if (!feasible_basis_ || spread.compliant_floor != compliant_floor_ ||
      spread.free_sliding_loads != free_sliding_loads_ || generators.size() != columns_.size() ||
      controls.size() != controls_.size()) {
    return false;
  }
  for (std::size_t i = 0; i < controls.size(); ++i) {
    if (controls[i].mode != controls_[i].mode ||
        controls[i].normal_force != controls_[i].normal_force) {
      return false;
    }
  }
  for (std::size_t c = 0; c < generators.size(); ++c) {
    if (generators[c].finger != columns_[c].finger || generators[c].vertex != columns_[c].vertex) {
      return false;
    }
  }
  feasible_basis_ = false;  // until the swaps are done and the basis is checked
  const Eigen::MatrixXd& patterns = load_patterns(spread);
  changed_.assign(generators.size(), 0);
  for (std::size_t c = 0; c < generators.size(); ++c) {
    if (generators[c].wrench == columns_[c].wrench) continue;
    changed_[c] = 1;
    columns_[c] = generators[c];
    structural_column(c, patterns, column_);
    if (!simplex_.replace_column(static_cast<int>(c), column_)) return false;
  }
  for (std::size_t m = 0; m < mirrored_.size(); ++m) {
    if (!changed_[mirrored_[m]]) continue;
    const auto mirror = static_cast<int>(columns_.size() + m);
    if (!simplex_.replace_column_with_negation(mirror, static_cast<int>(mirrored_[m]))) {
      return false;
    }
  }
  feasible_basis_ = simplex_.primal_feasible();
  return feasible_basis_;
}

// The patterns depend on the footprint only, which is the same at every step: made once.
const Eigen::MatrixXd& ForceSpreadSolver::load_patterns(const SpreadModel& spread) {
  const auto& vertices = model_->body().footprint();
  if (!spread.compliant_floor || vertices.size() <= 3) {
    no_patterns_.resize(static_cast<Eigen::Index>(vertices.size()), 0);
    return no_patterns_;
  }
  if (pattern_footprint_ != vertices) {
    patterns_ = non_linear_load_patterns(vertices);
    pattern_footprint_ = vertices;
  }
  return patterns_;
}

// Row e: each vertex's distance inside footprint edge e over the footprint's width across it, so
// that the weighted sum of the vertex loads is the load the footprint carries away from that edge
// (all of it on the far side when the loads sit on the two).
const Eigen::MatrixXd& ForceSpreadSolver::support_weights() {
  const auto& vertices = model_->body().footprint();
  if (support_footprint_ == vertices) return support_weights_;
  const auto n = static_cast<Eigen::Index>(vertices.size());
  support_weights_.setZero(n, n);
  for (Eigen::Index e = 0; e < n; ++e) {
    const Eigen::Vector2d& a = vertices[static_cast<std::size_t>(e)];
    const Eigen::Vector2d& b = vertices[static_cast<std::size_t>((e + 1) % n)];
    Eigen::Vector2d inward(-(b - a).y(), (b - a).x());
    inward.normalize();
    if (inward.dot(-a) < 0.0) inward = -inward;  // the frame's origin is the footprint centroid
    for (Eigen::Index j = 0; j < n; ++j) {
      support_weights_(e, j) = std::max(0.0, inward.dot(vertices[static_cast<std::size_t>(j)] - a));
    }
    const double width = support_weights_.row(e).maxCoeff();
    assert(width > 0.0);
    support_weights_.row(e) /= width;
  }
  support_footprint_ = vertices;
  return support_weights_;
}

bool ForceSpreadSolver::solve_bound(int finger, double sign, double& value) {
  objective_.assign(columns_.size() + mirrored_.size(), 0.0);
  for (std::size_t c = 0; c < columns_.size(); ++c) {
    if (columns_[c].finger == finger) objective_[c] = sign;
  }
  simplex_.set_objective(objective_);
  ++solves_;
  if (simplex_.maximize() != DenseSimplex::Status::kOptimal) return false;
  value = sign * simplex_.objective_value();
  return true;
}

bool ForceSpreadSolver::solve_support(const Eigen::MatrixXd& weights, Eigen::Index edge,
                                      double& value) {
  objective_.assign(columns_.size() + mirrored_.size(), 0.0);
  for (std::size_t c = 0; c < columns_.size(); ++c) {
    const int vertex = columns_[c].vertex;
    if (vertex >= 0) objective_[c] = -weights(edge, vertex);
  }
  for (std::size_t m = 0; m < mirrored_.size(); ++m) {
    objective_[columns_.size() + m] = -objective_[mirrored_[m]];
  }
  simplex_.set_objective(objective_);
  ++solves_;
  if (simplex_.maximize() != DenseSimplex::Status::kOptimal) return false;
  value = -simplex_.objective_value();
  return true;
}

// Rows as load() lays them out: the six equilibrium rows, one per force finger (its command),
// then the floor-compliance rows. Columns: the generators only, a sliding load being one unknown
// of either sign (the LPs' mirror columns only split it into two bounded parts).
ForceSpreadSolver::PointSolve ForceSpreadSolver::solve_point(
    std::span<const Generator> generators, std::span<const FingerControl> controls,
    const SpreadModel& spread) {
  const Eigen::MatrixXd& patterns = load_patterns(spread);
  // The rows depend on the controls alone, which the directions of one step share.
  if (!point_rows_laid_out_ ||
      !std::equal(controls.begin(), controls.end(), point_controls_.begin(),
                  point_controls_.end()) ||
      point_layout_.rows - point_layout_.pattern_row != patterns.cols()) {
    lay_out_rows(controls, patterns.cols(), point_layout_);
    row_rhs(controls, point_layout_, point_rhs_);
    point_controls_.assign(controls.begin(), controls.end());
    point_rows_laid_out_ = true;
  }
  const int n = point_layout_.rows;
  if (static_cast<int>(generators.size()) != n || n > kMaxPointRows) {
    return PointSolve::kNotDeterminate;
  }
  const double norm = fill_point_matrix(generators, patterns);
  if (spread.free_sliding_loads) {
    count_vertex_generators(generators, model_->body().footprint().size(), vertex_generators_);
  }
  if (!point_lu_.factor(n)) return PointSolve::kNotDeterminate;
  // A bound on the condition number: no balance passes that the exact number would fail.
  if (!(norm * point_lu_.inverse_norm_bound() * kPointConditioning < 1.0)) {
    return PointSolve::kNotDeterminate;
  }
  point_lu_.solve(point_rhs_.data(), point_.data());
  double scale = 1.0;
  for (int row = 0; row < n; ++row) {
    scale = std::max(scale, std::abs(point_rhs_[static_cast<std::size_t>(row)]));
  }
  const double bound = multiplier_bound(*model_);
  const double outside = kSurelyOutside * scale;
  bool unclear = false;
  for (int c = 0; c < n; ++c) {
    const Generator& g = generators[static_cast<std::size_t>(c)];
    // With free sliding loads a sliding vertex may pull.
    const bool free = spread.free_sliding_loads && is_sliding(g, vertex_generators_);
    const double lower = free ? -bound : 0.0;
    const double value = point_[static_cast<std::size_t>(c)];
    if (!std::isfinite(value)) return PointSolve::kNotDeterminate;
    if (value < lower - outside || value > bound + outside) return PointSolve::kNoEquilibrium;
    unclear = unclear || value < lower - kBoundTolerance || value > bound + kBoundTolerance;
  }
  return unclear ? PointSolve::kNotDeterminate : PointSolve::kPoint;
}

// column_values() written straight into the factor's storage: this runs seven times per step
// check. The 1-norm is summed in row order, as a sum over the whole column would be.
double ForceSpreadSolver::fill_point_matrix(std::span<const Generator> generators,
                                            const Eigen::MatrixXd& patterns) {
  const RowLayout& layout = point_layout_;
  const int n = layout.rows;
  double norm = 0.0;
  for (int c = 0; c < n; ++c) {
    const Generator& g = generators[static_cast<std::size_t>(c)];
    double column = 0.0;
    for (int row = 0; row < kWrenchRows; ++row) {
      column += std::abs(point_lu_.at(row, c) = g.wrench[row]);
    }
    for (int row = kWrenchRows; row < n; ++row) point_lu_.at(row, c) = 0.0;
    if (g.finger >= 0) {
      const int row = layout.force_row[static_cast<std::size_t>(g.finger)];
      if (row >= 0) column += point_lu_.at(row, c) = 1.0;
    }
    for (Eigen::Index p = 0; p < patterns.cols() && g.vertex >= 0; ++p) {
      column += std::abs(point_lu_.at(layout.pattern_row + static_cast<int>(p), c) =
                             patterns(g.vertex, p));
    }
    norm = std::max(norm, column);
  }
  return norm;
}

double ForceSpreadSolver::point_finger_force(std::span<const Generator> generators,
                                             int finger) const {
  double force = 0.0;
  for (std::size_t c = 0; c < generators.size(); ++c) {
    if (generators[c].finger == finger) force += point_[c];
  }
  return force;
}

double ForceSpreadSolver::point_support(std::span<const Generator> generators,
                                        const Eigen::MatrixXd& weights, Eigen::Index edge) const {
  double support = 0.0;
  for (std::size_t c = 0; c < generators.size(); ++c) {
    const int vertex = generators[c].vertex;
    if (vertex >= 0) support += weights(edge, vertex) * point_[c];
  }
  return support;
}

const ForceSpread& ForceSpreadSolver::solve(std::span<const Generator> generators,
                                            std::span<const FingerControl> controls,
                                            const SpreadModel& spread, double stop_below) {
  ForceSpread& s = spread_;
  const std::size_t n = controls.size();
  s.lowest.assign(n, 0.0);
  s.highest.assign(n, 0.0);
  s.margin = kZCap;
  s.binding_finger = -1;
  s.lowest_support.reset();
  s.nonnegative_point = false;
  const PointSolve point =
      solve_points_ ? solve_point(generators, controls, spread) : PointSolve::kNotDeterminate;
  if (point == PointSolve::kNoEquilibrium) {
    ++point_solves_;
    s.outcome = ForceSpread::Outcome::kNoEquilibrium;
    s.margin = kInfeasibleZ;
    return s;
  }
  const bool at_point = point == PointSolve::kPoint;
  if (at_point) {
    ++point_solves_;
    s.nonnegative_point =
        std::all_of(point_.begin(), point_.begin() + static_cast<std::ptrdiff_t>(generators.size()),
                    [](double x) { return x >= 0.0; });
  } else if (!reload_columns(generators, controls, spread)) {
    load(generators, controls, spread);
    ++solves_;
    const DenseSimplex::Status status = simplex_.find_feasible_basis();
    if (status != DenseSimplex::Status::kOptimal) {
      s.outcome = status == DenseSimplex::Status::kInfeasible ? ForceSpread::Outcome::kNoEquilibrium
                                                              : ForceSpread::Outcome::kFailed;
      s.margin = kInfeasibleZ;
      return s;
    }
    feasible_basis_ = true;
  }
  s.outcome = ForceSpread::Outcome::kSolved;
  // A force finger presses with its command in every equilibrium: one that barely presses keeps
  // no contact to track the object with.
  for (std::size_t i = 0; i < n; ++i) {
    if (controls[i].mode != ControlMode::kForce) continue;
    s.lowest[i] = s.highest[i] = controls[i].normal_force;
    if (controls[i].normal_force < s.margin) {
      s.margin = controls[i].normal_force;
      s.binding_finger = static_cast<int>(i);
    }
  }
  if (s.margin < stop_below) return s;
  // The support before the position fingers: where a split tips the object, their ranges are
  // moot.
  if (spread.free_sliding_loads) {
    const Eigen::MatrixXd& weights = support_weights();
    double support = kZCap;
    for (Eigen::Index edge = 0; edge < weights.rows(); ++edge) {
      double lowest = 0.0;
      if (at_point) {
        lowest = point_support(generators, weights, edge);
      } else if (!solve_support(weights, edge, lowest)) {
        s.outcome = ForceSpread::Outcome::kFailed;
        feasible_basis_ = false;
        return s;
      }
      support = std::min(support, lowest);
    }
    s.lowest_support = support;
    if (support < s.margin) {
      s.margin = support;
      s.binding_finger = -1;
    }
    if (s.margin < stop_below) return s;
  }
  const double limit = model_->max_normal_force();
  for (std::size_t i = 0; i < n; ++i) {
    if (controls[i].mode == ControlMode::kForce) continue;
    const int finger = static_cast<int>(i);
    if (at_point) {
      s.lowest[i] = s.highest[i] = point_finger_force(generators, finger);
    } else if (!solve_bound(finger, -1.0, s.lowest[i]) || !solve_bound(finger, 1.0, s.highest[i])) {
      s.outcome = ForceSpread::Outcome::kFailed;
      feasible_basis_ = false;
      return s;
    }
    const double margin = std::min(s.lowest[i], limit - s.highest[i]);
    if (margin < s.margin) {
      s.margin = margin;
      s.binding_finger = finger;
    }
    if (s.margin < stop_below) break;
  }
  return s;
}

}  // namespace graspless::mechanics
