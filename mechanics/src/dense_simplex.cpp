#include "dense_simplex.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace graspless::mechanics {
namespace {

// The LPs here are scaled by the scene (forces ~1-50, levers ~1-10): absolute tolerances.
constexpr double kPrimalTolerance = 1e-9;  // bound violation accepted (Harris ratio test)
constexpr double kDualTolerance = 1e-9;    // reduced cost below which a column cannot improve
constexpr double kPivotTolerance = 1e-9;   // smallest pivot element
// Degenerate pivots in a row before switching to Bland's rule, which cannot cycle.
constexpr int kDegeneratePivotsBeforeBland = 25;
constexpr double kDegenerateStep = 1e-12;

}  // namespace

// The tableau's row updates are short loops over every column: wider vectors where the CPU has
// them, chosen at load time. Without FMA, so each element gets the same rounding as in the
// default build and plans do not depend on the machine.
#if defined(__x86_64__) && defined(__has_attribute)
#if __has_attribute(target_clones)
#define GRASPLESS_WIDE_VECTORS __attribute__((target_clones("avx2", "default")))
#endif
#endif
#ifndef GRASPLESS_WIDE_VECTORS
#define GRASPLESS_WIDE_VECTORS
#endif

void DenseSimplex::reset(int rows, int columns) {
  rows_ = rows;
  columns_ = columns;
  width_ = columns + rows;
  const auto r = static_cast<std::size_t>(rows);
  const auto w = static_cast<std::size_t>(width_);
  matrix_.assign(r * static_cast<std::size_t>(columns), 0.0);
  rhs_.assign(r, 0.0);
  cost_.assign(w, 0.0);
  lower_.assign(w, 0.0);
  upper_.assign(w, kInfinity);
  artificial_sign_.assign(r, 1.0);
  tableau_.assign(r * w, 0.0);
  basic_values_.assign(r, 0.0);
  reduced_costs_.assign(w, 0.0);
  phase_cost_.assign(w, 0.0);
  basis_.assign(r, -1);
  row_of_.assign(w, -1);
  at_upper_.assign(w, 0);
  start_values_.assign(static_cast<std::size_t>(columns), 0.0);
  gaps_.assign(r, 0.0);
  speeds_.assign(r, 0.0);
  phase_ = kNoBasis;
}

void DenseSimplex::set_coefficient(int row, int column, double value) {
  assert(row >= 0 && row < rows_ && column >= 0 && column < columns_);
  matrix_[static_cast<std::size_t>(row * columns_ + column)] = value;
  phase_ = kNoBasis;
}

void DenseSimplex::set_rhs(int row, double value) {
  rhs_[static_cast<std::size_t>(row)] = value;
  phase_ = kNoBasis;
}

void DenseSimplex::set_bounds(int column, double lower, double upper) {
  const auto j = static_cast<std::size_t>(column);
  assert(std::isfinite(lower) || std::isfinite(upper));
  const bool nonbasic = phase_ != kNoBasis && row_of_[j] < 0;
  const double old_value = nonbasic ? nonbasic_value(column) : 0.0;
  lower_[j] = lower;
  upper_[j] = upper;
  if (!nonbasic) return;
  if (!std::isfinite(lower)) at_upper_[j] = 1;
  if (!std::isfinite(upper)) at_upper_[j] = 0;
  const double moved = nonbasic_value(column) - old_value;
  if (moved == 0.0) return;
  for (int i = 0; i < rows_; ++i) basic_values_[static_cast<std::size_t>(i)] -= row(i)[j] * moved;
}

void DenseSimplex::set_objective(int column, double coefficient) {
  cost_[static_cast<std::size_t>(column)] = coefficient;
  if (phase_ == kPhaseTwo) enter_phase_two();
}

void DenseSimplex::set_objective(std::span<const double> coefficients) {
  assert(static_cast<int>(coefficients.size()) == columns_);
  std::copy(coefficients.begin(), coefficients.end(), cost_.begin());
  if (phase_ == kPhaseTwo) enter_phase_two();
}

double DenseSimplex::nonbasic_value(int column) const {
  const auto j = static_cast<std::size_t>(column);
  return at_upper_[j] ? upper_[j] : lower_[j];
}

