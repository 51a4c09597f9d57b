#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "graspless/model/plan.hpp"
#include "graspless/model/scene.hpp"

namespace graspless::testing {

// A short problem the paper profile solves quickly: the paper's box in a small field (so the
// random states fall near the goal), a few units and a small turn. Budgets are iterations, not
// seconds, so results do not depend on the machine's load.
inline Scene short_problem() {
  Scene scene;
  scene.field = {30, 30};
  scene.start = {10, 10, 0};
  scene.goal = {18, 14, 0.5};
  scene.planner.time_limit_s = 600;
  scene.planner.max_iterations = 20000;
  scene.planner.profile = "paper";
  return scene;
}

// A plan file without the fields that measure the machine rather than the plan.
inline std::string without_cpu_time(const Plan& plan) {
  nlohmann::json document = plan_to_json(plan);
  document["stats"].erase("cpu_time_s");
  document["stats"].erase("simplify_cpu_s");
  document["stats"].erase("step_check_s");
  return document.dump(1);
}

}  // namespace graspless::testing
