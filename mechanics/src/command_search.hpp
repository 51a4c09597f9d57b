#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "corner_solver.hpp"
#include "dense_simplex.hpp"
#include "graspless/mechanics/stability.hpp"

namespace graspless::mechanics {

// What a search over the force fingers' commands found.
struct CommandChoice {
  enum class Outcome {
    kFound,       // `commands` reach z (the optimum, or the closest commands reaching z_min)
    kInfeasible,  // no commands give an equilibrium (or, for closest(), reach z_min)
    kGaveUp,      // maximize(): the best z is proven <= give_up_at; upper_bound holds the proof
    kFailed,      // no convergence or a failed LP: use the reference solver
  };
  Outcome outcome = Outcome::kFailed;
  double z = kInfeasibleZ;
  double upper_bound = kZCap;    // on the largest z over all commands
  std::vector<double> commands;  // per finger; 0 for position fingers
};

// Optimises the commands N of the force-controlled fingers, which the 16 corners share.
//
// Why not one LP over all corners: z(N) = min_k z_k(N) where each z_k is the optimal value of a
// corner LP whose right-hand side is linear in N, so z is concave and piecewise linear in the
// (1-2) commands and every corner LP's row duals give a supergradient. Kelley's cutting-plane
// method exploits that: a master LP over (t, N) holds the cuts t <= z_k(N_j) + g_kj . (N - N_j)
// from the evaluated points N_j (and, where N_j has no equilibrium, the phase-1 cut
// w(N_j) + s_j . (N - N_j) <= 0); its optimum is an upper bound on max z and its argmax the next
// point. For piecewise-linear z this ends after a few corner sets (16 small LPs each) with the
// bound met, instead of one LP 16 times the size.
class CommandSearch {
 public:
  explicit CommandSearch(double max_normal_force) : max_normal_force_(max_normal_force) {}

  // The largest z over the commands, starting at `start` (per finger). Stops with kGaveUp once
  // the bound shows the largest z is at most `give_up_at`, and with kFound at the first commands
  // whose z is at least `enough` (then z is theirs, not the largest). `ceilings` (per finger, or
  // empty for Nmax everywhere) bounds each command from above.
  CommandChoice maximize(CornerSolver& corners, std::span<const ControlMode> modes,
                         std::span<const double> start, double give_up_at,
                         std::span<const double> ceilings = {},
                         double enough = DenseSimplex::kInfinity);

  // The commands closest to `target` in L1 among those reaching z_min (the same cutting planes
  // with t fixed at z_min, and the distance as objective). `seed`, when given, is an
  // evaluation at `target` itself, whose cuts are reused.
  CommandChoice closest(CornerSolver& corners, std::span<const ControlMode> modes,
                        std::span<const double> target, double z_min, const CornerEvaluation* seed,
                        std::span<const double> ceilings = {});

  std::int64_t master_solves() const { return master_solves_; }
  std::int64_t evaluations() const { return evaluations_; }

 private:
  // A valid inequality on (t, N): t_coefficient * t + n . N <= rhs.
  struct Cut {
    double t_coefficient;
    std::vector<double> n;
    double rhs;
  };
  // The best point maximize() has evaluated.
  struct Incumbent {
    std::vector<double> point;
    double z = kInfeasibleZ;
    bool found() const { return !point.empty(); }
  };

  void start_search(std::span<const ControlMode> modes, std::span<const double> ceilings);
  CornerSolver::CommandRange::Outcome narrow_to_equilibrium_range(CornerSolver& corners,
                                                                  std::vector<double>& point);
  const CornerEvaluation& evaluate(CornerSolver& corners, std::span<const double> point,
                                   double stop_below);
  void remember_corners(const CornerEvaluation& evaluation, std::span<const double> point);
  std::span<const double> chord_lower_bounds(std::span<const double> point);
  void add_cuts(const CornerEvaluation& evaluation, std::span<const double> point, double below);
  std::vector<double> full_commands(std::span<const double> point) const;
  std::vector<double> force_commands(std::span<const double> commands) const;
  std::vector<double> halfway_if_far(std::span<const double> from, std::vector<double> to) const;
  static double stop_threshold(const Incumbent& best, double give_up_at);
  void learn(const CornerEvaluation& evaluation, std::span<const double> point, Incumbent& best);
  CommandChoice conclusion(CommandChoice::Outcome outcome, double z, double bound,
                           std::span<const double> point) const;
  DenseSimplex::Status solve_max_master(double& bound, std::vector<double>& next);
  DenseSimplex::Status solve_closest_master(std::span<const double> target, double z_required,
                                            std::vector<double>& next);

  double max_normal_force_;
  std::vector<ControlMode> modes_;
  std::vector<int> force_fingers_;  // the master's N variables, as finger indices
  std::vector<double> ceiling_;     // per force finger: the largest command allowed
  std::vector<double> lower_;       // the master's bounds on them
  std::vector<double> upper_;
  std::vector<Cut> cuts_;
  // One force finger: the (N, z_k) each corner was solved at, for concavity lower bounds.
  std::array<std::vector<std::pair<double, double>>, kCorners> solved_at_;
  std::array<double, kCorners> lower_bounds_{};
  DenseSimplex master_;
  std::vector<double> commands_;  // scratch: full command vector
  std::int64_t master_solves_ = 0;
  std::int64_t evaluations_ = 0;
};

}  // namespace graspless::mechanics
