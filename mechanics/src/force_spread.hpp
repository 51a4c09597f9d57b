#pragma once

// How far the contact forces of one step are left open by the quasi-static model.
//
// The stability z asks whether *some* equilibrium exists for every disturbance. Physics picks
// one equilibrium, and where the model leaves a force free (the floor loads of four or more
// support vertices; the split of a push between a position finger and a force finger's
// tangential tracking) it picks by compliances the model does not have. A step whose balance
// needs one particular choice (the side finger must push, the opposed finger must stay under
// its limit) then fails in the replay although z is high. The spread closes that gap: over every
// undisturbed equilibrium at the step's controls, each position finger's normal force must stay
// inside (0, Nmax) with a margin, so the finger keeps pushing and stays within its limit however
// the free forces are resolved.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "contact_model.hpp"
#include "dense_simplex.hpp"
#include "small_lu.hpp"

namespace graspless::mechanics {

// Which resolutions of the free forces the spread ranges over.
struct SpreadModel {
  // Floor loads linear in the vertex position: a rigid body on a uniformly compliant floor,
  // which fixes them from the net normal force and the two tilting moments. Off: every
  // distribution that balances counts.
  bool compliant_floor = true;
  // The sliding support vertices' loads may also be negative (the linear floor pulling), so the
  // splits range over every balance of the fingers' forces whether or not the footprint could
  // carry it, and the lowest support over them says whether some split tips the object. A
  // vertex at the rotation centre keeps a load >= 0, as its friction cone needs one.
  bool free_sliding_loads = false;
};

struct ForceSpread {
  enum class Outcome { kSolved, kNoEquilibrium, kFailed };
  Outcome outcome = Outcome::kFailed;
  // The lowest of: each force finger's command; over position fingers, min(lowest normal force,
  // Nmax - highest); with free sliding loads, the lowest support. kZCap without any.
  double margin = kZCap;
  int binding_finger = -1;  // the finger that sets the margin, -1 when the support does
  // With free sliding loads: over the splits and the footprint's edges, the lowest load the
  // footprint carries away from an edge (below zero: some split tips the object over it). Unset
  // when the solve stopped before it.
  std::optional<double> lowest_support;
  // Solved as a determinate balance whose one solution has every multiplier >= 0. With a margin
  // >= 0 (each position finger's force then inside [0, Nmax]) it is also a solution of the
  // undisturbed LPs over the same generators, which take no pulling load.
  bool nonnegative_point = false;
  std::vector<double> lowest;   // per finger, over the equilibria (force fingers: the command)
  std::vector<double> highest;  // per finger
};

class ForceSpreadSolver {
 public:
  // `solve_points`: answer a determinate balance (see solve_point) by one linear solve. Off,
  // every spread is found by its LPs (the tests compare the two).
  explicit ForceSpreadSolver(const ContactModel& model, bool solve_points = true)
      : model_(&model), solve_points_(solve_points) {}

  // `generators`: the step's, as ContactModel::build_generators makes them (with the
  // fingertip friction the planner allows). Stops as soon as the margin is below `stop_below`
  // (then it is an upper bound).
  const ForceSpread& solve(std::span<const Generator> generators,
                           std::span<const FingerControl> controls, const SpreadModel& spread,
                           double stop_below);

  std::int64_t solves() const { return solves_; }
  // Spreads answered by one linear solve, without an LP.
  std::int64_t point_solves() const { return point_solves_; }

 private:
  enum class PointSolve {
    kPoint,           // the balance has one solution, within the bounds: point_ holds it
    kNoEquilibrium,   // its one solution breaks a bound
    kNotDeterminate,  // not square, near singular, or too close to a bound to tell: use the LPs
  };
  // A balance with as many unknowns as equations (each sliding load counted once, whatever
  // its sign may be) and a well-conditioned matrix has one solution: the equilibria are that
  // point or none, and every range of the spread is its value there.
  PointSolve solve_point(std::span<const Generator> generators,
                         std::span<const FingerControl> controls, const SpreadModel& spread);
  // Fills point_lu_'s leading block with the balance of point_layout_ (one column per
  // generator) and returns its 1-norm.
  double fill_point_matrix(std::span<const Generator> generators, const Eigen::MatrixXd& patterns);
  // Over point_, the normal force finger `finger` exerts and the load the footprint carries
  // away from `edge`.
  double point_finger_force(std::span<const Generator> generators, int finger) const;
  double point_support(std::span<const Generator> generators, const Eigen::MatrixXd& weights,
                       Eigen::Index edge) const;

