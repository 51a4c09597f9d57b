#include <optional>

#include "graspless/mechanics/stability.hpp"

namespace graspless::mechanics {

std::optional<StabilityResult> evaluate_given_modes(
    StabilityEvaluator& evaluator, const Pose& pose, const Eigen::Vector3d& step,
    std::span<const FingerLocation> fingers, std::span<const std::optional<ControlMode>> modes) {
  bool all_given = true;
  for (const auto& mode : modes) all_given = all_given && mode.has_value();
  if (all_given) {
    std::vector<ControlMode> given;
    for (const auto& mode : modes) given.push_back(*mode);
    return evaluator.evaluate_modes(pose, step, fingers, given);
  }
  std::optional<StabilityResult> best;
  for (const auto& assignment : evaluator.admissible_modes(fingers)) {
    bool agrees = true;
    for (std::size_t i = 0; i < modes.size(); ++i) {
      agrees = agrees && (!modes[i] || *modes[i] == assignment[i]);
    }
    if (!agrees) continue;
    StabilityResult result = evaluator.evaluate_modes(pose, step, fingers, assignment);
    if (!best || result.z > best->z) best = std::move(result);
  }
  return best;
}

}  // namespace graspless::mechanics
