#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "contact_model.hpp"
#include "dense_simplex.hpp"
#include "graspless/mechanics/stability.hpp"

namespace graspless::mechanics {

// What one set of corner solves found at fixed commands N.
struct CornerEvaluation {
  enum class Outcome {
    kSolved,      // equilibrium without disturbance exists; corners solved (maybe not all)
    kInfeasible,  // no equilibrium even without disturbance
    kFailed,      // the simplex hit its iteration limit: use the reference solver
  };
  Outcome outcome = Outcome::kFailed;
  double z = kInfeasibleZ;  // min over the corners solved: the stability when `complete`
  bool complete = false;    // every corner solved or shown not to lower z, so z is exact (it may
                            // still be below the threshold, when the last corner fell below)
  // Per corner solved to its optimum, in solve order: the corner's largest r, and its
  // supergradient with respect to each finger's command (the dual of the finger's normal-force
  // row).
  std::vector<int> corners;
  std::vector<double> corner_z;
  std::vector<double> slopes;  // [solved position * finger count + finger]
  // kInfeasible: the phase-1 infeasibility w(N) > 0 and its subgradient dw/dN per finger; any
  // feasible N' has w(N) + slope . (N' - N) <= 0.
  double infeasibility = 0.0;
  std::vector<double> infeasibility_slopes;
};

// The 16 corner LPs of docs/mechanics.md for one step at fixed modes and commands:
//   max r  s.t.  sum_g x_g w_g + r d_k = load,  per finger i: sum_{g of i} x_g - s_i = rhs_i,
//   0 <= r <= kZCap, x >= 0, with s_i in [0, Nmax] and rhs_i = 0 for a position finger and
//   s_i = 0, rhs_i = N_i for a force finger.
// The corners differ only in the r column and r = 0 is common to all, so phase 1 runs once with r
// fixed at 0 (from the last feasible basis when the step and controls changed little since) and
// every corner solved starts from that basis with its own r column swapped in. Most corners are
// not solved: a short search shows they cannot lower the smallest z so far (see evaluate()).
class CornerSolver {
 public:
  explicit CornerSolver(const ContactModel& model) : model_(&model) {}

  // The step's contact generators; the finger rows follow the generators' finger indices.
  void load_step(std::span<const Generator> generators, int finger_count);
  // Modes and commands (a position finger's command is ignored).
  void set_controls(std::span<const ControlMode> modes, std::span<const double> commands);
  void set_controls(std::span<const FingerControl> controls);

  // The commands of force finger `finger` (the other fingers as set) for which the undisturbed
  // equilibrium exists: an interval, the projection of a polyhedron.
  struct CommandRange {
    enum class Outcome { kRange, kEmpty, kFailed };
    Outcome outcome = Outcome::kFailed;
    double lo = 0.0;
    double hi = 0.0;
  };
  CommandRange command_range(int finger);

  // Solves the corners, the binding corner of the previous call first, stopping as soon as one
  // is below `stop_below` (pass -1 for the exact z). A corner is not solved when the point the
  // last solve ended at shows that it reaches the smallest z so far. `lower_bounds`, when given,
  // holds a proven lower bound on each corner's z: a corner whose bound exceeds the smallest z so
  // far cannot be the smallest and is skipped (z stays exact). A corner that reaches the smallest z
  // so far is not recorded either, so every recorded corner value and slope is exact.
  const CornerEvaluation& evaluate(double stop_below, std::span<const double> lower_bounds = {});
  // Whether every corner's largest r is at least `cap`, shown by a feasible point with r = cap
  // for each: read off the phase-1 basis and the bases later searches end at (see
  // CapMoves::reaching), else a short search from where the last ended, else a solve capped
  // there. False also when the equilibrium without disturbance does not exist or a solve
  // failed: evaluate() tells those apart. The last evaluation's record is not kept (a corner solved
  // below the cap may be appended to it); evaluate() makes a new one.
  bool every_corner_reaches(double cap);
  // Whether the equilibrium without disturbance exists (kSolved), by phase 1 alone: no corner
  // is solved. kInfeasible records the infeasibility certificate as evaluate() does.
  CornerEvaluation::Outcome undisturbed();

