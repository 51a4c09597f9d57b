#include "graspless/compare/ompl_planner.hpp"

namespace graspless::compare {

std::vector<planner::TrialResult> run_ompl_bench(const Scene& scene, const OmplPlanner& planner,
                                                 planner::BenchOptions options) {
  options.planner = [&planner](const Scene& trial_scene, const planner::PlannerOptions& trial) {
    return planner.plan(trial_scene, trial);
  };
  return planner::run_bench(scene, options);
}

}  // namespace graspless::compare
