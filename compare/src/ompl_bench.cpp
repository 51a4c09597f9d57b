#include "graspless/compare/ompl_planner.hpp"

namespace graspless {

std::vector<TrialResult> run_ompl_bench(const Scene& scene, const OmplPlanner& planner,
                                        BenchOptions options) {
  options.planner = [&planner](const Scene& trial_scene, const PlannerOptions& trial) {
    return planner.plan(trial_scene, trial);
  };
  return run_bench(scene, options);
}

}  // namespace graspless
