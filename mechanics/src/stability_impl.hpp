#pragma once

// The inside of StabilityEvaluator: the step's LP solvers and the planner's rules, shared by the
// stability search (stability.cpp) and the step rules (step_rules.cpp).
#include <optional>
#include <span>
#include <vector>

#include "command_search.hpp"
#include "contact_model.hpp"
#include "corner_solver.hpp"
#include "force_spread.hpp"
#include "graspless/mechanics/stability.hpp"
#include "reference_stability.hpp"

namespace graspless::mechanics {

struct StabilityEvaluator::Impl {
  // The best admissible controls, or why there are none worth reporting.
  struct ModeSelection {
    enum class Outcome {
      kBest,    // `result` is the best over the admissible assignments
      kBelow,   // no assignment reaches the z needed; `result.z` is below it
      kFailed,  // a solve failed: use the reference
    };
    Outcome outcome = Outcome::kFailed;
    StabilityResult result;
  };

  Impl(const Scene& s, const Body& b)
      : scene(s),
        body(&b),
        model(s, b),
        corners(model),
        planar_corners(model),
        drag_corners(model),
        spread_solver(model),
        search(s.fingers.max_normal_force) {}

  // The generators the planner's rules allow for the undisturbed balance: fingertip friction
  // only horizontal under the vertical-friction rule, the whole cone otherwise.
  void load_planar(const Pose& pose, const Eigen::Vector3d& step,
                   std::span<const FingerLocation> fingers);
  // load_planar() in two parts, for the directions of one step, which differ only in the floor's
  // generators: the fingers' once, then per direction the floor's before them.
  void load_planar_fingers(std::span<const FingerLocation> fingers);
  void load_planar_step(const WorldToObject& to_object, const Eigen::Vector3d& step);

  // Whether the undisturbed equilibrium exists at `controls` with the generators of
  // load_planar(); nullopt when the solve failed.
  std::optional<bool> planar_equilibrium(std::span<const FingerControl> controls);

  // Whether the undisturbed equilibrium exists at `controls` with only the horizontal part of
  // the side fingers' cones (load_planar()'s generators); the GLPK reference answers when the
  // solve fails.
  bool holds_with_horizontal_friction(const Pose& pose, const Eigen::Vector3d& step,
                                      std::span<const FingerLocation> fingers,
                                      std::span<const FingerControl> controls);

  // Whether a finger presses from above (the rule that pushers carry the drag concerns them).
  bool presses_from_above(std::span<const FingerLocation> fingers) const;

  // Whether the undisturbed equilibrium exists at `controls` with the fingers that press from
  // above exerting no friction (and the others only horizontal friction); the GLPK reference
  // answers when the solve fails.
  bool drag_carried_by_pushers(const Pose& pose, const Eigen::Vector3d& step,
                               std::span<const FingerLocation> fingers,
                               std::span<const FingerControl> controls);

  // The rules beyond z that lighter commands must pass as well: the vertical-friction rule and
  // the pushers' drag (those the scene has on).
  bool undisturbed_rules_hold(const Pose& pose, const Eigen::Vector3d& step,
                              std::span<const FingerLocation> fingers,
                              std::span<const FingerControl> controls);

  // The force range over the undisturbed equilibria of load_planar()'s generators, into `range`
  // (its storage reused); stops once the margin is below `stop_below`.
  // Returns whether the solve found a determinate balance without pulling loads
  // (ForceSpread::nonnegative_point).
  bool force_range(std::span<const FingerControl> controls, double stop_below, ForceRange& range);

  // The force range over the planned step and every strayed one (ContactModel::strayed_steps):
  // the smallest margin, the lowest and the highest force of each finger. Leaves the planned
  // step's generators loaded (load_planar), and sets planned_balance_shown.
  ForceRange step_force_range(const Pose& pose, const Eigen::Vector3d& step,
                              std::span<const FingerLocation> fingers,
                              std::span<const FingerControl> controls, double stop_below);

