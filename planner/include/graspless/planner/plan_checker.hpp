#pragma once

#include <string>

#include "graspless/model/plan.hpp"

namespace graspless::planner {

struct PlanCheck {
  bool valid = true;
  int waypoint = -1;   // index of the first failing waypoint, -1 when the plan is valid
  std::string reason;  // why it fails
};

// Re-verifies a plan from the file alone (docs/mechanics.md): start and goal, single steps no
// longer than Delta, regrasps that keep the pose, collision-free configurations inside the field,
// every move's z recomputed at the plan's modes and commands and at least z_min, the mode rules and
// the force limits.
PlanCheck check_plan(const Plan& plan);

}  // namespace graspless::planner