// Structural columns at a finite bound, one artificial per row carrying the residual, so the
// basis matrix is diag(sign) and the tableau is diag(sign) [A | diag(sign)].
void DenseSimplex::load_artificial_basis() {
  for (int j = 0; j < columns_; ++j) {
    const auto c = static_cast<std::size_t>(j);
    at_upper_[c] = std::isfinite(lower_[c]) ? 0 : 1;
    row_of_[c] = -1;
    start_values_[c] = nonbasic_value(j);
  }
  for (int i = 0; i < rows_; ++i) {
    const auto r = static_cast<std::size_t>(i);
    const double* a = matrix_.data() + r * static_cast<std::size_t>(columns_);
    double residual = rhs_[r];
    for (int j = 0; j < columns_; ++j)
      residual -= a[j] * start_values_[static_cast<std::size_t>(j)];
    const double sign = residual >= 0.0 ? 1.0 : -1.0;
    artificial_sign_[r] = sign;
    double* t = row(i);
    for (int j = 0; j < columns_; ++j) t[j] = sign * a[j];
    std::fill(t + columns_, t + width_, 0.0);
    const int artificial = columns_ + i;
    t[artificial] = 1.0;
    basic_values_[r] = std::abs(residual);
    basis_[r] = artificial;
    row_of_[static_cast<std::size_t>(artificial)] = i;
    at_upper_[static_cast<std::size_t>(artificial)] = 0;
    lower_[static_cast<std::size_t>(artificial)] = 0.0;
    upper_[static_cast<std::size_t>(artificial)] = kInfinity;
  }
}

void DenseSimplex::compute_reduced_costs(const std::vector<double>& costs) {
  for (int j = 0; j < width_; ++j) reduced_costs_[static_cast<std::size_t>(j)] = costs[j];
  for (int i = 0; i < rows_; ++i) {
    const double basic_cost = costs[static_cast<std::size_t>(basis_[static_cast<std::size_t>(i)])];
    if (basic_cost == 0.0) continue;
    const double* t = row(i);
    for (int j = 0; j < width_; ++j)
      reduced_costs_[static_cast<std::size_t>(j)] -= basic_cost * t[j];
  }
  for (int i = 0; i < rows_; ++i) {
    reduced_costs_[static_cast<std::size_t>(basis_[static_cast<std::size_t>(i)])] = 0.0;
  }
}

void DenseSimplex::enter_phase_two() {
  phase_cost_ = cost_;
  compute_reduced_costs(phase_cost_);
  phase_ = kPhaseTwo;
}

DenseSimplex::Status DenseSimplex::find_feasible_basis() {
  load_artificial_basis();
  std::fill(phase_cost_.begin(), phase_cost_.begin() + columns_, 0.0);
  std::fill(phase_cost_.begin() + columns_, phase_cost_.end(), -1.0);
  compute_reduced_costs(phase_cost_);
  phase_ = kPhaseOne;
  const Status status = iterate();
  if (status != Status::kOptimal) return status;
  double scale = 1.0;
  for (double b : rhs_) scale = std::max(scale, std::abs(b));
  if (infeasibility() > kPrimalTolerance * scale) return Status::kInfeasible;
  // Feasible: artificials are fixed at zero from now on, and stay as the B^-1 record.
  for (int i = 0; i < rows_; ++i) {
    const auto artificial = static_cast<std::size_t>(columns_ + i);
    upper_[artificial] = 0.0;
    if (row_of_[artificial] >= 0) {
      basic_values_[static_cast<std::size_t>(row_of_[artificial])] = 0.0;
    }
  }
  enter_phase_two();
  return Status::kOptimal;
}

DenseSimplex::Status DenseSimplex::maximize() {
  if (phase_ == kNoBasis || phase_ == kPhaseOne) {
    const Status status = find_feasible_basis();
    if (status != Status::kOptimal) return status;
  }
  return iterate();
}