  int finger_count() const { return finger_count_; }
  std::int64_t solves() const { return solves_; }
  // Phase 1s answered from the last feasible basis, without a phase 1 of their own.
  std::int64_t warm_starts() const { return warm_starts_; }
  // Corners shown to reach the cap where the last corner's solve ended, without a solve of
  // their own.
  std::int64_t certified_at_cap() const { return certified_at_cap_; }
  // Corners every_corner_reaches() showed at a basis it was at, without a search of their own.
  std::int64_t shown_at_basis() const { return shown_at_basis_; }
  std::int64_t pivots() const { return simplex_.pivots(); }

 private:
  int r_column() const { return 0; }
  int slack_column(int finger) const { return 1 + generator_count_ + finger; }
  enum class CornerSolve {
    kSolved,      // z is the corner's largest r
    kAtLeastCap,  // the corner's largest r is at least the cap
    kFailed,
  };
  CornerSolve solve_corner(int corner, bool at_phase_one_basis, double cap, double& z);
  // Whether a few pivots from where the last corner's search or solve ended (or from the phase-1
  // basis), with this corner's disturbance in r's column, find a feasible point with r at the
  // cap: then this corner's largest r is at least the cap. Leaves the simplex at that point, or
  // anywhere when false (the next solve restores the phase-1 basis).
  bool reaches_cap_where_the_last_ended(int corner, double cap);
  // At one basis, r nonbasic: how far each basic value may move down and up within its bounds,
  // and how it moves per unit of r along each axis of the disturbance box (B^-1 axis_i).
  struct CapMoves {
    std::vector<double> down;
    std::vector<double> up;
    std::array<std::vector<double>, kCornerAxes> axis;
    // The corners of `candidates` (bit k for corner k) that have a feasible point with r = cap at
    // this basis, r sitting there at 0 (`current` -1) or at the cap in corner `current`'s
    // column. A search from there would find it without a pivot.
    std::uint32_t reaching(double cap, int current, std::uint32_t candidates) const;
  };
  // CapMoves at the simplex's current basis.
  void measure_moves(CapMoves& moves);
  void record_infeasibility();
  void set_command_column(int finger_row, double value);
  void build();
  void generator_column(int g, std::vector<double>& values) const;
  bool warm_start();
  void remember_feasible_basis();

  const ContactModel* model_;
  DenseSimplex simplex_;
  DenseSimplex::Snapshot feasible_at_zero_;  // the last feasible basis, r = 0
  std::vector<Generator> warm_generators_;   // the generators feasible_at_zero_ holds
  int warm_finger_count_ = 0;
  bool warm_ = false;                  // feasible_at_zero_ holds a feasible basis
  std::vector<Generator> generators_;  // as loaded
  int generator_count_ = 0;
  int finger_count_ = 0;
  std::vector<double> corner_column_;  // scratch: the r column of one corner
  std::vector<ControlMode> modes_;     // scratch for set_controls(FingerControl)
  std::vector<double> commands_;
  std::vector<double> finger_rhs_;   // the finger rows' right-hand sides as set
  std::vector<double> slack_upper_;  // the finger slacks' upper bounds as set
  std::vector<double> column_;       // scratch: one generator's column
  CapMoves moves_;                   // scratch: every_corner_reaches()' reading of a basis
  int first_corner_ = 0;             // the corner that bound last time
  CornerEvaluation evaluation_;
  std::int64_t solves_ = 0;
  std::int64_t warm_starts_ = 0;
  std::int64_t certified_at_cap_ = 0;
  std::int64_t shown_at_basis_ = 0;
};

}  // namespace graspless::mechanics
