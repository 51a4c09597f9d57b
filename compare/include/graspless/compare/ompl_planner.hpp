#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "graspless/model/plan.hpp"
#include "graspless/model/scene.hpp"
#include "graspless/planner/bench.hpp"
#include "graspless/planner/gmrrt.hpp"

namespace graspless::compare {

// One of OMPL's planners on the same problem as GMRRT: states are the object pose and a finger
// set (fingers.count of the scene's initial Halton candidates, control modes chosen by the step
// check as in GMRRT), GMRRT's step check is OMPL's motion validator, and the answer is an ordinary
// Plan that check_plan can verify. OMPL stays behind this class.
class OmplPlanner {
 public:
  // The OMPL planners this comparison knows: "RRT", "RRTConnect", "KPIECE1".
  static const std::vector<std::string>& known_names();

  // Throws InputError when `name` is not one of known_names().
  explicit OmplPlanner(std::string_view name);

  const std::string& name() const { return name_; }

  // Uses the options' seed, time limit (wall clock), iteration cap (motion checks) and cancel
  // flag; the profile does not apply. A run is determined by the scene and the seed. Not
  // finding a plan is an expected outcome (reached == false with a reason, as GMRRT's).
  // Statistics as GMRRT's, read for OMPL: samples counts the state and goal samples, iterations
  // the motion checks, tree_nodes the planner's vertices (both trees of RRTConnect).
  Plan plan(const Scene& scene, const planner::PlannerOptions& options = {}) const;

 private:
  std::string name_;
};

// GMRRT's bench (same trial seeds, same checks of the returned plan) with an OMPL planner.
std::vector<planner::TrialResult> run_ompl_bench(const Scene& scene, const OmplPlanner& planner,
                                                 planner::BenchOptions options);

}  // namespace graspless::compare
