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
#include <span>
#include <vector>

#include "contact_model.hpp"
#include "dense_simplex.hpp"

namespace graspless::mechanics {

// Which resolutions of the free forces the spread ranges over.
struct SpreadModel {
  // Floor loads linear in the vertex position: a rigid body on a uniformly compliant floor,
  // which fixes them from the net normal force and the two tilting moments. Off: every
  // distribution that balances counts.
  bool compliant_floor = true;
};

struct ForceSpread {
  enum class Outcome { kSolved, kNoEquilibrium, kFailed };
  Outcome outcome = Outcome::kFailed;
  // min over position fingers of min(lowest normal force, Nmax - highest); kZCap without any.
  double margin = kZCap;
  int binding_finger = -1;      // the finger that sets the margin
  std::vector<double> lowest;   // per finger, over the equilibria (force fingers: the command)
  std::vector<double> highest;  // per finger
};

class ForceSpreadSolver {
 public:
  explicit ForceSpreadSolver(const ContactModel& model) : model_(&model) {}

  // `generators`: the step's, as ContactModel::build_generators makes them (with the
  // fingertip friction the planner allows). Stops as soon as the margin is below `stop_below`
  // (then it is an upper bound).
  const ForceSpread& solve(std::span<const Generator> generators,
                           std::span<const FingerControl> controls, const SpreadModel& spread,
                           double stop_below);

  std::int64_t solves() const { return solves_; }

 private:
  void load(std::span<const Generator> generators, std::span<const FingerControl> controls,
            const SpreadModel& spread);
  // Swaps changed generator columns into the last feasible basis; false when the problem's
  // shape differs or the basis is not feasible afterwards (then load() and a phase 1).
  bool reload_columns(std::span<const Generator> generators,
                      std::span<const FingerControl> controls, const SpreadModel& spread);
  // One generator's coefficients in every row of the loaded shape.
  void column_values(const Generator& g, const Eigen::MatrixXd& patterns,
                     std::vector<double>& values) const;
  bool solve_bound(int finger, double sign, double& value);
  // The floor-load patterns a compliant floor cannot produce, one column each (none without
  // the compliant floor or with three vertices or fewer).
  const Eigen::MatrixXd& load_patterns(const SpreadModel& spread);

  const ContactModel* model_;
  DenseSimplex simplex_;
  std::vector<Generator> columns_;       // the generators as loaded
  std::vector<FingerControl> controls_;  // the controls as loaded
  bool compliant_floor_ = true;          // the spread model as loaded
  std::vector<int> force_row_;           // per finger, its command's row or -1
  int pattern_row_ = 0;                  // the first floor-compliance row
  bool feasible_basis_ = false;          // the simplex holds a feasible basis of the loaded LP
  std::vector<double> column_;           // scratch
  std::vector<double> objective_;        // scratch
  std::vector<Eigen::Vector2d> pattern_footprint_;  // the footprint `patterns_` was made for
  Eigen::MatrixXd patterns_;
  Eigen::MatrixXd no_patterns_;
  ForceSpread spread_;
  std::int64_t solves_ = 0;
};

}  // namespace graspless::mechanics
