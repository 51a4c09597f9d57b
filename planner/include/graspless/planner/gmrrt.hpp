#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>

#include "graspless/model/plan.hpp"
#include "graspless/model/scene.hpp"

namespace graspless {

// What a long run reports now and then (about four times a second).
struct PlannerProgress {
  std::int64_t iterations = 0;
  std::int64_t tree_nodes = 0;
  double elapsed_s = 0.0;
  double best_distance = 0.0;  // d from the goal to the nearest node
};

struct PlannerOptions {
  // Each overrides the scene's planner value when set.
  std::optional<std::uint64_t> seed;
  std::optional<double> time_limit_s;
  std::optional<std::int64_t> max_iterations;
  std::optional<std::string> profile;
  std::function<void(const PlannerProgress&)> on_progress;
  // Set from elsewhere (e.g. a signal handler) to stop early; the plan then says "interrupted".
  const std::atomic<bool>* cancel = nullptr;
};

// Profiles the planner knows; the scene parser accepts the same names.
bool planner_profile_known(std::string_view profile);

// GMRRT (paper section 4, with the readings of docs/mechanics.md). Not finding a plan is an
// expected outcome: the returned plan then has reached == false and a reason ("time_limit",
// "max_iterations" or "interrupted"). The returned plan's scene holds the effective parameters.
Plan plan_manipulation(const Scene& scene, const PlannerOptions& options = {});

}  // namespace graspless
