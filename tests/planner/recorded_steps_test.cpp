// The fast step check against the GLPK reference on the steps a planner actually takes: the plan's
// moves in order, with one evaluator for all of them as in the search, so each LP starts from the
// bases the previous steps left behind.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <utility>
#include <vector>

#include "graspless/mechanics/stability.hpp"
#include "graspless/model/body.hpp"
#include "graspless/planner/gmrrt.hpp"
#include "reference_stability.hpp"
#include "test_scenes.hpp"

namespace graspless {
namespace {

struct MoveStepCase {
  Pose from;
  Eigen::Vector3d step;
  std::vector<FingerLocation> fingers;
  std::vector<FingerControl> controls;
  double z = 0.0;
  std::vector<FingerControl> previous;  // the controls in force before: none after a regrasp
};

std::vector<MoveStepCase> move_steps(const Plan& plan) {
  std::vector<MoveStepCase> steps;
  for (std::size_t i = 1; i < plan.path.size(); ++i) {
    const Waypoint& to = plan.path[i];
    if (to.action != WaypointAction::kMove || !to.z) continue;
    const Waypoint& from = plan.path[i - 1];
    MoveStepCase c{from.pose, pose_difference(from.pose, to.pose), {}, {}, *to.z, {}};
    for (const PlannedFinger& finger : to.fingers) {
      c.fingers.push_back(finger.location);
      c.controls.push_back(finger.control);
    }
    if (from.action == WaypointAction::kMove) {
      for (const PlannedFinger& finger : from.fingers) c.previous.push_back(finger.control);
    }
    steps.push_back(std::move(c));
  }
  return steps;
}

double relative(double a, double b) { return std::abs(a - b) / std::max(1.0, std::abs(b)); }

Scene short_problem(const char* profile) {
  Scene scene = testing::short_problem();
  scene.planner.profile = profile;
  return scene;
}

// Per seed, the move steps of the scene's plan with that seed (each plan must reach the goal).
std::vector<std::pair<std::uint64_t, std::vector<MoveStepCase>>> recorded(
    const Scene& scene, std::initializer_list<std::uint64_t> seeds) {
  std::vector<std::pair<std::uint64_t, std::vector<MoveStepCase>>> plans;
  for (const std::uint64_t seed : seeds) {
    planner::PlannerOptions options;
    options.seed = seed;
    const Plan plan = planner::plan_manipulation(scene, options);
    EXPECT_TRUE(plan.reached) << "seed " << seed;
    plans.emplace_back(seed, move_steps(plan));
  }
  return plans;
}

class RecordedSteps : public ::testing::TestWithParam<const char*> {};

TEST_P(RecordedSteps, FastStepCheckMatchesGlpkAlongThePlan) {
  const Scene scene = short_problem(GetParam());
  int steps_checked = 0;
  const Body body(scene.object);
  for (const auto& [seed, steps] : recorded(scene, {1u, 2u, 3u})) {
    mechanics::StabilityEvaluator fast(scene, body);
    mechanics::ReferenceStabilityEvaluator reference(scene, body);
    for (const MoveStepCase& c : steps) {
      // The whole step check again, from other bases than the search's: the plan's controls.
      const mechanics::StabilityResult again =
          fast.evaluate_step(c.from, c.step, c.fingers, scene.planner.step_z_min(), c.previous);
      EXPECT_EQ(again.outcome, StepOutcome::kAccepted) << "seed " << seed;
      ASSERT_EQ(again.controls.size(), c.controls.size());
      for (std::size_t f = 0; f < c.controls.size(); ++f) {
        EXPECT_EQ(again.controls[f].mode, c.controls[f].mode) << "seed " << seed;
        EXPECT_LT(relative(again.controls[f].normal_force, c.controls[f].normal_force), 1e-6)
            << "seed " << seed;
      }
      const double z_fast = fast.evaluate_fixed(c.from, c.step, c.fingers, c.controls);
      const double z_glpk = reference.evaluate_fixed(c.from, c.step, c.fingers, c.controls);
      EXPECT_LT(relative(z_fast, z_glpk), 1e-6)
          << "seed " << seed << ": " << z_fast << " vs " << z_glpk;
      EXPECT_LT(relative(z_fast, c.z), 1e-6) << "seed " << seed << ": the plan says " << c.z;
      const ForceRange range_fast = fast.force_range(c.from, c.step, c.fingers, c.controls);
      const ForceRange range_glpk = reference.force_range(c.from, c.step, c.fingers, c.controls);
      ASSERT_EQ(range_fast.equilibrium, range_glpk.equilibrium) << "seed " << seed;
      EXPECT_LT(relative(range_fast.margin, range_glpk.margin), 1e-6) << "seed " << seed;
      ++steps_checked;
    }
  }
  EXPECT_GT(steps_checked, 30);
}

// The search's step check (StepZ::kAtLeastZMin) decides as the exact one, also with z_min just
// above and just below each step's exact z, and a z it leaves as a lower bound is one the exact
// check finds at least z_min.
TEST_P(RecordedSteps, CheckingOnlyThatZReachesZMinDecidesAsTheExactCheck) {
  const Scene scene = short_problem(GetParam());
  int bounded = 0;
  int checks = 0;
  const Body body(scene.object);
  for (const auto& [seed, steps] : recorded(scene, {1u, 2u})) {
    mechanics::StabilityEvaluator exact(scene, body);
    mechanics::StabilityEvaluator at_least(scene, body);
    for (const MoveStepCase& c : steps) {
      for (const double z_min :
           {scene.planner.step_z_min(), c.z * (1.0 - 1e-6), c.z * (1.0 + 1e-6)}) {
        const auto e = exact.evaluate_step(c.from, c.step, c.fingers, z_min, c.previous);
        const auto a = at_least.evaluate_step(c.from, c.step, c.fingers, z_min, c.previous,
                                              mechanics::StepZ::kAtLeastZMin);
        ++checks;
        EXPECT_FALSE(e.z_is_lower_bound);
        ASSERT_EQ(a.outcome, e.outcome) << "seed " << seed << " z_min " << z_min;
        ASSERT_EQ(a.controls.size(), e.controls.size());
        for (std::size_t f = 0; f < e.controls.size(); ++f) {
          EXPECT_EQ(a.controls[f].mode, e.controls[f].mode);
          EXPECT_LT(relative(a.controls[f].normal_force, e.controls[f].normal_force), 1e-9);
        }
        ASSERT_EQ(a.forces.has_value(), e.forces.has_value());
        if (e.forces) {
          EXPECT_LT(relative(a.forces->margin, e.forces->margin), 1e-9);
          ASSERT_EQ(a.forces->lowest.size(), e.forces->lowest.size());
          for (std::size_t f = 0; f < e.forces->lowest.size(); ++f) {
            EXPECT_LT(relative(a.forces->lowest[f], e.forces->lowest[f]), 1e-9);
            EXPECT_LT(relative(a.forces->highest[f], e.forces->highest[f]), 1e-9);
          }
        }
        if (!a.z_is_lower_bound) {
          EXPECT_LT(relative(a.z, e.z), 1e-9) << "seed " << seed;
          continue;
        }
        ++bounded;
        EXPECT_EQ(a.outcome, StepOutcome::kAccepted);
        EXPECT_EQ(a.z, z_min);
        EXPECT_GE(e.z, z_min) << "seed " << seed;
        EXPECT_LT(relative(at_least.evaluate_fixed(c.from, c.step, c.fingers, a.controls), e.z),
                  1e-9);
      }
    }
  }
  // Most steps keep the previous controls, so most are answered with the bound alone.
  EXPECT_GT(bounded, checks / 4);
}

INSTANTIATE_TEST_SUITE_P(Profiles, RecordedSteps, ::testing::Values("fast", "paper"));

}  // namespace
}  // namespace graspless
