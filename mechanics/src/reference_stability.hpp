#pragma once

// The reference formulation of docs/mechanics.md on GLPK: one LP per disturbance corner with the
// commands fixed, and one coupled LP over all 16 corners when force commands are free. It is
// the cross-check of the fast path in stability.cpp (tests, benchmarks) and its fallback.
// Same contract as the matching StabilityEvaluator methods. Not thread-safe; GLPK objects must
// be created, used and destroyed in one thread (see glpk_lp.hpp).

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "contact_model.hpp"
#include "glpk_lp.hpp"
#include "graspless/mechanics/stability.hpp"

namespace graspless::mechanics {

class ReferenceStabilityEvaluator {
 public:
  ReferenceStabilityEvaluator(const Scene& scene, const Body& body);

  StabilityResult evaluate_modes(const Pose& pose, const Eigen::Vector3d& step,
                                 std::span<const FingerLocation> fingers,
                                 std::span<const ControlMode> modes);
  double evaluate_fixed(const Pose& pose, const Eigen::Vector3d& step,
                        std::span<const FingerLocation> fingers,
                        std::span<const FingerControl> controls);
  StabilityResult evaluate_auto(const Pose& pose, const Eigen::Vector3d& step,
                                std::span<const FingerLocation> fingers);
  StabilityResult evaluate_step(const Pose& pose, const Eigen::Vector3d& step,
                                std::span<const FingerLocation> fingers, double z_min,
                                std::span<const FingerControl> previous = {});
  // The parts of evaluate_step (see graspless/mechanics/stability.hpp): the controls, the
  // vertical-friction rule and the pushers' drag.
  StabilityResult step_controls(const Pose& pose, const Eigen::Vector3d& step,
                                std::span<const FingerLocation> fingers, double z_min,
                                std::span<const FingerControl> previous);
  bool holds_without_vertical_friction(const Pose& pose, const Eigen::Vector3d& step,
                                       std::span<const FingerLocation> fingers,
                                       std::span<const FingerControl> controls);
  // The rule that pushers carry the drag: the undisturbed equilibrium with the fingers that press
  // from above exerting no friction (and the others only horizontal friction).
  bool holds_without_pressing_friction(const Pose& pose, const Eigen::Vector3d& step,
                                       std::span<const FingerLocation> fingers,
                                       std::span<const FingerControl> controls);

  // The same contract as StabilityEvaluator::force_range, formulated on its own: the floor
  // loads are a + b x + c y of the vertex position, with a, b, c the LP's variables.
  ForceRange force_range(const Pose& pose, const Eigen::Vector3d& step,
                         std::span<const FingerLocation> fingers,
                         std::span<const FingerControl> controls);

  const ContactModel& model() const { return model_; }

 private:
  // Whether the undisturbed equilibrium exists at `controls` with the finger friction given.
  bool undisturbed_equilibrium(const Pose& pose, const Eigen::Vector3d& step,
                               std::span<const FingerLocation> fingers,
                               std::span<const FingerControl> controls,
                               ContactModel::FingerFriction friction);
  // force_range() at one step direction.
  ForceRange force_range_at(const Pose& pose, const Eigen::Vector3d& step,
                            std::span<const FingerLocation> fingers,
                            std::span<const FingerControl> controls);

 public:
  std::int64_t lp_solves() const {
    return corner_lp_.solves() + coupled_lp_.solves() + range_lp_.solves();
  }

 private:
  // Columns of the coupled LP: [r, N_cmd per force finger, (p, q) per force finger when a
  // target is given, 16 blocks of generators].
  struct CoupledLayout {
    std::vector<int> command_column;  // per finger, -1 for position-controlled
    int distance_columns_begin = 0;
    int blocks_begin = 0;
  };

  void load_corner_lp(std::span<const FingerControl> controls);
  void set_corner(const Wrench& d);
  double solve_corners(double stop_below);
  // `ceilings`: per finger, the largest command; empty for Nmax.
  CoupledLayout load_coupled_lp(std::span<const ControlMode> modes, std::span<const double> target,
                                double r_min, std::span<const double> ceilings);
  void add_coupled_entries(std::span<const ControlMode> modes, const CoupledLayout& layout,
                           std::span<const double> target,
                           std::vector<LinearProgram::Entry>& entries) const;
  void set_coupled_bounds(std::span<const ControlMode> modes, const CoupledLayout& layout,
                          std::span<const double> target, double r_min,
                          std::span<const double> ceilings);
  std::vector<FingerControl> read_commands(std::span<const ControlMode> modes,
                                           const CoupledLayout& layout,
                                           std::span<const double> ceilings) const;
  double ceiling(std::span<const double> ceilings, std::size_t finger) const;
  // evaluate_modes / evaluate_auto with the commands bounded by `planning` ceilings or not.
  StabilityResult best_commands(const Pose& pose, const Eigen::Vector3d& step,
                                std::span<const FingerLocation> fingers,
                                std::span<const ControlMode> modes, bool planning);
  StabilityResult best_modes(const Pose& pose, const Eigen::Vector3d& step,
                             std::span<const FingerLocation> fingers, bool planning);
  // Under `modes`, the commands closest in L1 to `target` (per force finger) among those reaching
  // z_min with the planning ceilings; none without a force finger or when no commands reach it.
  std::optional<StabilityResult> closest_commands(const Pose& pose, const Eigen::Vector3d& step,
                                                  std::span<const FingerLocation> fingers,
                                                  std::span<const ControlMode> modes,
                                                  std::span<const double> target, double z_min);

  ContactModel model_;
  LinearProgram corner_lp_;
  LinearProgram coupled_lp_;
  LinearProgram range_lp_;
  std::vector<Generator> generators_;  // scratch, rebuilt per query
};

}  // namespace graspless::mechanics
