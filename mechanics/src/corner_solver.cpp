#include "corner_solver.hpp"

#include <algorithm>
#include <bit>
#include <cassert>
#include <cstdint>

namespace graspless::mechanics {
namespace {

// Pivots and bound flips a search for a point with r at the cap may take before the corner is
// solved instead.
constexpr int kCertificateSteps = 6;

}  // namespace

void CornerSolver::load_step(std::span<const Generator> generators, int finger_count) {
  generators_.assign(generators.begin(), generators.end());
  generator_count_ = static_cast<int>(generators.size());
  finger_count_ = finger_count;
  corner_column_.assign(static_cast<std::size_t>(kWrenchRows + finger_count), 0.0);
  finger_rhs_.assign(static_cast<std::size_t>(finger_count), 0.0);
  slack_upper_.assign(static_cast<std::size_t>(finger_count), model_->max_normal_force());
}

void CornerSolver::set_controls(std::span<const ControlMode> modes,
                                std::span<const double> commands) {
  assert(static_cast<int>(modes.size()) == finger_count_ && commands.size() == modes.size());
  for (int i = 0; i < finger_count_; ++i) {
    const auto f = static_cast<std::size_t>(i);
    const bool force = modes[f] == ControlMode::kForce;
    finger_rhs_[f] = force ? commands[f] : 0.0;
    slack_upper_[f] = force ? 0.0 : model_->max_normal_force();
  }
}

// The simplex holding the loaded step at the controls set, without a basis.
void CornerSolver::build() {
  const int rows = kWrenchRows + finger_count_;
  simplex_.reset(rows, 1 + generator_count_ + finger_count_);
  for (int g = 0; g < generator_count_; ++g) {
    generator_column(g, column_);
    for (int row = 0; row < rows; ++row) {
      const double value = column_[static_cast<std::size_t>(row)];
      if (value != 0.0) simplex_.set_coefficient(row, 1 + g, value);
    }
  }
  const Wrench load = model_->load();
  for (int row = 0; row < kWrenchRows; ++row) simplex_.set_rhs(row, load[row]);
  for (int i = 0; i < finger_count_; ++i) {
    const auto f = static_cast<std::size_t>(i);
    simplex_.set_coefficient(kWrenchRows + i, slack_column(i), -1.0);
    simplex_.set_rhs(kWrenchRows + i, finger_rhs_[f]);
    simplex_.set_bounds(slack_column(i), 0.0, slack_upper_[f]);
  }
  simplex_.set_objective(r_column(), 1.0);
}

void CornerSolver::generator_column(int g, std::vector<double>& values) const {
  const Generator& generator = generators_[static_cast<std::size_t>(g)];
  values.assign(static_cast<std::size_t>(kWrenchRows + finger_count_), 0.0);
  for (int row = 0; row < kWrenchRows; ++row)
    values[static_cast<std::size_t>(row)] = generator.wrench[row];
  if (generator.finger >= 0) values[static_cast<std::size_t>(kWrenchRows + generator.finger)] = 1.0;
}

// Consecutive steps of a move, and the rules' balances within one step, differ from the last
// feasible basis in a few floor generators' friction and in the controls: those are swapped into
// it (columns, right-hand sides, bounds). The basis stays if it is still feasible; the LPs'
// optima do not depend on the basis they start from, only the pivots do.
bool CornerSolver::warm_start() {
  if (!warm_ || warm_generators_.size() != generators_.size() ||
      warm_finger_count_ != finger_count_) {
    return false;
  }
  int changed = 0;
  for (std::size_t g = 0; g < generators_.size(); ++g) {
    const Generator& now = generators_[g];
    const Generator& then = warm_generators_[g];
    if (now.finger != then.finger || now.vertex != then.vertex) return false;
    if (now.wrench != then.wrench) ++changed;
  }
  // Each swap of a basic column is a pivot: past this many a fresh phase 1 is cheaper.
  if (2 * changed > kWrenchRows + finger_count_) return false;
  simplex_.restore(feasible_at_zero_);
  for (int g = 0; g < generator_count_; ++g) {
    const auto at = static_cast<std::size_t>(g);
    if (generators_[at].wrench == warm_generators_[at].wrench) continue;
    generator_column(g, column_);
    if (!simplex_.replace_column(1 + g, column_)) return false;
  }
  for (int i = 0; i < finger_count_; ++i) {
    const auto f = static_cast<std::size_t>(i);
    simplex_.shift_rhs(kWrenchRows + i, finger_rhs_[f]);
    simplex_.set_bounds(slack_column(i), 0.0, slack_upper_[f]);
  }
  return simplex_.primal_feasible();
}

void CornerSolver::remember_feasible_basis() {
  simplex_.save(feasible_at_zero_);
  warm_generators_ = generators_;
  warm_finger_count_ = finger_count_;
  warm_ = true;
}

void CornerSolver::set_controls(std::span<const FingerControl> controls) {
  modes_.clear();
  commands_.clear();
  for (const FingerControl& control : controls) {
    modes_.push_back(control.mode);
    commands_.push_back(control.normal_force);
  }
  set_controls(modes_, commands_);
}

// Two LPs in the corner LP's shape, the r column standing in for the command N of the finger's
// row (sum_{g of finger} x_g - N = 0), r held at 0: max N, then min N from that basis.
CornerSolver::CommandRange CornerSolver::command_range(int finger) {
  using Status = DenseSimplex::Status;
  const int row = kWrenchRows + finger;
  build();
  set_command_column(row, -1.0);
  simplex_.set_rhs(row, 0.0);
  simplex_.set_bounds(r_column(), 0.0, model_->max_normal_force());
  CommandRange range;
  ++solves_;
  const Status highest = simplex_.maximize();
  if (highest == Status::kOptimal) {
    range.hi = simplex_.value(r_column());
    simplex_.set_objective(r_column(), -1.0);
    ++solves_;
    const Status lowest = simplex_.maximize();
    range.lo = simplex_.value(r_column());
    range.outcome =
        lowest == Status::kOptimal ? CommandRange::Outcome::kRange : CommandRange::Outcome::kFailed;
  } else if (highest == Status::kInfeasible) {
    range.outcome = CommandRange::Outcome::kEmpty;
  }
  simplex_.set_objective(r_column(), 1.0);
  simplex_.set_rhs(row, finger_rhs_[static_cast<std::size_t>(finger)]);
  set_command_column(row, 0.0);
  return range;
}

void CornerSolver::set_command_column(int finger_row, double value) {
  for (int row = 0; row < kWrenchRows + finger_count_; ++row) {
    simplex_.set_coefficient(row, r_column(), row == finger_row ? value : 0.0);
  }
}

const CornerEvaluation& CornerSolver::evaluate(double stop_below,
                                               std::span<const double> lower_bounds) {
  CornerEvaluation& e = evaluation_;
  e.corners.clear();
  e.corner_z.clear();
  e.slopes.clear();
  e.complete = false;
  e.z = kInfeasibleZ;
  // Phase 1 with r held at 0: the undisturbed equilibrium, common to every corner.
  e.outcome = undisturbed();
  if (e.outcome != CornerEvaluation::Outcome::kSolved) return e;

  e.z = kZCap;
  int binding = first_corner_;
  int skipped = 0;
  bool at_phase_one_basis = true;
  for (int t = 0; t < kCorners; ++t) {
    // The corner that bound last time first: the likeliest to bind (or fail) again. Then in
    // Gray order, each corner one sign apart from the one before, so that where a solve ended is
    // most often a point that shows the next corner reaches the cap.
    const int corner = first_corner_ ^ (t ^ (t >> 1));
    if (!lower_bounds.empty() && lower_bounds[static_cast<std::size_t>(corner)] > e.z) {
      ++skipped;
      continue;
    }
    if (!at_phase_one_basis && reaches_cap_where_the_last_ended(corner, e.z)) {
      ++skipped;
      continue;
    }
    double z = 0.0;
    const CornerSolve solve = solve_corner(corner, at_phase_one_basis, e.z, z);
    at_phase_one_basis = false;
    if (solve == CornerSolve::kFailed) {
      e.outcome = CornerEvaluation::Outcome::kFailed;
      return e;
    }
    if (solve == CornerSolve::kAtLeastCap) {
      ++skipped;
      continue;
    }
    if (z < e.z) {
      e.z = z;
      binding = corner;
    }
    if (e.z < stop_below) break;
  }
  e.complete = static_cast<int>(e.corners.size()) + skipped == kCorners;
  first_corner_ = binding;
  return e;
}

bool CornerSolver::every_corner_reaches(double cap) {
  assert(cap > 0.0 && cap < kZCap);
  if (undisturbed() != CornerEvaluation::Outcome::kSolved) return false;
  constexpr std::uint32_t kEveryCorner = (1u << kCorners) - 1;
  measure_moves(moves_);
  std::uint32_t shown = moves_.reaching(cap, -1, kEveryCorner);
  shown_at_basis_ += std::popcount(shown);
  for (int t = 0; t < kCorners && shown != kEveryCorner; ++t) {
    const int corner = first_corner_ ^ (t ^ (t >> 1));  // evaluate()'s order
    if ((shown >> corner) & 1u) continue;
    if (!reaches_cap_where_the_last_ended(corner, cap)) {
      // The search moved the simplex off the phase-1 basis: the solve restores it.
      double z = 0.0;
      if (solve_corner(corner, false, cap, z) != CornerSolve::kAtLeastCap) return false;
    }
    shown |= 1u << corner;
    // The simplex is at a feasible point of this corner's LP, r nonbasic at the cap.
    measure_moves(moves_);
    const std::uint32_t here = moves_.reaching(cap, corner, kEveryCorner & ~shown);
    shown_at_basis_ += std::popcount(here);
    shown |= here;
  }
  return true;
}

void CornerSolver::measure_moves(CapMoves& moves) {
  assert(!simplex_.basic(r_column()));  // what CapMoves::reaching() rests on
  const int rows = kWrenchRows + finger_count_;
  simplex_.feasible_moves(moves.down, moves.up);
  column_.assign(static_cast<std::size_t>(rows), 0.0);
  for (int i = 0; i < kCornerAxes; ++i) {
    const Wrench& axis = model_->corner_axes()[static_cast<std::size_t>(i)];
    for (int row = 0; row < kWrenchRows; ++row) column_[static_cast<std::size_t>(row)] = axis[row];
    simplex_.basis_solve(column_, moves.axis[static_cast<std::size_t>(i)]);
  }
}

// Corner k's disturbance is the sum of the axes with signs s(k), so with r at the cap in corner
// k's column the basic values of this basis sit at x - cap B^-1 d_k = x - S(k), S(k) =
// sum_i s_i(k) cap B^-1 axis_i, where x is their value with r at 0. They sit at x - S(current)
// now (at the phase-1 basis `current` is -1 and S(current) is 0): corner k is feasible when
// S(current) - S(k) moves no basic value past its bounds. The four products per row serve all
// sixteen corners; each then costs an addition and two comparisons per row.
std::uint32_t CornerSolver::CapMoves::reaching(double cap, int current,
                                               std::uint32_t candidates) const {
  static_assert(kCornerAxes == 4 && kCorners == 16);
  std::uint32_t shown = candidates;
  for (std::size_t r = 0; r < down.size() && shown != 0; ++r) {
    const double m0 = cap * axis[0][r];
    const double m1 = cap * axis[1][r];
    const double m2 = cap * axis[2][r];
    const double m3 = cap * axis[3][r];
    // S(k) = low[k & 3] + high[k >> 2]: the first two axes' signs, then the last two's.
    const std::array<double, 4> low = {-m0 - m1, m0 - m1, -m0 + m1, m0 + m1};
    const std::array<double, 4> high = {-m2 - m3, m2 - m3, -m2 + m3, m2 + m3};
    const double at = current < 0 ? 0.0
                                  : low[static_cast<std::size_t>(current & 3)] +
                                        high[static_cast<std::size_t>(current >> 2)];
    const double lowest = at - up[r];
    const double highest = at + down[r];
    for (std::uint32_t left = shown; left != 0; left &= left - 1) {
      const int corner = std::countr_zero(left);
      const double sum =
          low[static_cast<std::size_t>(corner & 3)] + high[static_cast<std::size_t>(corner >> 2)];
      if (!(sum >= lowest && sum <= highest)) shown &= ~(1u << corner);
    }
  }
  return shown;
}

CornerEvaluation::Outcome CornerSolver::undisturbed() {
  ++solves_;
  if (warm_start()) {
    ++warm_starts_;
    remember_feasible_basis();
    return CornerEvaluation::Outcome::kSolved;
  }
  build();
  simplex_.set_bounds(r_column(), 0.0, 0.0);
  switch (simplex_.find_feasible_basis()) {
    case DenseSimplex::Status::kOptimal:
      remember_feasible_basis();
      return CornerEvaluation::Outcome::kSolved;
    case DenseSimplex::Status::kInfeasible:
      record_infeasibility();
      return CornerEvaluation::Outcome::kInfeasible;
    case DenseSimplex::Status::kUnbounded:
    case DenseSimplex::Status::kIterationLimit:
      break;
  }
  return CornerEvaluation::Outcome::kFailed;
}

// Every corner starts from the phase-1 basis, which is feasible for all of them (r = 0): a
// corner's own optimum is no better a start for the next (measured: as many pivots).
//
// Only the smallest corner matters, so r is capped at the smallest z so far: a corner that
// reaches the cap cannot lower it, and its solve ends there, often with r's first bound flip
// and no pivot at all. A corner that stays below the cap never meets it, so its optimum, path of
// pivots and duals are those of the uncapped LP.
CornerSolver::CornerSolve CornerSolver::solve_corner(int corner, bool at_phase_one_basis,
                                                     double cap, double& z) {
  if (cap <= 0.0) return CornerSolve::kAtLeastCap;  // r >= 0: nothing is smaller
  if (!at_phase_one_basis) simplex_.restore_basis(feasible_at_zero_);
  const Wrench& d = model_->corners()[static_cast<std::size_t>(corner)];
  for (int row = 0; row < kWrenchRows; ++row)
    corner_column_[static_cast<std::size_t>(row)] = d[row];
  simplex_.replace_column(r_column(), corner_column_);  // r is nonbasic there: cannot fail
  simplex_.set_bounds(r_column(), 0.0, cap);
  ++solves_;
  if (simplex_.maximize() != DenseSimplex::Status::kOptimal) return CornerSolve::kFailed;
  // At kZCap itself the corner is solved: z is capped there for every corner.
  if (cap < kZCap && simplex_.nonbasic_at_upper(r_column())) return CornerSolve::kAtLeastCap;
  // r >= 0 is a bound; the basic value may round to -1e-17.
  z = std::max(0.0, simplex_.value(r_column()));
  CornerEvaluation& e = evaluation_;
  e.corners.push_back(corner);
  e.corner_z.push_back(z);
  for (int i = 0; i < finger_count_; ++i) e.slopes.push_back(simplex_.row_dual(kWrenchRows + i));
  return CornerSolve::kSolved;
}

// The last solve ended at a feasible point of its corner's LP. With this corner's disturbance
// in r's column and r held at the cap, that basis is a start for a search for a feasible point
// of this corner's LP with r = cap: a few pivots that bring rows back inside their bounds, the
// objective not considered. Such a point and the phase-1 point (r = 0, feasible for every
// corner) bound a segment of feasible points with r from 0 to the cap: this corner's largest r
// is at least the cap, as its capped solve would have found, and nothing of it is recorded
// either way. The search ends at such a point, the start for the next corner's.
bool CornerSolver::reaches_cap_where_the_last_ended(int corner, double cap) {
  if (cap <= 0.0) return true;  // r >= 0: nothing is smaller
  const Wrench& d = model_->corners()[static_cast<std::size_t>(corner)];
  for (int row = 0; row < kWrenchRows; ++row)
    corner_column_[static_cast<std::size_t>(row)] = d[row];
  ++solves_;
  if (!simplex_.replace_column(r_column(), corner_column_)) return false;
  simplex_.set_bounds(r_column(), cap, cap);
  if (simplex_.restore_feasibility(r_column(), kCertificateSteps) !=
      DenseSimplex::Status::kOptimal) {
    return false;
  }
  ++certified_at_cap_;
  return true;
}

// Phase 1 maximised -w, so its row duals y satisfy -w(N') <= -w(N) + y . (N' - N).
void CornerSolver::record_infeasibility() {
  CornerEvaluation& e = evaluation_;
  e.outcome = CornerEvaluation::Outcome::kInfeasible;
  e.infeasibility = simplex_.infeasibility();
  e.infeasibility_slopes.clear();
  for (int i = 0; i < finger_count_; ++i) {
    e.infeasibility_slopes.push_back(-simplex_.row_dual(kWrenchRows + i));
  }
}

}  // namespace graspless::mechanics