// A dual simplex without costs: the leaving row is the one furthest outside its bounds and it
// leaves at the bound it broke; the entering column is the one that moves it fastest towards
// that bound (the largest pivot). A column whose range is shorter than the move flips instead.
DenseSimplex::Status DenseSimplex::restore_feasibility(int held, int step_limit) {
  assert(phase_ == kPhaseTwo);
  for (int steps = 0;; ++steps) {
    int worst = -1;
    double violation = kPrimalTolerance;
    double target = 0.0;
    for (int r = 0; r < rows_; ++r) {
      const auto i = static_cast<std::size_t>(r);
      const auto b = static_cast<std::size_t>(basis_[i]);
      const double x = basic_values_[i];
      if (lower_[b] - x > violation) {
        worst = r;
        violation = lower_[b] - x;
        target = lower_[b];
      } else if (x - upper_[b] > violation) {
        worst = r;
        violation = x - upper_[b];
        target = upper_[b];
      }
    }
    if (worst < 0) return Status::kOptimal;
    if (steps == step_limit) return Status::kIterationLimit;
    const auto w = static_cast<std::size_t>(worst);
    const double towards = target > basic_values_[w] ? 1.0 : -1.0;
    // Moving nonbasic column j by +1 in its free direction changes the row's value by
    // -t[j] * direction.
    const double* t = row(worst);
    int entering = -1;
    double best = kPivotTolerance;
    for (int j = 0; j < columns_; ++j) {  // a nonbasic artificial is fixed at zero
      const auto c = static_cast<std::size_t>(j);
      if (row_of_[c] >= 0 || j == held || !(upper_[c] > lower_[c])) continue;
      const double direction = at_upper_[c] ? -1.0 : 1.0;
      const double rate = -t[j] * direction * towards;
      if (rate > best) {
        best = rate;
        entering = j;
      }
    }
    if (entering < 0) return Status::kInfeasible;
    const auto q = static_cast<std::size_t>(entering);
    const double direction = at_upper_[q] ? -1.0 : 1.0;
    double length = violation / best;
    const double range = upper_[q] - lower_[q];
    const bool flip = length >= range;
    if (flip) length = range;
    for (int r = 0; r < rows_; ++r) {
      basic_values_[static_cast<std::size_t>(r)] -= length * direction * row(r)[q];
    }
    if (flip) {
      at_upper_[q] = at_upper_[q] ? 0 : 1;
      continue;
    }
    const double entering_value = nonbasic_value(entering) + direction * length;
    const auto out = static_cast<std::size_t>(basis_[w]);
    at_upper_[out] = target == upper_[out] && target != lower_[out] ? 1 : 0;
    row_of_[out] = -1;
    pivot(worst, entering);
    basic_values_[w] = entering_value;
  }
}

DenseSimplex::Status DenseSimplex::iterate() {
  const int limit = 50 * (rows_ + width_);
  int degenerate_pivots = 0;
  for (int iteration = 0; iteration < limit; ++iteration) {
    const bool bland = degenerate_pivots > kDegeneratePivotsBeforeBland;
    const int entering = choose_entering(bland);
    if (entering < 0) return Status::kOptimal;
    const StepResult result = step(entering, bland);
    if (result == StepResult::kUnbounded) return Status::kUnbounded;
    degenerate_pivots = result == StepResult::kDegenerate ? degenerate_pivots + 1 : 0;
  }
  return Status::kIterationLimit;
}

// Dantzig's rule (largest improving reduced cost), or Bland's (first improving column) once
// degenerate pivots pile up.
int DenseSimplex::choose_entering(bool smallest_index) const {
  int best = -1;
  double best_score = kDualTolerance;
  // Artificials start basic and are fixed at zero once they leave: none can enter.
  for (int j = 0; j < columns_; ++j) {
    const auto c = static_cast<std::size_t>(j);
    // The score first: most columns do not improve (a basic one's reduced cost is 0).
    const double score = at_upper_[c] ? -reduced_costs_[c] : reduced_costs_[c];
    if (score <= best_score) continue;
    if (row_of_[c] >= 0 || !(upper_[c] > lower_[c])) continue;
    if (smallest_index) return j;
    best = j;
    best_score = score;
  }
  return best;
}

// Whether basic row i blocks the entering column when its basic value changes by -rate per unit
// step, and then `gap`, the distance to the bound it moves towards, and `speed`, |rate|: the row
// allows a move of (gap + slack) / speed, with a slack that relaxes the bound (Harris).
inline bool DenseSimplex::row_gap(int i, double rate, double& gap, double& speed) const {
  const auto r = static_cast<std::size_t>(i);
  const auto b = static_cast<std::size_t>(basis_[r]);
  if (rate > kPivotTolerance && std::isfinite(lower_[b])) {
    gap = basic_values_[r] - lower_[b];
    speed = rate;
    return true;
  }
  if (rate < -kPivotTolerance && std::isfinite(upper_[b])) {
    gap = upper_[b] - basic_values_[r];
    speed = -rate;
    return true;
  }
  return false;
}

