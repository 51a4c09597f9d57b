#pragma once

#include <optional>
#include <vector>

// How a finger is controlled, and the vocabulary of the step check's results that plans and
// traces carry (the solver itself is graspless::mechanics).
namespace graspless {

enum class ControlMode { kPosition, kForce };

const char* to_string(ControlMode mode);

// A finger's control: mode and, for a force-controlled finger, its commanded normal force.
struct FingerControl {
  ControlMode mode = ControlMode::kPosition;
  double normal_force = 0.0;  // meaningful only for kForce

  friend bool operator==(const FingerControl&, const FingerControl&) = default;
};

inline constexpr double kInfeasibleZ = -1.0;
inline constexpr double kZCap = 1000.0;

// Per finger, the normal force over every undisturbed equilibrium of a step at fixed controls
// (for a force finger, its command), and how far inside (0, Nmax) the position fingers stay.
struct ForceRange {
  bool equilibrium = false;  // false: no undisturbed equilibrium at these controls
  double margin = kInfeasibleZ;
  std::vector<double> lowest;
  std::vector<double> highest;
  // With the determinate-support rule: over the equilibria and the footprint's edges, the lowest
  // load the footprint carries away from an edge (below zero, some equilibrium tips the object);
  // the margin is at most this.
  std::optional<double> support;
};

}  // namespace graspless