  // A force finger pressing hard raises the floor friction, which a position finger and the
  // force finger's tangential control then share in a way the model does not fix; lighter
  // commands shrink what is shared, and what pushers must carry alone. Tries the chosen commands
  // scaled down until z reaches z_min, the undisturbed rules hold and (with determinate forces)
  // the force range does; on success replaces `result` and `range`.
  bool lighter_commands(const Pose& pose, const Eigen::Vector3d& step,
                        std::span<const FingerLocation> fingers, double z_min,
                        StabilityResult& result, ForceRange& range);

  // Whether some finger's command is held below Nmax by a pinch ceiling.
  bool ceilings_bind(std::span<const FingerLocation> fingers);
  // model.planning_command_ceilings(fingers), kept for the fingers asked last: a move's steps
  // all have the same fingers.
  const std::vector<double>& planning_ceilings(std::span<const FingerLocation> fingers);

  // Whether a step turned down with the pinch ceilings would reach z_min without them (to tell
  // the ceilings' share of rejections).
  bool reaches_without_ceilings(const Pose& pose, const Eigen::Vector3d& step,
                                std::span<const FingerLocation> fingers, double z_min);

  void load(const Pose& pose, const Eigen::Vector3d& step,
            std::span<const FingerLocation> fingers) {
    model.build_generators(pose, step, fingers, generators);
    corners.load_step(generators, static_cast<int>(fingers.size()));
  }

  // z at fixed modes and commands; stops once below `stop_below` (then z is an upper bound).
  const CornerEvaluation& fixed(std::span<const FingerControl> controls, double stop_below) {
    corners.set_controls(controls);
    return corners.evaluate(stop_below);
  }

  // One assignment's best controls, or (kGaveUp) an upper bound on its z in result.z.
  struct ModeResult {
    enum class Outcome { kSolved, kGaveUp, kFailed };
    Outcome outcome = Outcome::kFailed;
    StabilityResult result;
  };

  // `ceilings`: per finger, the largest command a search may choose (empty: the model's Nmax).
  // `any_reaching`: stop at the first controls that reach `z_needed` (kBest with those), for a
  // caller that asks only whether some do.
  ModeSelection select_modes(std::span<const FingerLocation> fingers, double z_needed,
                             std::span<const FingerControl> previous,
                             std::span<const double> ceilings, bool any_reaching = false);
  // `enough`: as CommandSearch::maximize() takes it.
  ModeResult solve_modes(std::span<const ControlMode> modes, double give_up_at,
                         std::span<const FingerControl> previous, std::span<const double> ceilings,
                         double enough = DenseSimplex::kInfinity);

  // Answers one call with the GLPK reference: created, used and destroyed here, in the calling
  // thread, as GLPK requires.
  template <typename Call>
  auto with_reference(Call call) {
    ++fallbacks;
    ReferenceStabilityEvaluator reference(scene, *body);
    auto result = call(reference);
    reference_solves += reference.lp_solves();
    return result;
  }

  Scene scene;
  const Body* body;
  ContactModel model;
  CornerSolver corners;
  // Their own solvers, so that each keeps its last feasible basis for the next step.
  CornerSolver planar_corners;  // for planar_equilibrium()
  CornerSolver drag_corners;    // for drag_carried_by_pushers()
  ForceSpreadSolver spread_solver;
  CommandSearch search;
  std::vector<Generator> generators;
  std::vector<Generator> planar_generators;
  std::vector<Generator> planar_finger_generators;  // load_planar_fingers()'
  ForceRange force_range_scratch;                   // step_force_range's, per direction
  ForceRange combined_range_scratch;                // and over the directions so far
  std::vector<Generator> drag_generators;           // for drag_carried_by_pushers()
  std::vector<FingerLocation> ceiling_fingers;      // planning_ceilings()' fingers
  std::vector<double> ceilings;                     // and their ceilings
  int planar_finger_count = 0;
  // The last step_force_range() solved the planned step as a determinate balance without
  // pulling loads: an undisturbed equilibrium of load_planar()'s generators at those controls,
  // with each position finger's force inside [0, Nmax] when the margin is at least 0. The
  // vertical-friction rule's LP has that point, so it holds.
  bool planned_balance_shown = false;
  std::int64_t reference_solves = 0;
  std::int64_t fallbacks = 0;
};

}  // namespace graspless::mechanics
