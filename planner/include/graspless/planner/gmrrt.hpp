#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>

#include "graspless/model/plan.hpp"
#include "graspless/model/scene.hpp"
#include "graspless/planner/move_checker.hpp"

namespace graspless::planner {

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

// A GMRRT search that can go on after a plan it found failed elsewhere (in a physics replay):
// the failing steps are banned, the tree loses the edges they cover and everything grown from
// them, and the next search grows the tree from what is left (lazy edge validation). The first
// next() returns what plan_manipulation returns.
class PlanSearch {
 public:
  // Throws InputError for an unknown profile.
  explicit PlanSearch(const Scene& scene, const PlannerOptions& options = {});
  ~PlanSearch();
  PlanSearch(PlanSearch&&) noexcept;
  PlanSearch& operator=(PlanSearch&&) noexcept;

  // Searches until a path reaches the goal, or until this call has used the scene's
  // max_iterations or time_limit_s (each call has the full budget). The statistics count the
  // whole search so far.
  Plan next();
  // Bans the steps for the rest of the search (the planner and the path simplifier refuse them).
  void reject(std::span<const StepBan> bans);
  std::int64_t iterations() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace graspless::planner
