#pragma once

// The data of docs/mechanics.md that every stability solver shares: the unit contact wrenches of
// one step, the 16 disturbance corners, the load, and the control-mode rules.

#include <Eigen/Core>
#include <array>
#include <optional>
#include <span>
#include <vector>

#include "graspless/mechanics/stability.hpp"
#include "graspless/model/body.hpp"
#include "graspless/model/pose.hpp"
#include "graspless/model/scene.hpp"

namespace graspless::mechanics {

using Wrench = Eigen::Matrix<double, 6, 1>;
inline constexpr int kWrenchRows = 6;
inline constexpr int kCorners = 16;
// The disturbance box's axes: corner k is the sum over axes i of axis i, taken with + where bit i
// of k is set and with - where it is not.
inline constexpr int kCornerAxes = 4;

// A contact force generator: a direction at a point, owned by a floor vertex or a finger.
struct Generator {
  Wrench wrench;    // force and moment about the centre of mass of a unit multiplier
  int finger;       // -1 for floor contacts
  int vertex = -1;  // the footprint vertex of a floor contact, -1 for fingers
};

// Widens `into` by `range`: the smaller margin, each finger's lower lowest and higher highest
// (no ranges once either has no equilibrium).
void merge_force_ranges(ForceRange& into, const ForceRange& range);
// The same, where an empty `into` becomes `range`.
void merge_force_ranges(std::optional<ForceRange>& into, const ForceRange& range);

class ContactModel {
 public:
  ContactModel(const Scene& scene, const Body& body);

  const Body& body() const { return *body_; }
  const StepRules& rules() const { return rules_; }
  double max_normal_force() const { return max_normal_force_; }
  // The disturbance corners (+-1, +-1, +-1, 0, 0, +-ell): forces and yaw moment only.
  const std::array<Wrench, kCorners>& corners() const { return corners_; }
  // The box's axes (1, 0, 0, 0, 0, 0), (0, 1, 0, ...), (0, 0, 1, ...) and (0, ..., 0, ell), in
  // the bit order of the corners' indices.
  const std::array<Wrench, kCornerAxes>& corner_axes() const { return corner_axes_; }
  // What the contacts must carry without disturbance: the weight.
  Wrench load() const;

  // Which fingertip friction the generators allow.
  enum class FingerFriction {
    kCone,        // docs/mechanics.md: the polyhedral cone
    kHorizontal,  // only its horizontal part: a side-face finger gets -n +- mu t1
    // kHorizontal, and a finger pressing from above (on_top_face) only presses: no friction.
    kHorizontalWithoutPressingFriction,
  };
  // The friction of the undisturbed balances: kHorizontal under the vertical-friction rule.
  FingerFriction balance_friction() const {
    return rules_.horizontal_finger_friction ? FingerFriction::kHorizontal : FingerFriction::kCone;
  }

  // Floor vertex generators (one per sliding vertex, a cone for a vertex that does not move),
  // then the generators of each finger (cone_edges of them for kCone), in finger order.
  // Replaces `out`.
  void build_generators(const Pose& pose, const Eigen::Vector3d& step,
                        std::span<const FingerLocation> fingers, std::vector<Generator>& out,
                        FingerFriction friction = FingerFriction::kCone) const;
  // The two parts of build_generators(), for callers that vary the step at fixed fingers: the
  // floor's generators replace `out`, the fingers' are appended to it.
  void build_floor_generators(const Pose& pose, const Eigen::Vector3d& step,
                              std::vector<Generator>& out) const;
  void build_floor_generators(const WorldToObject& to_object, const Eigen::Vector3d& step,
                              std::vector<Generator>& out) const;
  void append_finger_generators(std::span<const FingerLocation> fingers,
                                std::vector<Generator>& out, FingerFriction friction) const;

  // Step directions within the rules' direction tolerance of `step` (world frame): `step` plus
  // m e for e = +-x, +-y and +-1/ell in the rotation, where m = tan(tolerance) times the step's
  // speed at the footprint rim (|translation| + |rotation| ell). None when the tolerance is 0.
  // (Held in place: the step check asks for them at every step.)
  struct StrayedSteps {
    std::array<Eigen::Vector3d, 6> steps;
    int count = 0;
    const Eigen::Vector3d* begin() const { return steps.data(); }
    const Eigen::Vector3d* end() const { return steps.data() + count; }
  };
  StrayedSteps strayed_steps(const Eigen::Vector3d& step) const;

  std::vector<std::vector<ControlMode>> admissible_modes(
      std::span<const FingerLocation> fingers) const;
  bool modes_admissible(std::span<const FingerLocation> fingers,
                        std::span<const ControlMode> modes) const;

  // The largest command the planner gives each finger (the model allows [0, Nmax]). The
  // LP may balance a pinch with vertical finger friction, an internal force no controller
  // commands and the replay does not reproduce; a finger in a pinch is therefore held where the
  // grip works without it:
  // - at most opposed_force_ceiling(), so that the opposed position finger, which carries the
  //   command plus the floor friction along the pinch axis plus the disturbance, stays within
  //   Nmax without fingers pressing the object down (Nmax - (mu m g + z_min) on vertical
  //   faces; less on slanted ones, whose fingers press the object onto the floor);
  // - at most m g r / |dh|, where dh is the height difference of the two contacts and r the
  //   footprint's inradius: the pinch's couple N dh is then one the weight can hold by shifting
  //   the floor's normal forces, not one that needs the fingers to pull up and press down.
  // The ceilings depend on the fingers only, not on their modes, so that an assignment with more
  // force fingers stays dominated (see stability.cpp's undominated()).
  std::vector<double> planning_command_ceilings(std::span<const FingerLocation> fingers) const;
  // Whether controls (from an earlier step) obey the rules and those ceilings.
  bool planning_controls_admissible(std::span<const FingerLocation> fingers,
                                    std::span<const FingerControl> controls) const;
  // The same, with the fingers' planning_command_ceilings() already at hand.
  bool planning_controls_admissible(std::span<const FingerLocation> fingers,
                                    std::span<const FingerControl> controls,
                                    std::span<const double> ceilings) const;
  // The largest command of `commanded` that the opposed finger `holding` balances within Nmax,
  // with the object's whole floor friction and a disturbance of z_min against it.
  double opposed_force_ceiling(const FingerLocation& commanded,
                               const FingerLocation& holding) const;

  // A finger on a face whose normal points up (n_z >= 0.5): it presses from above and is
  // force-controlled.
  bool on_top_face(const FingerLocation& finger) const;

 private:
  bool opposed(const FingerLocation& a, const FingerLocation& b) const;

  const Body* body_;
  double max_normal_force_;
  double mu_floor_;
  double mu_finger_;
  double weight_;  // m g
  double z_min_;
  StepRules rules_;
  double footprint_inradius_;
  double ell_;
  std::array<Wrench, kCornerAxes> corner_axes_;
  std::array<Wrench, kCorners> corners_;
  std::vector<double> cone_cos_;
  std::vector<double> cone_sin_;
};

}  // namespace graspless::mechanics