// The leaving row for an entering column moving in `direction`. Harris' two-pass test: the
// largest pivot among the rows that block within the bounds relaxed by the tolerance, which
// keeps pivots large on these degenerate problems. Bland's rule takes the first blocking row
// by basis index instead. Returns -1 when no row blocks; `step` gets the move length. The rows'
// gaps are found once for both passes.
int DenseSimplex::choose_leaving(int entering, double direction, bool bland, double& step) {
  const auto q = static_cast<std::size_t>(entering);
  // Raw pointers: stores through a byte-typed flag array would make the compiler reload every
  // vector's data pointer in these loops; a row that does not block gets speed 0 instead.
  double* gaps = gaps_.data();
  double* speeds = speeds_.data();
  double relaxed = kInfinity;
  for (int i = 0; i < rows_; ++i) {
    const auto r = static_cast<std::size_t>(i);
    if (!row_gap(i, direction * row(i)[q], gaps[r], speeds[r])) {
      speeds[r] = 0.0;
      continue;
    }
    if (!bland) relaxed = std::min(relaxed, (gaps[r] + kPrimalTolerance) / speeds[r]);
  }
  int leaving = -1;
  double best_pivot = 0.0;
  step = kInfinity;
  for (int i = 0; i < rows_; ++i) {
    const auto r = static_cast<std::size_t>(i);
    const double pivot = speeds[r];
    if (pivot == 0.0) continue;
    // `+ 0.0` as with the relaxed limit, so a gap of -0 gives the same limit, +0.
    const double limit = (gaps[r] + 0.0) / pivot;
    if (!std::isfinite(limit)) continue;
    if (bland) {
      const bool tie =
          limit == step && leaving >= 0 &&
          basis_[static_cast<std::size_t>(i)] < basis_[static_cast<std::size_t>(leaving)];
      if (limit < step || tie) {
        leaving = i;
        step = limit;
      }
    } else if (limit <= relaxed && pivot > best_pivot) {
      leaving = i;
      best_pivot = pivot;
      step = limit;
    }
  }
  step = std::max(step, 0.0);
  return leaving;
}

DenseSimplex::StepResult DenseSimplex::step(int entering, bool bland) {
  const auto q = static_cast<std::size_t>(entering);
  const double direction = at_upper_[q] ? -1.0 : 1.0;
  double length = 0.0;
  const int leaving = choose_leaving(entering, direction, bland, length);
  const double range = upper_[q] - lower_[q];
  if (leaving < 0 && !std::isfinite(range)) return StepResult::kUnbounded;
  const bool flip = leaving < 0 || range <= length;
  if (flip) length = range;
  for (int i = 0; i < rows_; ++i) {
    basic_values_[static_cast<std::size_t>(i)] -= length * direction * row(i)[q];
  }
  if (flip) {
    at_upper_[q] = at_upper_[q] ? 0 : 1;
  } else {
    const double entering_value = nonbasic_value(entering) + direction * length;
    const auto r = static_cast<std::size_t>(leaving);
    const auto out = static_cast<std::size_t>(basis_[r]);
    // The leaving column stops at the bound it reached.
    at_upper_[out] = direction * row(leaving)[q] < 0.0 ? 1 : 0;
    row_of_[out] = -1;
    if (phase_ == kPhaseOne && basis_[r] >= columns_) upper_[out] = 0.0;  // artificial: gone
    pivot(leaving, entering);
    basic_values_[r] = entering_value;
  }
  return length <= kDegenerateStep ? StepResult::kDegenerate : StepResult::kMoved;
}

GRASPLESS_WIDE_VECTORS void DenseSimplex::pivot(int pivot_row, int entering) {
  const auto q = static_cast<std::size_t>(entering);
  double* p = row(pivot_row);
  const double scale = 1.0 / p[q];
  for (int j = 0; j < width_; ++j) p[j] *= scale;
  p[q] = 1.0;
  for (int i = 0; i < rows_; ++i) {
    if (i == pivot_row) continue;
    double* t = row(i);
    const double factor = t[q];
    if (factor == 0.0) continue;
    for (int j = 0; j < width_; ++j) t[j] -= factor * p[j];
    t[q] = 0.0;
  }
  const double factor = reduced_costs_[q];
  if (factor != 0.0) {
    for (int j = 0; j < width_; ++j) reduced_costs_[static_cast<std::size_t>(j)] -= factor * p[j];
  }
  reduced_costs_[q] = 0.0;
  basis_[static_cast<std::size_t>(pivot_row)] = entering;
  row_of_[q] = pivot_row;
  ++pivots_;
}

