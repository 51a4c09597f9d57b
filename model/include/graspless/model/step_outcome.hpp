#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

namespace graspless {

// How one step check of the planner ended: accepted, or the first rule that turned it down.
enum class StepOutcome {
  kAccepted,
  kObjectCollision,   // the object would leave the field or hit an obstacle
  kFingerCollision,   // a finger sphere would hit the floor, an obstacle or another finger
  kNoEquilibrium,     // no equilibrium even without disturbance
  kBelowZMin,         // an equilibrium, but z < z_min
  kPinchCeiling,      // z_min is reached only with pinch commands above their ceilings
  kVerticalFriction,  // the balance needs vertical fingertip friction
  kPressingDrag,      // the balance needs the friction of a finger pressing from above
  kIndeterminate,     // a position finger's force is left free to reach zero or its limit
  kFailedReplay,      // the physics replay of an earlier plan failed on this step (--physics-check)
};
inline constexpr int kStepOutcomeCount = 10;

// The names used in plan files and bench output ("accepted", "object_collision", ...).
std::string_view to_string(StepOutcome outcome);
std::optional<StepOutcome> step_outcome_from_string(std::string_view name);

// Step checks counted by outcome.
struct StepOutcomeCounts {
  std::array<std::int64_t, kStepOutcomeCount> counts{};

  std::int64_t& operator[](StepOutcome o) { return counts[static_cast<std::size_t>(o)]; }
  std::int64_t operator[](StepOutcome o) const { return counts[static_cast<std::size_t>(o)]; }
  std::int64_t total() const;
  StepOutcomeCounts& operator+=(const StepOutcomeCounts& other);
  friend bool operator==(const StepOutcomeCounts&, const StepOutcomeCounts&) = default;
};

}  // namespace graspless
