#include "packed_steps.hpp"

#include <cassert>
#include <cmath>
#include <limits>

namespace graspless::planner {

PackedSteps::PackedSteps(std::span<const MoveStep> steps, int finger_count)
    : fingers_(static_cast<std::size_t>(finger_count)) {
  values_.reserve(steps.size() * stride());
  constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
  for (const MoveStep& step : steps) {
    assert(step.controls.size() == fingers_);
    const bool forces = step.forces.has_value();
    const bool bounds = forces && step.forces->lowest.size() == fingers_;
    values_.insert(values_.end(),
                   {step.pose.x, step.pose.y, step.pose.theta, step.z.value_or(kNone),
                    forces ? 1.0 : 0.0, forces && step.forces->equilibrium ? 1.0 : 0.0,
                    forces ? step.forces->margin : kNone, bounds ? 1.0 : 0.0});
    for (std::size_t i = 0; i < fingers_; ++i) {
      const FingerControl& control = step.controls[i];
      values_.insert(values_.end(), {control.mode == ControlMode::kForce ? 1.0 : 0.0,
                                     control.normal_force, bounds ? step.forces->lowest[i] : kNone,
                                     bounds ? step.forces->highest[i] : kNone});
    }
  }
}

Pose PackedSteps::pose(int step) const {
  const double* v = at(step);
  return {v[0], v[1], v[2]};
}

MoveStep PackedSteps::step(int step) const {
  const double* v = at(step);
  MoveStep out{{v[0], v[1], v[2]}, {}, std::nullopt, std::nullopt};
  if (!std::isnan(v[3])) out.z = v[3];
  const double* finger = v + kHeader;
  for (std::size_t i = 0; i < fingers_; ++i, finger += kPerFinger) {
    out.controls.push_back(
        {finger[0] != 0.0 ? ControlMode::kForce : ControlMode::kPosition, finger[1]});
  }
  if (v[4] == 0.0) return out;
  ForceRange forces;
  forces.equilibrium = v[5] != 0.0;
  forces.margin = v[6];
  if (v[7] != 0.0) {
    finger = v + kHeader;
    for (std::size_t i = 0; i < fingers_; ++i, finger += kPerFinger) {
      forces.lowest.push_back(finger[2]);
      forces.highest.push_back(finger[3]);
    }
  }
  out.forces = std::move(forces);
  return out;
}

}  // namespace graspless::planner