// B^-1 a = sum_i a_i B^-1 e_i, and B^-1 e_i is artificial column i times its sign.
void DenseSimplex::basis_solve(std::span<const double> values, std::vector<double>& out) const {
  out.assign(static_cast<std::size_t>(rows_), 0.0);
  for (int i = 0; i < rows_; ++i) {
    const double a =
        values[static_cast<std::size_t>(i)] * artificial_sign_[static_cast<std::size_t>(i)];
    if (a == 0.0) continue;
    for (int r = 0; r < rows_; ++r) out[static_cast<std::size_t>(r)] += a * row(r)[columns_ + i];
  }
}

bool DenseSimplex::replace_column(int column, std::span<const double> values) {
  assert(phase_ != kNoBasis && static_cast<int>(values.size()) == rows_);
  basis_solve(values, column_scratch_);
  if (!install_column(column, column_scratch_)) return false;
  for (int i = 0; i < rows_; ++i) {
    matrix_[static_cast<std::size_t>(i * columns_ + column)] = values[static_cast<std::size_t>(i)];
  }
  return true;
}

// B^-1 (-a) is minus the source's tableau column, so no transform is needed.
bool DenseSimplex::replace_column_with_negation(int column, int source) {
  assert(phase_ != kNoBasis && column != source);
  const auto s = static_cast<std::size_t>(source);
  column_scratch_.resize(static_cast<std::size_t>(rows_));
  for (int r = 0; r < rows_; ++r) column_scratch_[static_cast<std::size_t>(r)] = -row(r)[s];
  if (!install_column(column, column_scratch_)) return false;
  for (int i = 0; i < rows_; ++i) {
    const auto at = static_cast<std::size_t>(i * columns_);
    matrix_[at + static_cast<std::size_t>(column)] = -matrix_[at + s];
  }
  return true;
}

bool DenseSimplex::install_column(int column, const std::vector<double>& entry) {
  const auto j = static_cast<std::size_t>(column);
  const int basic_row = row_of_[j];
  if (basic_row >= 0) {
    // The row equations read x_B + entry * x_j (in x_j's row) = current values: pivoting on the
    // new entry there gives the new basis and values.
    const double pivot_entry = entry[static_cast<std::size_t>(basic_row)];
    if (std::abs(pivot_entry) < kPivotTolerance) return false;
    for (int r = 0; r < rows_; ++r) row(r)[j] = entry[static_cast<std::size_t>(r)];
    reduced_costs_[j] = phase_cost_[j];
    for (int r = 0; r < rows_; ++r) {
      reduced_costs_[j] -=
          phase_cost_[static_cast<std::size_t>(basis_[static_cast<std::size_t>(r)])] *
          entry[static_cast<std::size_t>(r)];
    }
    const double x = basic_values_[static_cast<std::size_t>(basic_row)] / pivot_entry;
    for (int r = 0; r < rows_; ++r)
      basic_values_[static_cast<std::size_t>(r)] -= entry[static_cast<std::size_t>(r)] * x;
    pivot(basic_row, column);
    basic_values_[static_cast<std::size_t>(basic_row)] = x;
    return true;
  }
  const double x = nonbasic_value(column);
  double reduced = phase_cost_[j];
  for (int r = 0; r < rows_; ++r) {
    const double e = entry[static_cast<std::size_t>(r)];
    if (x != 0.0) basic_values_[static_cast<std::size_t>(r)] -= (e - row(r)[j]) * x;
    row(r)[j] = e;
    reduced -= phase_cost_[static_cast<std::size_t>(basis_[static_cast<std::size_t>(r)])] * e;
  }
  reduced_costs_[j] = reduced;
  return true;
}

void DenseSimplex::shift_rhs(int row_index, double value) {
  assert(phase_ != kNoBasis);
  const auto i = static_cast<std::size_t>(row_index);
  const double delta = value - rhs_[i];
  if (delta == 0.0) return;
  rhs_[i] = value;
  // B^-1 e_i is artificial column i times its sign.
  const double scaled = delta * artificial_sign_[i];
  const int artificial = columns_ + row_index;
  for (int r = 0; r < rows_; ++r)
    basic_values_[static_cast<std::size_t>(r)] += scaled * row(r)[artificial];
}

