#pragma once

// The data of SPEC section 3 that every stability solver shares: the unit contact wrenches of
// one step, the 16 disturbance corners, the load, and the control-mode rules.

#include <Eigen/Core>
#include <array>
#include <span>
#include <vector>

#include "graspless/model/body.hpp"
#include "graspless/model/mechanics.hpp"
#include "graspless/model/pose.hpp"
#include "graspless/model/scene.hpp"

namespace graspless {

using Wrench = Eigen::Matrix<double, 6, 1>;
inline constexpr int kWrenchRows = 6;
inline constexpr int kCorners = 16;

// A contact force generator: a direction at a point, owned by a floor vertex or a finger.
struct Generator {
  Wrench wrench;  // force and moment about the centre of mass of a unit multiplier
  int finger;     // -1 for floor contacts
};

class ContactModel {
 public:
  ContactModel(const Scene& scene, const Body& body);

  const Body& body() const { return *body_; }
  double max_normal_force() const { return max_normal_force_; }
  // The disturbance corners (+-1, +-1, +-1, 0, 0, +-ell): forces and yaw moment only.
  const std::array<Wrench, kCorners>& corners() const { return corners_; }
  // What the contacts must carry without disturbance: the weight.
  Wrench load() const;

  // Floor vertex generators (one per sliding vertex, a cone for a vertex that does not move),
  // then cone_edges generators per finger, in finger order. Replaces `out`.
  void build_generators(const Pose& pose, const Eigen::Vector3d& step,
                        std::span<const FingerLocation> fingers, std::vector<Generator>& out) const;

  std::vector<std::vector<ControlMode>> admissible_modes(
      std::span<const FingerLocation> fingers) const;
  bool modes_admissible(std::span<const FingerLocation> fingers,
                        std::span<const ControlMode> modes) const;

 private:
  bool on_top_face(const FingerLocation& finger) const;

  const Body* body_;
  double max_normal_force_;
  double mu_floor_;
  double mu_finger_;
  double weight_;  // m g
  double ell_;
  std::array<Wrench, kCorners> corners_;
  std::vector<double> cone_cos_;
  std::vector<double> cone_sin_;
};

}  // namespace graspless
