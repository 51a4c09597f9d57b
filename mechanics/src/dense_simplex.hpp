#pragma once

#include <cstdint>
#include <limits>
#include <span>
#include <vector>

namespace graspless::mechanics {

// A dense bounded-variable primal simplex for the tiny LPs of the stability measure:
// maximise c^T x subject to A x = b, lower <= x <= upper, with a handful of rows.
//
// Why not GLPK: the corner LPs have ~8 rows and ~20-50 columns and the planner solves millions
// of them; GLPK spends tens of microseconds per solve in setup and bookkeeping (see
// bench/stability_benchmarks.cpp). This keeps the whole tableau B^-1 [A | I], so a pivot is a
// few hundred flops, and a basis is saved and restored with one copy: problems that differ in one
// column or in the right-hand side warm-start from it. GLPK stays the reference (tests).
//
// Phase 1 starts from an artificial basis, one artificial per row; those columns stay in the
// tableau afterwards (fixed at zero) because they hold B^-1, which gives row duals and lets a
// column be replaced without refactoring. Every structural column needs a finite bound.
class DenseSimplex {
 public:
  static constexpr double kInfinity = std::numeric_limits<double>::infinity();
  enum class Status { kOptimal, kInfeasible, kUnbounded, kIterationLimit };

  // A saved problem, basis and tableau: restore() returns to it in one copy, whatever the
  // simplex solved in between.
  struct Snapshot {
    int rows = 0;
    int columns = 0;
    std::vector<double> artificial_sign;
    std::vector<double> cost;
    std::vector<double> matrix;
    std::vector<double> rhs;
    std::vector<double> tableau;
    std::vector<double> basic_values;
    std::vector<double> reduced_costs;
    std::vector<double> phase_cost;
    std::vector<double> lower;
    std::vector<double> upper;
    std::vector<int> basis;
    std::vector<int> row_of;
    std::vector<std::uint8_t> at_upper;
    int phase = 0;
  };

  // A new problem: `rows` x `columns` zero matrix, zero rhs and objective, bounds [0, inf).
  void reset(int rows, int columns);
  void set_coefficient(int row, int column, double value);
  void set_rhs(int row, double value);
  // Before a solve. After one, a nonbasic column keeps its basis position and the basic values
  // follow its move to the new bound.
  void set_bounds(int column, double lower, double upper);
  void set_objective(int column, double coefficient);
  // Replaces the whole structural objective at once (one reduced-cost update in phase 2).
  void set_objective(std::span<const double> coefficients);

  // Phase 1 from the artificial basis. kOptimal: a feasible basis is loaded. kInfeasible: the
  // phase-1 state is kept, so infeasibility() and row_dual() describe the certificate.
  Status find_feasible_basis();
  // Phase 2 from the current feasible basis.
  Status maximize();
  // From a basis whose basic values may break their bounds (after replace_column(), set_bounds()
  // or shift_rhs()), pivots the furthest-out row to its bound until every row keeps its bounds
  // (kOptimal: a feasible basis, the objective not considered), in at most `step_limit` pivots
  // and bound flips. Column `held` keeps its value. kInfeasible: a row that no column can bring
  // inside proves there is no feasible point.
  Status restore_feasibility(int held, int step_limit);

  // Replaces a column's coefficients (one per row), keeping the basis: the new tableau column
  // is B^-1 times the new one, read off the artificial columns, and a basic column is pivoted
  // back into its row. False (nothing changed) when that would make the basis singular. The
  // basis may then be primal infeasible: see primal_feasible().
  bool replace_column(int column, std::span<const double> values);
  // The same, with the negation of another column's current coefficients (a mirror column).
  bool replace_column_with_negation(int column, int source);
  bool primal_feasible() const;
  // B^-1 a for a column a (one entry per row): when the right-hand side moves by -t a, the basic
  // values move by -t B^-1 a.
  void basis_solve(std::span<const double> values, std::vector<double>& out) const;
  // Per row, how far its basic value may move down and up and still hold the bounds as
  // primal_feasible() accepts them (infinite past an infinite bound).
  void feasible_moves(std::vector<double>& down, std::vector<double>& up) const;
  bool basic(int column) const { return row_of_[static_cast<std::size_t>(column)] >= 0; }
  // A new right-hand side for one row, keeping the basis (the basic values follow); it may leave
  // the basis primal infeasible.
  void shift_rhs(int row, double value);

  void save(Snapshot& snapshot) const;
  void restore(const Snapshot& snapshot);
  // restore() of the basis alone, for a snapshot of the problem loaded now whose columns and
  // right-hand sides changed since only through replace_column(): the constraint matrix is not
  // copied back (the next replace_column() rewrites the column that differs).
  void restore_basis(const Snapshot& snapshot);

  double objective_value() const;
  double value(int column) const;
  // Whether the column is nonbasic and at its upper bound (a bound that holds it back).
  bool nonbasic_at_upper(int column) const;
  // Dual of a row, y = c_B^T B^-1: the derivative of the current phase's objective with
  // respect to that row's right-hand side (a supergradient of the optimal value of a maximum).
  double row_dual(int row) const;
  // Phase 1: the sum of artificials (the infeasibility, minimised).
  double infeasibility() const;
  std::int64_t pivots() const { return pivots_; }

 private:
  enum Phase { kNoBasis = 0, kPhaseOne = 1, kPhaseTwo = 2 };
  enum class StepResult { kMoved, kDegenerate, kUnbounded };

  double* row(int i) { return tableau_.data() + static_cast<std::size_t>(i) * width_; }
  const double* row(int i) const { return tableau_.data() + static_cast<std::size_t>(i) * width_; }
  double nonbasic_value(int column) const;
  void load_artificial_basis();
  void compute_reduced_costs(const std::vector<double>& costs);
  void enter_phase_two();
  Status iterate();
  int choose_entering(bool smallest_index) const;
  bool row_gap(int i, double rate, double& gap, double& speed) const;
  int choose_leaving(int entering, double direction, bool bland, double& step);
  StepResult step(int entering, bool bland);
  void pivot(int pivot_row, int entering);
  // replace_column once the new tableau column B^-1 a is known (the matrix is the caller's).
  bool install_column(int column, const std::vector<double>& entry);

  int rows_ = 0;
  int columns_ = 0;             // structural
  int width_ = 0;               // structural + artificial
  std::vector<double> matrix_;  // rows_ x columns_, row-major, as loaded
  std::vector<double> rhs_;
  std::vector<double> cost_;   // structural objective (width_, artificials 0)
  std::vector<double> lower_;  // width_
  std::vector<double> upper_;  // width_
  std::vector<double> artificial_sign_;

  // The basis: tableau B^-1 [A | S] (S = artificial columns), basic values, reduced costs.
  std::vector<double> tableau_;
  std::vector<double> basic_values_;
  std::vector<double> reduced_costs_;
  std::vector<double> phase_cost_;      // objective of the running phase (width_)
  std::vector<int> basis_;              // column basic in each row
  std::vector<int> row_of_;             // row of a basic column, -1 when nonbasic
  std::vector<std::uint8_t> at_upper_;  // nonbasic column sits at its upper bound
  std::vector<double> column_scratch_;
  std::vector<double> start_values_;  // load_artificial_basis: each structural column's value
  std::vector<double> gaps_;          // choose_leaving, per row (see row_gap)
  std::vector<double> speeds_;        // 0 for a row that does not block
  Phase phase_ = kNoBasis;
  std::int64_t pivots_ = 0;
};

}  // namespace graspless::mechanics
