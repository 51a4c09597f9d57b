#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "graspless/model/body.hpp"
#include "graspless/model/mechanics.hpp"
#include "graspless/model/scene.hpp"

namespace graspless {
namespace {

constexpr auto P = ControlMode::kPosition;
constexpr auto F = ControlMode::kForce;

struct ReferenceRow {
  std::vector<FingerLocation> fingers;
  std::vector<ControlMode> modes;
  Eigen::Vector3d step;
  double z;  // kInfeasibleZ for infeasible
  double command;  // expected N_cmd of the force finger, or NaN
};

class ReferenceTable : public ::testing::TestWithParam<ReferenceRow> {
 protected:
  Scene scene_;  // defaults: the paper's box 5x5x10, m 1, g 9.8, mu 0.5/0.7, 8 edges, 50 N
  Body body_{scene_.object};
  StabilityEvaluator evaluator_{scene_, body_};
};

TEST_P(ReferenceTable, ZMatchesSpec) {
  const ReferenceRow& row = GetParam();
  const StabilityResult result =
      evaluator_.evaluate_modes(Pose{0, 0, 0}, row.step, row.fingers, row.modes);
  if (row.z < 0) {
    EXPECT_FALSE(result.feasible());
    EXPECT_EQ(result.z, kInfeasibleZ);
    return;
  }
  ASSERT_TRUE(result.feasible());
  EXPECT_NEAR(result.z, row.z, std::max(1e-3 * row.z, 1e-6));
  // The commands are one optimum: z recomputed with them fixed must be the same.
  const double fixed = evaluator_.evaluate_fixed(Pose{0, 0, 0}, row.step, row.fingers,
                                                 result.controls);
  EXPECT_NEAR(fixed, result.z, 1e-6 * std::max(1.0, row.z));
}

const double kNone = std::nan("");

INSTANTIATE_TEST_SUITE_P(
    Spec, ReferenceTable,
    ::testing::Values(
        ReferenceRow{{{1, 0, -3}}, {P}, {1, 0, 0}, 0.0, kNone},
        ReferenceRow{{{1, -1.5, -3}, {1, 1.5, -3}}, {P, P}, {1, 0, 0}, 0.751, kNone},
        ReferenceRow{{{1, -1.5, 3}, {1, 1.5, 3}}, {P, P}, {1, 0, 0}, kInfeasibleZ, kNone},
        ReferenceRow{{{0, 0, -2}, {1, 0, -2}}, {F, P}, {0, 1, 0}, 12.426, 37.57},
        ReferenceRow{{{4, 0, 0}, {1, 0, -3}}, {F, P}, {1, 0, 0}, 19.615, 50},
        ReferenceRow{{{4, 0, 0}, {1, 0, -3}}, {F, P}, {0, 1, 0}, kInfeasibleZ, kNone},
        ReferenceRow{{{1, -1.5, -3}, {3, 1.5, -3}}, {P, P}, {1, 0.5, 0.02}, 1.387, kNone}));

}  // namespace
}  // namespace graspless