  void load(std::span<const Generator> generators, std::span<const FingerControl> controls,
            const SpreadModel& spread);
  // Swaps changed generator columns into the last feasible basis; false when the problem's
  // shape differs or the basis is not feasible afterwards (then load() and a phase 1).
  bool reload_columns(std::span<const Generator> generators,
                      std::span<const FingerControl> controls, const SpreadModel& spread);
  // Where the rows of a balance are: the six equilibrium rows, one per force finger (its
  // command), then the floor-compliance rows.
  struct RowLayout {
    std::vector<int> force_row;  // per finger, its command's row or -1
    int pattern_row = 0;         // the first floor-compliance row
    int rows = 0;
  };
  static void lay_out_rows(std::span<const FingerControl> controls, Eigen::Index patterns,
                           RowLayout& layout);
  // The right-hand side of every row: the load, the commands, zero compliance.
  void row_rhs(std::span<const FingerControl> controls, const RowLayout& layout,
               std::vector<double>& rhs) const;
  // One generator's coefficients in every row of `layout`.
  static void column_values(const Generator& g, const Eigen::MatrixXd& patterns,
                            const RowLayout& layout, std::vector<double>& values);
  // Structural column c: a generator, or a mirror (the negated generator of a sliding vertex).
  void structural_column(std::size_t c, const Eigen::MatrixXd& patterns,
                         std::vector<double>& values) const;
  bool solve_bound(int finger, double sign, double& value);
  // The lowest load the footprint carries away from one of its edges (a row of support_weights).
  bool solve_support(const Eigen::MatrixXd& weights, Eigen::Index edge, double& value);
  const Eigen::MatrixXd& support_weights();
  // The floor-load patterns a compliant floor cannot produce, one column each (none without
  // the compliant floor or with three vertices or fewer).
  const Eigen::MatrixXd& load_patterns(const SpreadModel& spread);

  const ContactModel* model_;
  DenseSimplex simplex_;
  std::vector<Generator> columns_;  // the generators as loaded
  // With free sliding loads: per mirror column (after the generators), the sliding vertex's
  // generator it negates.
  std::vector<std::size_t> mirrored_;
  std::vector<FingerControl> controls_;  // the controls as loaded
  bool compliant_floor_ = true;          // the spread model as loaded
  bool free_sliding_loads_ = false;
  RowLayout layout_;                   // the rows of the loaded LP
  bool feasible_basis_ = false;        // the simplex holds a feasible basis of the loaded LP
  std::vector<double> column_;         // scratch
  std::vector<std::uint8_t> changed_;  // scratch: reload_columns' replaced generators
  std::vector<double> objective_;      // scratch
  std::vector<Eigen::Vector2d> pattern_footprint_;  // the footprint `patterns_` was made for
  Eigen::MatrixXd patterns_;
  std::vector<Eigen::Vector2d> support_footprint_;  // the footprint `support_weights_` is for
  Eigen::MatrixXd support_weights_;
  Eigen::MatrixXd no_patterns_;
  ForceSpread spread_;
  bool solve_points_ = true;
  // solve_point's scratch: the balance (one column per generator), then its factors.
  static constexpr int kMaxPointRows = 16;
  SmallLu<kMaxPointRows> point_lu_;
  RowLayout point_layout_;         // for point_controls_
  std::vector<double> point_rhs_;  // for point_controls_
  std::vector<FingerControl> point_controls_;
  bool point_rows_laid_out_ = false;
  std::vector<int> vertex_generators_;         // per footprint vertex, its floor generators
  std::array<double, kMaxPointRows> point_{};  // solve_point's solution, per generator
  std::int64_t solves_ = 0;
  std::int64_t point_solves_ = 0;
};

}  // namespace graspless::mechanics
