#include "graspless/model/step_outcome.hpp"

#include <numeric>

namespace graspless {
namespace {

constexpr std::array<std::string_view, kStepOutcomeCount> kNames = {
    "accepted",          "object_collision", "finger_collision",
    "no_equilibrium",    "below_z_min",      "pinch_ceiling",
    "vertical_friction", "pressing_drag",    "indeterminate_forces",
    "failed_replay"};

}  // namespace

std::string_view to_string(StepOutcome outcome) {
  return kNames[static_cast<std::size_t>(outcome)];
}

std::optional<StepOutcome> step_outcome_from_string(std::string_view name) {
  for (std::size_t i = 0; i < kNames.size(); ++i) {
    if (kNames[i] == name) return static_cast<StepOutcome>(i);
  }
  return std::nullopt;
}

std::int64_t StepOutcomeCounts::total() const {
  return std::accumulate(counts.begin(), counts.end(), std::int64_t{0});
}

StepOutcomeCounts& StepOutcomeCounts::operator+=(const StepOutcomeCounts& other) {
  for (std::size_t i = 0; i < counts.size(); ++i) counts[i] += other.counts[i];
  return *this;
}

}  // namespace graspless
