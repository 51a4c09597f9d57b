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
  bool solve_bound(int finger, double sign, double& value);

  const ContactModel* model_;
  DenseSimplex simplex_;
  DenseSimplex::Snapshot feasible_;
  std::vector<Generator> columns_;  // the generators as loaded
  std::vector<double> objective_;   // scratch
  ForceSpread spread_;
  std::int64_t solves_ = 0;
};

}  // namespace graspless::mechanics
