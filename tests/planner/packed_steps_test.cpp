// The search tree's packed steps give back exactly the steps they were made from.
#include "packed_steps.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace graspless::planner {
namespace {

void expect_same(const MoveStep& a, const MoveStep& b) {
  EXPECT_EQ(a.pose.x, b.pose.x);
  EXPECT_EQ(a.pose.y, b.pose.y);
  EXPECT_EQ(a.pose.theta, b.pose.theta);
  EXPECT_EQ(a.z, b.z);
  ASSERT_EQ(a.controls.size(), b.controls.size());
  for (std::size_t i = 0; i < a.controls.size(); ++i) {
    EXPECT_EQ(a.controls[i].mode, b.controls[i].mode);
    EXPECT_EQ(a.controls[i].normal_force, b.controls[i].normal_force);
  }
  ASSERT_EQ(a.forces.has_value(), b.forces.has_value());
  if (!a.forces) return;
  EXPECT_EQ(a.forces->equilibrium, b.forces->equilibrium);
  EXPECT_EQ(a.forces->margin, b.forces->margin);
  EXPECT_EQ(a.forces->lowest, b.forces->lowest);
  EXPECT_EQ(a.forces->highest, b.forces->highest);
}

TEST(PackedSteps, GiveBackEveryStepExactly) {
  const ForceRange ranges{true, 0.1 + 0.2, {1.0 / 3.0, 17.25}, {2.0 / 3.0, 17.25}, std::nullopt};
  const ForceRange no_equilibrium{false, -1.0, {}, {}, std::nullopt};
  const std::vector<MoveStep> steps{
      {{10.1, -3.3, 0.7},
       {{ControlMode::kForce, 17.25}, {ControlMode::kPosition, 0.0}},
       1.0 / 7.0,
       ranges},
      {{10.2, -3.4, -0.0},
       {{ControlMode::kPosition, 0.0}, {ControlMode::kForce, 49.5}},
       2.5,
       std::nullopt},
      {{1e-300, 1e300, 3.14},
       {{ControlMode::kPosition, 0.0}, {ControlMode::kPosition, 0.0}},
       0.5,
       no_equilibrium},
      // A step whose check only showed z >= z_min.
      {{4.0, 5.0, 6.0},
       {{ControlMode::kForce, 3.5}, {ControlMode::kPosition, 0.0}},
       std::nullopt,
       ranges},
  };
  const PackedSteps packed(steps, 2);
  ASSERT_EQ(packed.size(), 4);
  EXPECT_FALSE(packed.step(3).z.has_value());
  for (int i = 0; i < packed.size(); ++i) {
    expect_same(packed.step(i), steps[static_cast<std::size_t>(i)]);
    EXPECT_EQ(packed.pose(i).x, steps[static_cast<std::size_t>(i)].pose.x);
  }
  EXPECT_TRUE(std::signbit(packed.step(1).pose.theta));
}

TEST(PackedSteps, NoStepsIsEmpty) {
  const PackedSteps none;
  EXPECT_TRUE(none.empty());
  EXPECT_EQ(none.size(), 0);
  EXPECT_EQ(PackedSteps({}, 3).size(), 0);
}

}  // namespace
}  // namespace graspless::planner