bool DenseSimplex::primal_feasible() const {
  for (int r = 0; r < rows_; ++r) {
    const auto b = static_cast<std::size_t>(basis_[static_cast<std::size_t>(r)]);
    const double x = basic_values_[static_cast<std::size_t>(r)];
    if (x < lower_[b] - kPrimalTolerance || x > upper_[b] + kPrimalTolerance) return false;
  }
  return true;
}

void DenseSimplex::feasible_moves(std::vector<double>& down, std::vector<double>& up) const {
  down.resize(static_cast<std::size_t>(rows_));
  up.resize(static_cast<std::size_t>(rows_));
  for (int r = 0; r < rows_; ++r) {
    const auto i = static_cast<std::size_t>(r);
    const auto b = static_cast<std::size_t>(basis_[i]);
    down[i] = basic_values_[i] - (lower_[b] - kPrimalTolerance);
    up[i] = upper_[b] + kPrimalTolerance - basic_values_[i];
  }
}

void DenseSimplex::save(Snapshot& snapshot) const {
  snapshot.rows = rows_;
  snapshot.columns = columns_;
  snapshot.artificial_sign = artificial_sign_;
  snapshot.cost = cost_;
  snapshot.matrix = matrix_;
  snapshot.rhs = rhs_;
  snapshot.tableau = tableau_;
  snapshot.basic_values = basic_values_;
  snapshot.reduced_costs = reduced_costs_;
  snapshot.phase_cost = phase_cost_;
  snapshot.lower = lower_;
  snapshot.upper = upper_;
  snapshot.basis = basis_;
  snapshot.row_of = row_of_;
  snapshot.at_upper = at_upper_;
  snapshot.phase = phase_;
}

void DenseSimplex::restore(const Snapshot& snapshot) {
  if (snapshot.rows != rows_ || snapshot.columns != columns_) {
    rows_ = snapshot.rows;
    columns_ = snapshot.columns;
    width_ = rows_ + columns_;
    start_values_.assign(static_cast<std::size_t>(columns_), 0.0);
    gaps_.assign(static_cast<std::size_t>(rows_), 0.0);
    speeds_.assign(static_cast<std::size_t>(rows_), 0.0);
  }
  artificial_sign_ = snapshot.artificial_sign;
  cost_ = snapshot.cost;
  matrix_ = snapshot.matrix;
  rhs_ = snapshot.rhs;
  restore_basis(snapshot);
}

void DenseSimplex::restore_basis(const Snapshot& snapshot) {
  assert(snapshot.rows == rows_ && snapshot.columns == columns_);
  tableau_ = snapshot.tableau;
  basic_values_ = snapshot.basic_values;
  reduced_costs_ = snapshot.reduced_costs;
  phase_cost_ = snapshot.phase_cost;
  lower_ = snapshot.lower;
  upper_ = snapshot.upper;
  basis_ = snapshot.basis;
  row_of_ = snapshot.row_of;
  at_upper_ = snapshot.at_upper;
  phase_ = static_cast<Phase>(snapshot.phase);
}

double DenseSimplex::objective_value() const {
  double total = 0.0;
  for (int j = 0; j < columns_; ++j) {
    const double c = cost_[static_cast<std::size_t>(j)];
    if (c != 0.0) total += c * value(j);
  }
  return total;
}

double DenseSimplex::value(int column) const {
  const int r = row_of_[static_cast<std::size_t>(column)];
  return r >= 0 ? basic_values_[static_cast<std::size_t>(r)] : nonbasic_value(column);
}

bool DenseSimplex::nonbasic_at_upper(int column) const {
  const auto j = static_cast<std::size_t>(column);
  return row_of_[j] < 0 && at_upper_[j] != 0 && upper_[j] > lower_[j];
}

double DenseSimplex::row_dual(int row_index) const {
  const auto i = static_cast<std::size_t>(row_index);
  const auto artificial = static_cast<std::size_t>(columns_ + row_index);
  return artificial_sign_[i] * (phase_cost_[artificial] - reduced_costs_[artificial]);
}

double DenseSimplex::infeasibility() const {
  double total = 0.0;
  for (int i = 0; i < rows_; ++i) total += value(columns_ + i);
  return total;
}

}  // namespace graspless::mechanics
