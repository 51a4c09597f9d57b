#include "graspless/mechanics/stability.hpp"

#include <glpk.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "command_search.hpp"
#include "contact_model.hpp"
#include "corner_solver.hpp"
#include "dense_simplex.hpp"
#include "force_spread.hpp"
#include "graspless/model/body.hpp"
#include "graspless/model/scene.hpp"
#include "reference_stability.hpp"

namespace graspless::mechanics {
namespace {

constexpr auto P = ControlMode::kPosition;
constexpr auto F = ControlMode::kForce;

struct ReferenceRow {
  std::vector<FingerLocation> fingers;
  std::vector<ControlMode> modes;
  Eigen::Vector3d step;
  double z;        // kInfeasibleZ for infeasible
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
  const double fixed =
      evaluator_.evaluate_fixed(Pose{0, 0, 0}, row.step, row.fingers, result.controls);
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
}  // namespace graspless::mechanics

namespace graspless::mechanics {
namespace {

// Analytic checks derived by hand (not from the reference table).
class Analytic : public ::testing::Test {
 protected:
  Scene scene_;
  Body body_{scene_.object};
  StabilityEvaluator evaluator_{scene_, body_};

  double z_with_force(const std::vector<FingerLocation>& fingers, double force,
                      const Eigen::Vector3d& step, const Body& body, const Scene& scene) {
    StabilityEvaluator evaluator(scene, body);
    std::vector<FingerControl> controls(fingers.size(), {ControlMode::kForce, force});
    return evaluator.evaluate_fixed(Pose{}, step, fingers, controls);
  }
};

TEST_F(Analytic, CentralPushWithAFrictionlessFingerNeedsExactlyMuMg) {
  // One force-controlled pusher on -x at mid-width: with (almost) no finger friction the x
  // balance alone fixes N = mu m g = 4.9.
  Scene slippery;
  slippery.friction.object_finger = 1e-4;
  const std::vector<FingerLocation> pusher{{1, 0, -3}};
  const Eigen::Vector3d push(1, 0, 0);
  EXPECT_GE(z_with_force(pusher, 4.9, push, body_, slippery), 0.0);
  EXPECT_EQ(z_with_force(pusher, 4.89, push, body_, slippery), kInfeasibleZ);
  EXPECT_EQ(z_with_force(pusher, 4.91, push, body_, slippery), kInfeasibleZ);
}

TEST_F(Analytic, FingerFrictionWidensThePushForceRange) {
  // Vertical friction at the finger (|f_z| <= mu_f N) changes the floor load m g - f_z, so
  // N = mu (m g - f_z) ranges over [mu m g / (1 + mu mu_f), mu m g / (1 - mu mu_f)].
  const double lo = 4.9 / (1 + 0.5 * 0.7);
  const double hi = 4.9 / (1 - 0.5 * 0.7);
  const std::vector<FingerLocation> pusher{{1, 0, -3}};
  const Eigen::Vector3d push(1, 0, 0);
  EXPECT_EQ(z_with_force(pusher, lo - 0.01, push, body_, scene_), kInfeasibleZ);
  EXPECT_GE(z_with_force(pusher, lo + 0.01, push, body_, scene_), 0.0);
  EXPECT_GE(z_with_force(pusher, hi - 0.01, push, body_, scene_), 0.0);
  EXPECT_EQ(z_with_force(pusher, hi + 0.01, push, body_, scene_), kInfeasibleZ);
}

TEST_F(Analytic, PushingAboveHalfWidthOverMuTipsTheBox) {
  // Frictionless pushers: tipping about the front edge when F h > m g sx / 2 with F = mu m g,
  // h = 2.5 / 0.5 = 5, i.e. v = 0 on the 10-high face.
  Scene slippery;
  slippery.friction.object_finger = 1e-4;
  StabilityEvaluator evaluator(slippery, body_);
  const auto z_at = [&](double v) {
    const std::vector<FingerLocation> pushers{{1, -1.5, v}, {1, 1.5, v}};
    const std::vector<ControlMode> modes{ControlMode::kPosition, ControlMode::kPosition};
    return evaluator.evaluate_modes(Pose{}, {1, 0, 0}, pushers, modes).z;
  };
  EXPECT_GE(z_at(-0.05), 0.0);
  EXPECT_EQ(z_at(0.05), kInfeasibleZ);
}

TEST_F(Analytic, SmallestTopForceThatDragsALowBox) {
  // A low wide box dragged by one top finger: mu_f N >= mu (m g + N), N >= mu m g / (mu_f - mu)
  // = 0.5 * 9.8 / 0.2 = 24.5.
  Scene low;
  low.object.size = {10, 10, 1};
  const Body body(low.object);
  const std::vector<FingerLocation> top{{4, 0, 0}};
  EXPECT_EQ(z_with_force(top, 24.4, {1, 0, 0}, body, low), kInfeasibleZ);
  EXPECT_GE(z_with_force(top, 24.6, {1, 0, 0}, body, low), 0.0);
}

TEST_F(Analytic, ModeRules) {
  const std::vector<FingerLocation> pinch{{0, 0, -2}, {1, 0, -2}};
  EXPECT_EQ(evaluator_.admissible_modes(pinch).size(), 3u);  // FP, PF, FF
  const std::vector<FingerLocation> pushers{{1, -1.5, -3}, {1, 1.5, -3}};
  const auto pusher_modes = evaluator_.admissible_modes(pushers);
  ASSERT_EQ(pusher_modes.size(), 1u);
  EXPECT_EQ(pusher_modes[0], (std::vector<ControlMode>{P, P}));
  const std::vector<FingerLocation> top_and_back{{4, 0, 0}, {1, 0, -3}};
  const auto top_modes = evaluator_.admissible_modes(top_and_back);
  ASSERT_EQ(top_modes.size(), 1u);
  EXPECT_EQ(top_modes[0], (std::vector<ControlMode>{F, P}));
  EXPECT_FALSE(evaluator_.modes_admissible(pinch, std::vector<ControlMode>{P, P}));
  EXPECT_FALSE(evaluator_.modes_admissible(pushers, std::vector<ControlMode>{F, P}));
}

TEST_F(Analytic, AutoModesKeepTheLargestZ) {
  const std::vector<FingerLocation> pinch{{0, 0, -2}, {1, 0, -2}};
  const StabilityResult best = evaluator_.evaluate_auto(Pose{}, {0, 1, 0}, pinch);
  for (const auto& modes : evaluator_.admissible_modes(pinch)) {
    EXPECT_GE(best.z + 1e-9, evaluator_.evaluate_modes(Pose{}, {0, 1, 0}, pinch, modes).z);
  }
}

TEST_F(Analytic, StepKeepsPreviousCommandsWhenTheyStillWork) {
  const std::vector<FingerLocation> pinch{{0, 0, -2}, {1, 0, -2}};
  const std::vector<FingerControl> previous{{F, 30.0}, {P, 0.0}};
  const StabilityResult kept = evaluator_.evaluate_step(Pose{}, {0, 1, 0}, pinch, 0.5, previous);
  EXPECT_EQ(kept.controls, previous);
  EXPECT_GE(kept.z, 0.5);
  // Commands too weak to drag (a pinch at 1 N cannot carry the friction): the closest commands
  // reaching z_min are chosen instead, and they reach z_min.
  const std::vector<FingerControl> weak{{F, 1.0}, {P, 0.0}};
  const StabilityResult moved = evaluator_.evaluate_step(Pose{}, {0, 1, 0}, pinch, 0.5, weak);
  ASSERT_GE(moved.z, 0.5 - 1e-9);
  EXPECT_EQ(moved.controls[0].mode, F);
  EXPECT_GT(moved.controls[0].normal_force, 1.0);
  // z(N) rises through z_min = 0.5 between N = 2 (infeasible) and N = 5 (z = 0.63).
  EXPECT_GT(moved.controls[0].normal_force, 2.0);
  EXPECT_LT(moved.controls[0].normal_force, 5.0);
}

// When the previous commands fall short, the previous modes stay if some commands under them
// reach z_min, whichever assignment has the largest z; the GLPK reference agrees.
TEST_F(Analytic, StepKeepsPreviousModesWhileTheirCommandsCanReachZMin) {
  const std::vector<FingerLocation> pinch{{0, 0, -2}, {1, 0, -2}};
  const Eigen::Vector3d step{0, 1, 0};
  const std::vector<ControlMode> best_modes = [&] {
    std::vector<ControlMode> modes;
    for (const auto& c : evaluator_.evaluate_auto(Pose{}, step, pinch).controls) {
      modes.push_back(c.mode);
    }
    return modes;
  }();
  ReferenceStabilityEvaluator reference(scene_, body_);
  int kept_against_the_best = 0;
  for (const std::vector<FingerControl>& weak : {std::vector<FingerControl>{{F, 1.0}, {P, 0.0}},
                                                 std::vector<FingerControl>{{P, 0.0}, {F, 1.0}}}) {
    ASSERT_LT(evaluator_.evaluate_fixed(Pose{}, step, pinch, weak), 0.5);
    for (const StabilityResult& moved : {evaluator_.evaluate_step(Pose{}, step, pinch, 0.5, weak),
                                         reference.evaluate_step(Pose{}, step, pinch, 0.5, weak)}) {
      ASSERT_GE(moved.z, 0.5 - 1e-9);
      ASSERT_EQ(moved.controls.size(), 2u);
      for (int i = 0; i < 2; ++i) EXPECT_EQ(moved.controls[i].mode, weak[i].mode);
      const bool against_the_best = moved.controls[0].mode != best_modes[0];
      kept_against_the_best += against_the_best ? 1 : 0;
    }
  }
  // One of the two assignments is not the best one, so the rule was what kept it.
  EXPECT_EQ(kept_against_the_best, 2);
}

// A low pinch pushed along its axis: z is largest at N = Nmax (z as defined, with vertical
// finger friction pressing the box down), but the planner keeps the command where the leading
// position finger stays within Nmax on the floor friction and z_min alone.
TEST_F(Analytic, PlannerKeepsPinchCommandsBelowTheCeiling) {
  const std::vector<FingerLocation> pinch{{0, 0, -3}, {1, 0, -3}};
  const Eigen::Vector3d push{1, 0, 0};
  const auto force_command = [](const StabilityResult& result) {
    for (const auto& control : result.controls) {
      if (control.mode == F) return control.normal_force;
    }
    return -1.0;
  };
  // z as defined is as large with the trailing finger force-controlled at Nmax as anywhere (12.41;
  // the optimum is not unique here).
  const StabilityResult spec = evaluator_.evaluate_auto(Pose{}, push, pinch);
  const std::vector<FingerControl> strong{{P, 0.0}, {F, scene_.fingers.max_normal_force}};
  EXPECT_NEAR(evaluator_.evaluate_fixed(Pose{}, push, pinch, strong), spec.z, 1e-6);

  const double ceiling = scene_.fingers.max_normal_force -
                         scene_.friction.object_floor * scene_.object.mass * scene_.gravity -
                         scene_.planner.z_min;
  const StabilityResult planned = evaluator_.evaluate_step(Pose{}, push, pinch, 0.5);
  ASSERT_GE(planned.z, 0.5);
  EXPECT_GE(force_command(planned), 0.0);
  EXPECT_LE(force_command(planned), ceiling + 1e-9);
  EXPECT_NEAR(planned.z, evaluator_.evaluate_fixed(Pose{}, push, pinch, planned.controls), 1e-6);

  // Commands above the ceiling from an earlier step are not kept.
  const StabilityResult moved = evaluator_.evaluate_step(Pose{}, push, pinch, 0.5, strong);
  EXPECT_LE(force_command(moved), ceiling + 1e-9);
}

// The command ceilings depend on the fingers alone, and the evaluator keeps those of the fingers
// it was asked about last: after other fingers, a step check gives what a fresh evaluator gives.
TEST_F(Analytic, StepChecksDoNotDependOnTheFingersCheckedBefore) {
  const std::vector<std::vector<FingerLocation>> finger_sets{
      {{0, 0, -3}, {1, 0, -3}},  // a level pinch: ceilings near Nmax less the floor friction
      {{0, 0, -3}, {1, 0, -2}},  // one a unit higher: ceilings at the couple's, m g r, lower
      {{4, 0, 0}, {1, 0, -3}},   // top and back: no ceiling below Nmax
  };
  const std::vector<FingerControl> strong{{P, 0.0}, {F, 40.0}};
  for (const Eigen::Vector3d& step : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0)}) {
    for (const auto& first : finger_sets) {
      for (const auto& then : finger_sets) {
        evaluator_.evaluate_step(Pose{}, step, first, 0.5);
        const StabilityResult shared = evaluator_.evaluate_step(Pose{}, step, then, 0.5, strong);
        std::optional<ForceRange> range;
        const StepOutcome shared_rules =
            evaluator_.check_rules(Pose{}, step, then, strong, 0.5, range);
        StabilityEvaluator fresh(scene_, body_);
        const StabilityResult alone = fresh.evaluate_step(Pose{}, step, then, 0.5, strong);
        // The same up to rounding: a warm start takes other pivots.
        EXPECT_EQ(shared.outcome, alone.outcome);
        EXPECT_NEAR(shared.z, alone.z, 1e-9);
        ASSERT_EQ(shared.controls.size(), alone.controls.size());
        for (std::size_t i = 0; i < alone.controls.size(); ++i) {
          EXPECT_EQ(shared.controls[i].mode, alone.controls[i].mode);
          EXPECT_NEAR(shared.controls[i].normal_force, alone.controls[i].normal_force, 1e-9);
        }
        StabilityEvaluator fresh_rules(scene_, body_);
        EXPECT_EQ(shared_rules, fresh_rules.check_rules(Pose{}, step, then, strong, 0.5, range));
      }
    }
  }
}

// Contacts at different heights make the pinch a couple N dh; the planner keeps it within what
// the weight holds on the footprint (m g times the inradius 2.5).
TEST_F(Analytic, PinchCeilingsFollowFloorFrictionAndTheCouple) {
  const ContactModel model(scene_, body_);
  const double weight = scene_.object.mass * scene_.gravity;
  const double level = scene_.fingers.max_normal_force -
                       (scene_.friction.object_floor * weight + scene_.planner.step_z_min());
  const std::vector<FingerLocation> even{{0, 0, -3}, {1, 0, -3}};
  EXPECT_EQ(model.planning_command_ceilings(even), (std::vector<double>{level, level}));
  const std::vector<FingerLocation> uneven{{0, 0, -3}, {1, 0, 1}};
  const double couple = weight * 2.5 / 4.0;
  const auto ceilings = model.planning_command_ceilings(uneven);
  EXPECT_NEAR(ceilings[0], couple, 1e-12);
  EXPECT_NEAR(ceilings[1], couple, 1e-12);
  const std::vector<FingerLocation> top_and_back{{4, 0, 0}, {1, 0, -3}};
  EXPECT_EQ(model.planning_command_ceilings(top_and_back),
            (std::vector<double>(2, scene_.fingers.max_normal_force)));
}

// Two fingers on one face against one on the opposite face: that one carries both commands, so
// each of the two gets half the level; it is opposed by one finger each way, so it keeps it.
TEST_F(Analytic, TwoFingersAgainstOneShareItsCeiling) {
  const ContactModel model(scene_, body_);
  const double weight = scene_.object.mass * scene_.gravity;
  const double level = scene_.fingers.max_normal_force -
                       (scene_.friction.object_floor * weight + scene_.planner.step_z_min());
  const std::vector<FingerLocation> two_against_one{{1, -1.5, -3}, {0, 0, -3}, {1, 1.5, -3}};
  const auto ceilings = model.planning_command_ceilings(two_against_one);
  EXPECT_NEAR(ceilings[0], level / 2, 1e-12);
  EXPECT_NEAR(ceilings[1], level, 1e-12);
  EXPECT_NEAR(ceilings[2], level / 2, 1e-12);
}

// A pinch across two faces that lean back (a truncated pyramid, 6 x 6 base, 4 x 4 top, 5 high):
// each finger's force also presses the object onto the floor, so the floor friction the holding
// finger must overcome grows with the command, and the ceiling is lower than on vertical faces.
// The holding finger supplies N_j h for a command c: c h + mu (m g + c s + N_j s) + z_min, with
// h = 5 / sqrt(26) and s = 1 / sqrt(26) the horizontal and vertical parts of the normals.
TEST(PinchCeilings, SlantedFacesKeepTheHoldingFingerWithinItsLimit) {
  Scene scene;
  scene.object.shape = ShapeKind::kPolyhedron;
  scene.object.vertices = {{-3, -3, 0}, {3, -3, 0}, {3, 3, 0}, {-3, 3, 0},
                           {-2, -2, 5}, {2, -2, 5}, {2, 2, 5}, {-2, 2, 5}};
  const Body body(scene.object);
  auto face_along = [&](double x) {
    for (int f = 0; f < body.face_count(); ++f) {
      if (body.face(f).normal.x() * x > 0.9) return f;
    }
    ADD_FAILURE() << "no face leaning along x = " << x;
    return 0;
  };
  const std::vector<FingerLocation> pinch{{face_along(1), 0, 0}, {face_along(-1), 0, 0}};
  const ContactModel model(scene, body);
  const double mu = scene.friction.object_floor;
  const double weight = scene.object.mass * scene.gravity;
  const double z_min = scene.planner.step_z_min();
  const double nmax = scene.fingers.max_normal_force;
  const double h = 5 / std::sqrt(26.0);
  const double s = 1 / std::sqrt(26.0);
  const double expected = (nmax * (h - mu * s) - (mu * weight + z_min)) / (h + mu * s);
  const auto ceilings = model.planning_command_ceilings(pinch);
  EXPECT_NEAR(ceilings[0], expected, 1e-9);
  EXPECT_NEAR(ceilings[1], expected, 1e-9);
  EXPECT_LT(expected, nmax - (mu * weight + z_min) - 5.0);
}

// A regular triangle written with six digits: its sides' normals meet at n_a . n_b of -0.49999992
// for one pair and -0.50000004 for the others. Every pair is a pinch, so no pair of side fingers
// may be both position-controlled (two kinematic fingers wedging the object between them).
TEST(ModeRules, EveryPairOfARegularTrianglesSidesPinches) {
  Scene scene;
  scene.object.shape = ShapeKind::kPrism;
  scene.object.polygon = {{4.0, 0.0}, {-2.0, 3.464102}, {-2.0, -3.464102}};
  scene.object.height = 5.0;
  const Body body(scene.object);
  const ContactModel model(scene, body);
  int sides = 0;
  for (int a = 0; a < body.face_count(); ++a) {
    if (std::abs(body.face(a).normal.z()) > 0.5) continue;
    ++sides;
    for (int b = a + 1; b < body.face_count(); ++b) {
      if (std::abs(body.face(b).normal.z()) > 0.5) continue;
      EXPECT_NEAR(body.face(a).normal.dot(body.face(b).normal), -0.5, 1e-6);
      const std::vector<FingerLocation> pair{{a, 0, 0}, {b, 0, 0}};
      EXPECT_FALSE(model.modes_admissible(pair, std::vector<ControlMode>{P, P})) << a << " " << b;
      EXPECT_TRUE(model.modes_admissible(pair, std::vector<ControlMode>{F, P})) << a << " " << b;
    }
  }
  EXPECT_EQ(sides, 3);
}

// A high pinch dragging a tall box: the LP holds the tipping moment of the floor friction with
// vertical fingertip friction, which the planner does not rely on.
TEST_F(Analytic, StepsNeedingVerticalFingerFrictionAreRejected) {
  const std::vector<FingerLocation> high{{0, 0, 2}, {1, 0, 2}};
  const Eigen::Vector3d push{1, 0, 0};
  ASSERT_GE(evaluator_.evaluate_auto(Pose{}, push, high).z, 0.5);
  EXPECT_EQ(evaluator_.evaluate_step(Pose{}, push, high, 0.5).z, kInfeasibleZ);
  // The same pinch low (push height 2: 4.9 * 2 < 9.8 * 2.5) passes.
  const std::vector<FingerLocation> low{{0, 0, -3}, {1, 0, -3}};
  EXPECT_GE(evaluator_.evaluate_step(Pose{}, push, low, 0.5).z, 0.5);
}

// Two pushers side by side on -x push +x: the yaw balance splits the floor friction
// mu m g = 4.9 evenly, however the free forces are resolved.
TEST_F(Analytic, TwoPushersShareTheFloorFrictionEvenly) {
  Scene planar = scene_;
  planar.planner.rules.direction_tolerance_deg = 0.0;
  StabilityEvaluator evaluator(planar, body_);
  const std::vector<FingerLocation> pushers{{1, -1.5, -3}, {1, 1.5, -3}};
  const std::vector<FingerControl> controls(2, FingerControl{});
  const ForceRange range = evaluator.force_range(Pose{}, {1, 0, 0}, pushers, controls);
  ASSERT_TRUE(range.equilibrium);
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(range.lowest[i], 2.45, 1e-6);
    EXPECT_NEAR(range.highest[i], 2.45, 1e-6);
  }
  EXPECT_NEAR(range.margin, 2.45, 1e-6);
}

// A top finger pressing with 50 N while a side finger pushes: the floor friction grows to
// mu (m g + 50) = 29.9 and the top finger's cone could carry much of it, so how much the pusher
// carries is left to chance, up to more than its 50 N limit: the finger-force rule alone refuses
// the step at 50 N and the step check takes a lighter press that leaves the pusher a determinate
// share.
TEST_F(Analytic, PressingHardFromAboveLeavesThePushToChance) {
  Scene planar = scene_;
  planar.planner.rules.direction_tolerance_deg = 0.0;  // the planned direction alone
  planar.planner.rules.determinate_support = false;
  StabilityEvaluator evaluator(planar, body_);
  const std::vector<FingerLocation> fingers{{4, 0, 0}, {1, 0, -3}};
  const std::vector<FingerControl> hard{{ControlMode::kForce, 50.0}, {}};
  const ForceRange range = evaluator.force_range(Pose{}, {1, 0, 0}, fingers, hard);
  ASSERT_TRUE(range.equilibrium);
  EXPECT_LT(range.lowest[1], 29.9);
  EXPECT_GT(range.highest[1], 50.0);
  EXPECT_LT(range.margin, 0.0);
  ReferenceStabilityEvaluator reference(planar, body_);
  const ForceRange glpk = reference.force_range(Pose{}, {1, 0, 0}, fingers, hard);
  EXPECT_NEAR(glpk.lowest[1], range.lowest[1], 1e-6);
  EXPECT_NEAR(glpk.highest[1], range.highest[1], 1e-6);
  const StabilityResult step = evaluator.evaluate_step(Pose{}, {1, 0, 0}, fingers, 0.5);
  ASSERT_EQ(step.outcome, StepOutcome::kAccepted);
  EXPECT_LT(step.controls[0].normal_force, 50.0);
  ASSERT_TRUE(step.forces.has_value());
  EXPECT_GE(step.forces->margin, 0.5);
  EXPECT_NEAR(evaluator.evaluate_fixed(Pose{}, {1, 0, 0}, fingers, step.controls), step.z, 1e-9);
}

// A top finger and a pusher low on the back face (height 2), checked along the planned
// direction alone, by the product and by the GLPK formulation.
class TopPressAndLowPush : public Analytic {
 protected:
  static Scene planned_direction_only(Scene scene) {
    scene.planner.rules.direction_tolerance_deg = 0.0;
    return scene;
  }
  Scene planar_ = planned_direction_only(scene_);
  StabilityEvaluator evaluator_{planar_, body_};
  ReferenceStabilityEvaluator reference_{planar_, body_};
  const std::vector<FingerLocation> fingers_{{4, 0, 0}, {1, 0, -3}};
  const Eigen::Vector3d push_{1, 0, 0};
};

// A force finger that barely presses keeps no contact to track the object with: its command
// bounds the force margin, and a plan that commands less than z_min is refused.
TEST_F(TopPressAndLowPush, AForceCommandBelowZMinIsRefused) {
  const std::vector<FingerControl> barely{{ControlMode::kForce, 0.2}, {}};
  const ForceRange range = evaluator_.force_range(Pose{}, push_, fingers_, barely);
  ASSERT_TRUE(range.equilibrium);
  EXPECT_DOUBLE_EQ(range.margin, 0.2);
  EXPECT_DOUBLE_EQ(reference_.force_range(Pose{}, push_, fingers_, barely).margin, 0.2);
  std::optional<ForceRange> checked;
  EXPECT_EQ(evaluator_.check_rules(Pose{}, push_, fingers_, barely, 0.5, checked),
            StepOutcome::kIndeterminate);
  const std::vector<FingerControl> pressing{{ControlMode::kForce, 2.0}, {}};
  EXPECT_EQ(evaluator_.check_rules(Pose{}, push_, fingers_, pressing, 0.5, checked),
            StepOutcome::kAccepted);
  EXPECT_GE(checked->margin, 0.5);
}

// The drag with the support rule: some split lets the top finger pull the top forward with its
// whole horizontal friction 0.7 * 10 = 7 N while the pusher adds the rest of the floor friction,
// 0.5 * 19.8 - 7 = 2.9 N. About the front edge the weight and the press hold 19.8 * 2.5 = 49.5
// against 7 * 10 + 2.9 * 2 = 75.8, so the footprint would carry (49.5 - 75.8) / 5 = -5.26 away
// from that edge: the box tips, and no lighter press among the step check's saves it, so the
// step is refused.
TEST_F(TopPressAndLowPush, ADragFromAboveThatSomeSplitTipsIsRefused) {
  const std::vector<FingerControl> light{{ControlMode::kForce, 10.0}, {}};
  const ForceRange range = evaluator_.force_range(Pose{}, push_, fingers_, light);
  ASSERT_TRUE(range.equilibrium);
  EXPECT_NEAR(range.margin, -5.26, 1e-6);
  ASSERT_TRUE(range.support.has_value());
  EXPECT_NEAR(*range.support, -5.26, 1e-6);
  const ForceRange cross_check = reference_.force_range(Pose{}, push_, fingers_, light);
  EXPECT_NEAR(cross_check.margin, -5.26, 1e-6);
  ASSERT_TRUE(cross_check.support.has_value());
  EXPECT_NEAR(*cross_check.support, -5.26, 1e-6);
  EXPECT_EQ(evaluator_.evaluate_step(Pose{}, push_, fingers_, 0.5).outcome,
            StepOutcome::kIndeterminate);
  // Two pushers low on the back face leave the box well supported: the push of 4.9 N at height 2
  // leaves (9.8 * 2.5 - 4.9 * 2) / 5 = 2.94 N away from the front edge.
  const std::vector<FingerLocation> pushers{{1, -1.5, -3}, {1, 1.5, -3}};
  const ForceRange pushed =
      evaluator_.force_range(Pose{}, push_, pushers, std::vector<FingerControl>(2));
  ASSERT_TRUE(pushed.equilibrium);
  EXPECT_NEAR(pushed.margin, 2.45, 1e-6);  // the pushers' share still binds
  ASSERT_TRUE(pushed.support.has_value());
  EXPECT_NEAR(*pushed.support, 2.94, 1e-6);
  EXPECT_EQ(evaluator_.evaluate_step(Pose{}, push_, pushers, 0.5).outcome, StepOutcome::kAccepted);
}

// A flat box (10 x 10 x 2, 1 kg) dragged by one finger pressing on its top with 40 N: its
// friction, up to 0.7 x 40 = 28 N, can carry the floor's 0.5 x (9.8 + 40) = 24.9 N, but only
// through its tangential tracking, which gives way under load (the object lags the plan). With
// a pusher low on the back face, which carries the floor friction however hard the top finger
// presses, the step holds at a lighter press.
TEST(PushersCarryTheDrag, ADragByAPressingFingerAloneIsRefused) {
  Scene scene;
  scene.object.size = {10.0, 10.0, 2.0};
  scene.planner.rules.direction_tolerance_deg = 0.0;  // a lone top finger cannot resist a turn
  const Body body(scene.object);
  const Eigen::Vector3d drag(1, 0, 0);
  const std::vector<FingerLocation> from_above{{body.top_face(), 0, 0}};
  const std::vector<FingerControl> pressing{{ControlMode::kForce, 40.0}};
  StabilityEvaluator evaluator(scene, body);
  ReferenceStabilityEvaluator reference(scene, body);
  EXPECT_TRUE(reference.holds_without_vertical_friction(Pose{}, drag, from_above, pressing));
  EXPECT_FALSE(reference.holds_without_pressing_friction(Pose{}, drag, from_above, pressing));
  std::optional<ForceRange> range;
  EXPECT_EQ(evaluator.check_rules(Pose{}, drag, from_above, pressing, 1.0, range),
            StepOutcome::kPressingDrag);
  Scene relaxed = scene;
  relaxed.planner.rules.pushers_carry_the_drag = false;
  StabilityEvaluator without_rule(relaxed, body);
  EXPECT_EQ(without_rule.check_rules(Pose{}, drag, from_above, pressing, 1.0, range),
            StepOutcome::kAccepted);

  const std::vector<FingerLocation> with_pusher{{body.top_face(), 0, 0}, {1, 0, -0.5}};
  const std::vector<FingerControl> pressing_and_pushing{{ControlMode::kForce, 40.0}, {}};
  EXPECT_TRUE(
      reference.holds_without_pressing_friction(Pose{}, drag, with_pusher, pressing_and_pushing));
  // At 40 N the pusher's share is left to chance (the determinate-forces rule); a lighter press
  // settles it.
  EXPECT_EQ(evaluator.check_rules(Pose{}, drag, with_pusher, pressing_and_pushing, 1.0, range),
            StepOutcome::kIndeterminate);
  const StabilityResult pushed = evaluator.evaluate_step(Pose{}, drag, with_pusher, 1.0);
  EXPECT_EQ(pushed.outcome, StepOutcome::kAccepted);
  EXPECT_GE(reference.evaluate_step(Pose{}, drag, with_pusher, 1.0).z, 1.0);
}

// A step the planner took on the bevelled puck (assets/scenes/obj_part.json, fast profile,
// seed 9): a position finger on a side face and a force finger pressing on the bevel facing it
// (n_z = 0.68) turn the puck, and only the side finger's friction carries the floor friction
// along the move. With all of its friction the pushers carry the drag, at the edge of its cone;
// in the replay it slipped and the puck turned away. Allowed 0.8 of it, they cannot.
TEST(PushersCarryTheDrag, APusherMayUseOnlyPartOfItsFriction) {
  const Scene scene =
      load_scene(std::string(GRASPLESS_SOURCE_DIR) + "/assets/scenes/obj_part.json");
  const Body body(scene.object);
  const Pose from{12.816095989211348, 26.677124063278164, 2.247085852700492};
  const Pose to{12.81308077867719, 26.689043475478385, 2.2533202569688475};
  const Eigen::Vector3d step = pose_difference(from, to);
  const std::vector<FingerLocation> fingers{{11, 0.22547298965558937, 0.06790123456790123},
                                            {0, 0.805260706692934, -0.09029984625513063}};
  const std::vector<FingerControl> controls{{}, {ControlMode::kForce, 18.89116985371443}};
  ASSERT_DOUBLE_EQ(scene.planner.rules.drag_friction_fraction, 0.8);
  ReferenceStabilityEvaluator reference(scene, body);
  EXPECT_FALSE(reference.holds_without_pressing_friction(from, step, fingers, controls));
  StabilityEvaluator evaluator(scene, body);
  std::optional<ForceRange> range;
  EXPECT_EQ(evaluator.check_rules(from, step, fingers, controls, scene.planner.step_z_min(), range),
            StepOutcome::kPressingDrag);

  Scene whole_friction = scene;
  whole_friction.planner.rules.drag_friction_fraction = 1.0;
  ReferenceStabilityEvaluator reference_whole(whole_friction, body);
  EXPECT_TRUE(reference_whole.holds_without_pressing_friction(from, step, fingers, controls));
  StabilityEvaluator evaluator_whole(whole_friction, body);
  EXPECT_EQ(evaluator_whole.check_rules(from, step, fingers, controls,
                                        whole_friction.planner.step_z_min(), range),
            StepOutcome::kAccepted);
}

// Strayed directions widen the range: the pushers of a straight push must also hold when the
// box turns or drifts a little.
TEST_F(Analytic, StrayedDirectionsWidenTheRange) {
  const std::vector<FingerLocation> pushers{{1, -1.5, -3}, {1, 1.5, -3}};
  const std::vector<FingerControl> controls(2, FingerControl{});
  const ForceRange wide = evaluator_.force_range(Pose{}, {1, 0, 0}, pushers, controls);
  ASSERT_TRUE(wide.equilibrium);
  EXPECT_LT(wide.lowest[0], 2.45 - 0.1);
  EXPECT_GT(wide.highest[0], 2.45 + 0.1);
  EXPECT_GT(wide.margin, 0.5);
}

// lp_solves() counts every LP, those of the step rules too: a force range over the planned
// direction alone is one balance, the support away from each of the four footprint edges, and a
// lowest and a highest force per position finger.
TEST_F(Analytic, LpSolvesCountTheForceRangeLps) {
  Scene planar = scene_;
  planar.planner.rules.direction_tolerance_deg = 0.0;
  StabilityEvaluator evaluator(planar, body_);
  const std::vector<FingerLocation> pushers{{1, -1.5, -3}, {1, 1.5, -3}};
  const std::int64_t before = evaluator.lp_solves();
  ASSERT_TRUE(
      evaluator.force_range(Pose{}, {1, 0, 0}, pushers, std::vector<FingerControl>(2)).equilibrium);
  EXPECT_EQ(evaluator.lp_solves() - before, 1 + 4 + 2 * 2);
}

// Along a turning push, each step's force ranges (its planned and strayed directions) start from
// the previous solve's basis. They must equal those of a fresh evaluator, and the reference's.
TEST_F(Analytic, ForceRangesAlongAMoveMatchColdStartsAndTheReference) {
  const std::vector<FingerLocation> fingers{{4, 0, 0}, {1, 1.0, -3}};
  const std::vector<FingerControl> controls{{F, 10.0}, {}};
  const Eigen::Vector3d step{0.1, 0.02, 0.004};
  ReferenceStabilityEvaluator reference(scene_, body_);
  Pose pose{10, 10, 0.3};
  int with_equilibrium = 0;
  const std::int64_t warm_before = evaluator_.lp_solves();
  std::int64_t cold_solves = 0;
  for (int i = 0; i < 20; ++i) {
    const ForceRange warm = evaluator_.force_range(pose, step, fingers, controls);
    StabilityEvaluator cold_evaluator(scene_, body_);
    const ForceRange cold = cold_evaluator.force_range(pose, step, fingers, controls);
    cold_solves += cold_evaluator.lp_solves();
    const ForceRange glpk = reference.force_range(pose, step, fingers, controls);
    ASSERT_EQ(warm.equilibrium, cold.equilibrium) << "step " << i;
    ASSERT_EQ(warm.equilibrium, glpk.equilibrium) << "step " << i;
    EXPECT_NEAR(warm.margin, cold.margin, 1e-9) << "step " << i;
    EXPECT_NEAR(warm.margin, glpk.margin, 1e-6) << "step " << i;
    for (std::size_t f = 0; f < fingers.size() && warm.equilibrium; ++f) {
      EXPECT_NEAR(warm.lowest[f], cold.lowest[f], 1e-9) << "step " << i;
      EXPECT_NEAR(warm.highest[f], cold.highest[f], 1e-9) << "step " << i;
      EXPECT_NEAR(warm.highest[f], glpk.highest[f], 1e-6) << "step " << i;
    }
    with_equilibrium += warm.equilibrium ? 1 : 0;
    pose = pose_plus(pose, step);
  }
  EXPECT_GT(with_equilibrium, 0);
  // A warm start skips the phase-1 solve, so the warm evaluator solved fewer LPs.
  EXPECT_LT(evaluator_.lp_solves() - warm_before, cold_solves);
}

// A single pusher off the centre line must turn the box, which floor friction resists; when
// its push passes the centre of friction no equilibrium exists at all, and the check says so.
TEST_F(Analytic, ForceRangeReportsAMissingEquilibrium) {
  const std::vector<FingerLocation> pusher{{1, 1.5, -3}};
  const ForceRange range =
      evaluator_.force_range(Pose{}, {1, 0, 0}, pusher, std::vector<FingerControl>(1));
  EXPECT_FALSE(range.equilibrium);
  EXPECT_LT(range.margin, 0.0);
}

// The step check names the first rule a step fails.
TEST_F(Analytic, StepCheckReportsWhyItTurnsStepsDown) {
  const std::vector<FingerLocation> pushers{{1, -1.5, -3}, {1, 1.5, -3}};
  const StabilityResult accepted = evaluator_.evaluate_step(Pose{}, {1, 0, 0}, pushers, 0.5);
  EXPECT_EQ(accepted.outcome, StepOutcome::kAccepted);
  ASSERT_TRUE(accepted.forces.has_value());
  EXPECT_GT(accepted.forces->margin, 0.5);
  EXPECT_LT(accepted.forces->margin, 2.45);
  // The reference row "one pusher cannot resist a moment": z = 0 < z_min.
  const std::vector<FingerLocation> one{{1, 0, -3}};
  EXPECT_EQ(evaluator_.evaluate_step(Pose{}, {1, 0, 0}, one, 0.5).outcome, StepOutcome::kBelowZMin);
  // Pushing high tips the box: no equilibrium.
  const std::vector<FingerLocation> high{{1, -1.5, 3}, {1, 1.5, 3}};
  EXPECT_EQ(evaluator_.evaluate_step(Pose{}, {1, 0, 0}, high, 0.5).outcome,
            StepOutcome::kNoEquilibrium);
  // The high pinch of the vertical-friction rule.
  const std::vector<FingerLocation> pinch{{0, 0, 2}, {1, 0, 2}};
  EXPECT_EQ(evaluator_.evaluate_step(Pose{}, {1, 0, 0}, pinch, 0.5).outcome,
            StepOutcome::kVerticalFriction);
}

// Each rule can be switched off; the step check then accepts what only that rule refused.
TEST_F(Analytic, StepRulesCanBeSwitchedOff) {
  Scene relaxed = scene_;
  relaxed.planner.rules.horizontal_finger_friction = false;
  StabilityEvaluator evaluator(relaxed, body_);
  const std::vector<FingerLocation> pinch{{0, 0, 2}, {1, 0, 2}};
  const StabilityResult result = evaluator.evaluate_step(Pose{}, {1, 0, 0}, pinch, 0.5);
  EXPECT_NE(result.outcome, StepOutcome::kVerticalFriction);
}

// A top finger is in no pinch: its command may reach Nmax (docs/mechanics.md, reference row 5).
TEST_F(Analytic, TopFingerCommandsMayReachNmax) {
  Scene without_spread = scene_;  // the determinate-forces rule would lighten the press
  without_spread.planner.rules.determinate_forces = false;
  StabilityEvaluator evaluator(without_spread, body_);
  const std::vector<FingerLocation> top_and_back{{4, 0, 0}, {1, 0, -3}};
  const StabilityResult planned = evaluator.evaluate_step(Pose{}, {1, 0, 0}, top_and_back, 0.5);
  EXPECT_NEAR(planned.z, 19.615, 1e-3);
  EXPECT_NEAR(planned.controls[0].normal_force, 50.0, 1e-6);
}

}  // namespace
}  // namespace graspless::mechanics

// The fast path (StabilityEvaluator) against the GLPK reference formulation
// (ReferenceStabilityEvaluator) on seeded random configurations.
namespace graspless::mechanics {
namespace {

constexpr double kAgreement = 1e-6;  // relative agreement on z

bool same_z(double fast, double reference) {
  if (fast < 0.0 || reference < 0.0) return fast == reference;  // both infeasible
  return std::abs(fast - reference) <= kAgreement * std::max(1.0, std::abs(reference));
}

// Forces agree to a millionth of the finger limit. Where an internal force is unbounded the
// fast path stops at its multiplier bound and GLPK reports infinity: both are far outside
// [-limit, 10 limit] and agree.
bool same_force(double fast, double reference, const Scene& scene) {
  const double limit = scene.fingers.max_normal_force;
  if (fast < -limit && reference < -limit) return true;
  if (fast > 10 * limit && reference > 10 * limit) return true;
  return std::abs(fast - reference) <= 1e-6 * std::max(1.0, limit);
}

std::string describe(const Pose& pose, const Eigen::Vector3d& step,
                     const std::vector<FingerLocation>& fingers,
                     const std::vector<FingerControl>& controls) {
  std::ostringstream out;
  out.precision(17);
  out << "pose (" << pose.x << ", " << pose.y << ", " << pose.theta << ") step (" << step.x()
      << ", " << step.y() << ", " << step.z() << ") fingers";
  for (const auto& f : fingers) out << " (" << f.face << ", " << f.u << ", " << f.v << ")";
  out << " controls";
  for (const auto& c : controls) out << " (" << to_string(c.mode) << ", " << c.normal_force << ")";
  return out.str();
}

// Scenes that vary what the LPs look like: the paper's box, a squat box, a pentagonal prism
// (5 floor vertices) and other friction, cone and force-limit values.
std::vector<Scene> cross_check_scenes() {
  std::vector<Scene> scenes(4);
  scenes[1].object.size = {8.0, 6.0, 3.0};
  scenes[1].object.mass = 2.0;
  Scene& prism = scenes[2];
  prism.object.shape = ShapeKind::kPrism;
  prism.object.height = 6.0;
  for (int i = 0; i < 5; ++i) {
    const double angle = 2 * kPi * i / 5 + 0.3;
    prism.object.polygon.emplace_back(3.5 * std::cos(angle), 3.5 * std::sin(angle));
  }
  scenes[3].friction = {0.3, 1.0, 6};
  scenes[3].fingers.max_normal_force = 30.0;
  return scenes;
}

// Random poses, steps, finger sets and controls for one scene, reproducible from a seed.
class RandomCases {
 public:
  RandomCases(const Scene& scene, const Body& body, std::uint64_t seed)
      : scene_(scene), body_(body), rng_(seed) {
    for (int face = 0; face < body.face_count(); ++face) {
      if (!body.usable_box(face, scene.fingers).empty()) usable_faces_.push_back(face);
    }
  }

  Pose pose() { return {uniform(0, 100), uniform(0, 100), uniform(-kPi, kPi)}; }

  // Translations, rotations, rotations about a floor vertex (that vertex sticks) and no motion.
  Eigen::Vector3d step(const Pose& pose) {
    const double c = std::cos(pose.theta);
    const double s = std::sin(pose.theta);
    const auto to_world = [&](const Eigen::Vector2d& v) {
      return Eigen::Vector2d(c * v.x() - s * v.y(), s * v.x() + c * v.y());
    };
    const double heading = uniform(-kPi, kPi);
    const Eigen::Vector2d translation(0.1 * std::cos(heading), 0.1 * std::sin(heading));
    switch (pick(10)) {
      case 0:
        return {0.0, 0.0, uniform(-0.05, 0.05)};
      case 1: {
        const auto& footprint = body_.footprint();
        const Eigen::Vector2d& p = footprint[static_cast<std::size_t>(pick(footprint.size()))];
        const double turn = uniform(-0.03, 0.03);
        const Eigen::Vector2d world = to_world(turn * Eigen::Vector2d(p.y(), -p.x()));
        return {world.x(), world.y(), turn};
      }
      case 2:
        return {0.0, 0.0, 0.0};
      case 3:
      case 4:
      case 5:
        return {translation.x(), translation.y(), uniform(-0.03, 0.03)};
      default:
        return {translation.x(), translation.y(), 0.0};
    }
  }

  // One to three fingers on random usable faces, often a pinch across opposite faces.
  std::vector<FingerLocation> fingers() {
    const int count = std::array{1, 2, 2, 2, 3}[static_cast<std::size_t>(pick(5))];
    std::vector<FingerLocation> result;
    for (int i = 0; i < count; ++i) {
      int face = usable_faces_[static_cast<std::size_t>(pick(usable_faces_.size()))];
      if (i == 1 && pick(5) < 2) face = most_opposite(result[0].face);
      result.push_back(location_on(face));
    }
    return result;
  }

  std::vector<ControlMode> any_modes(std::size_t count) {
    std::vector<ControlMode> modes;
    for (std::size_t i = 0; i < count; ++i) modes.push_back(pick(2) ? F : P);
    return modes;
  }

  std::vector<FingerControl> controls_for(const std::vector<ControlMode>& modes) {
    std::vector<FingerControl> controls;
    for (ControlMode mode : modes) {
      controls.push_back({mode, mode == F ? uniform(0, scene_.fingers.max_normal_force) : 0.0});
    }
    return controls;
  }

  double z_min() { return std::array{0.1, 0.5, 0.5, 2.0}[static_cast<std::size_t>(pick(4))]; }
  int pick(std::size_t n) {
    return std::uniform_int_distribution<int>(0, static_cast<int>(n) - 1)(rng_);
  }

 private:
  double uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng_);
  }

  FingerLocation location_on(int face) {
    const UvBox box = body_.usable_box(face, scene_.fingers);
    return {face, uniform(box.lo.x(), box.hi.x()), uniform(box.lo.y(), box.hi.y())};
  }

  int most_opposite(int face) const {
    int best = face;
    for (int other : usable_faces_) {
      if (body_.face(other).normal.dot(body_.face(face).normal) <
          body_.face(best).normal.dot(body_.face(face).normal)) {
        best = other;
      }
    }
    return best;
  }

  const Scene& scene_;
  const Body& body_;
  std::mt19937_64 rng_;
  std::vector<int> usable_faces_;
};

int cases_per_scene() {
  const char* value = std::getenv("GRASPLESS_CROSS_CHECK_CASES");
  return value != nullptr ? std::atoi(value) : 250;
}

// Tallies disagreements; reports the first few in full.
class Disagreements {
 public:
  void check(bool agree, const std::string& what) {
    ++checks_;
    if (agree) return;
    if (++count_ <= 10) ADD_FAILURE() << what;
  }
  int count() const { return count_; }
  int checks() const { return checks_; }

 private:
  int count_ = 0;
  int checks_ = 0;
};

double command_distance(const std::vector<FingerControl>& a, const std::vector<FingerControl>& b) {
  double total = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].mode == F) total += std::abs(a[i].normal_force - b[i].normal_force);
  }
  return total;
}

class CrossCheck : public ::testing::TestWithParam<int> {};

TEST_P(CrossCheck, FastPathMatchesGlpk) {
  const Scene scene = cross_check_scenes()[static_cast<std::size_t>(GetParam())];
  const Body body(scene.object);
  StabilityEvaluator fast(scene, body);
  ReferenceStabilityEvaluator reference(scene, body);
  // The closest-commands search on its own: the determinate-forces rule may lighten commands
  // that the two solvers chose differently where the optimum is not unique.
  Scene unlightened = scene;
  unlightened.planner.rules.determinate_forces = false;
  StabilityEvaluator fast_closest(unlightened, body);
  ReferenceStabilityEvaluator reference_closest(unlightened, body);
  RandomCases random(scene, body, 1000 + static_cast<std::uint64_t>(GetParam()));
  // Its own stream, so the force-range cases leave the other checks' cases as they were.
  RandomCases range_random(scene, body, 5000 + static_cast<std::uint64_t>(GetParam()));
  Disagreements disagreements;
  int conservative_misses = 0;
  const int cases = cases_per_scene();
  for (int n = 0; n < cases; ++n) {
    const Pose pose = random.pose();
    const Eigen::Vector3d step = random.step(pose);
    const auto fingers = random.fingers();
    const auto text = [&](const char* what, const std::vector<FingerControl>& controls) {
      return std::string(what) + " case " + std::to_string(n) + ": " +
             describe(pose, step, fingers, controls);
    };

    std::int64_t fallbacks = fast.reference_fallbacks();
    const auto no_fallback = [&](const char* what) {
      disagreements.check(fast.reference_fallbacks() == fallbacks,
                          text(what, {}) + ": answered by the reference");
      fallbacks = fast.reference_fallbacks();
    };

    const auto fixed_controls = random.controls_for(random.any_modes(fingers.size()));
    const double fixed_fast = fast.evaluate_fixed(pose, step, fingers, fixed_controls);
    no_fallback("fixed");
    const double fixed_reference = reference.evaluate_fixed(pose, step, fingers, fixed_controls);
    disagreements.check(same_z(fixed_fast, fixed_reference),
                        text("fixed", fixed_controls) + " fast " + std::to_string(fixed_fast) +
                            " glpk " + std::to_string(fixed_reference));

    // The force range at the same fixed controls: a second formulation (floor loads as a + b x
    // + c y) must find the same equilibria and bounds.
    // (Admissible modes, as the planner uses them. A margin far below zero is an unbounded
    // internal force, which both refuse: their equilibrium flags may then differ at a strayed
    // direction where GLPK's unbounded LP reports no feasible point.)
    const auto admissible = fast.admissible_modes(fingers);
    const auto range_controls = range_random.controls_for(
        admissible[static_cast<std::size_t>(range_random.pick(admissible.size()))]);
    const ForceRange range_fast = fast.force_range(pose, step, fingers, range_controls);
    no_fallback("force range");
    const ForceRange range_reference = reference.force_range(pose, step, fingers, range_controls);
    const double limit = scene.fingers.max_normal_force;
    const bool both_unbounded = range_fast.margin < -limit && range_reference.margin < -limit;
    disagreements.check(range_fast.equilibrium == range_reference.equilibrium || both_unbounded,
                        text("force range equilibrium", range_controls) + " fast margin " +
                            std::to_string(range_fast.margin) + " glpk " +
                            std::to_string(range_reference.margin));
    if (range_fast.equilibrium && range_reference.equilibrium && !both_unbounded) {
      disagreements.check(same_force(range_fast.margin, range_reference.margin, scene),
                          text("force margin", range_controls) + " fast " +
                              std::to_string(range_fast.margin) + " glpk " +
                              std::to_string(range_reference.margin));
      for (std::size_t i = 0; i < fingers.size(); ++i) {
        disagreements.check(
            same_force(range_fast.lowest[i], range_reference.lowest[i], scene) &&
                same_force(range_fast.highest[i], range_reference.highest[i], scene),
            text("force range", range_controls) + " finger " + std::to_string(i) + " fast [" +
                std::to_string(range_fast.lowest[i]) + ", " +
                std::to_string(range_fast.highest[i]) + "] glpk [" +
                std::to_string(range_reference.lowest[i]) + ", " +
                std::to_string(range_reference.highest[i]) + "]");
      }
    }

    const auto modes = random.any_modes(fingers.size());
    const StabilityResult modes_fast = fast.evaluate_modes(pose, step, fingers, modes);
    no_fallback("modes");
    const StabilityResult modes_reference = reference.evaluate_modes(pose, step, fingers, modes);
    disagreements.check(same_z(modes_fast.z, modes_reference.z),
                        text("modes", modes_fast.controls) + " fast " +
                            std::to_string(modes_fast.z) + " glpk " +
                            std::to_string(modes_reference.z));
    if (modes_fast.feasible()) {
      const double again = reference.evaluate_fixed(pose, step, fingers, modes_fast.controls);
      disagreements.check(same_z(again, modes_fast.z),
                          text("modes commands reproduce z", modes_fast.controls) + " glpk " +
                              std::to_string(again) + " fast " + std::to_string(modes_fast.z));
    }

    const StabilityResult auto_fast = fast.evaluate_auto(pose, step, fingers);
    no_fallback("auto");
    const StabilityResult auto_reference = reference.evaluate_auto(pose, step, fingers);
    disagreements.check(same_z(auto_fast.z, auto_reference.z),
                        text("auto", auto_fast.controls) + " fast " + std::to_string(auto_fast.z) +
                            " glpk " + std::to_string(auto_reference.z));
    std::vector<ControlMode> auto_modes;
    for (const auto& control : auto_fast.controls) auto_modes.push_back(control.mode);
    disagreements.check(fast.modes_admissible(fingers, auto_modes),
                        text("auto modes", auto_fast.controls));
    if (auto_fast.feasible()) {
      const double again = reference.evaluate_fixed(pose, step, fingers, auto_fast.controls);
      disagreements.check(same_z(again, auto_fast.z),
                          text("auto commands reproduce z", auto_fast.controls) + " glpk " +
                              std::to_string(again) + " fast " + std::to_string(auto_fast.z));
    }

    // The step check, with the previous step's controls: the optimum a little earlier on the
    // move, or random commands for admissible modes, or none.
    const double z_min = random.z_min();
    std::vector<FingerControl> previous;
    const int history = random.pick(3);
    if (history == 0) {
      previous = reference.evaluate_auto(pose_plus(pose, -step), step, fingers).controls;
    } else if (history == 1) {
      const auto all = fast.admissible_modes(fingers);
      previous = random.controls_for(all[static_cast<std::size_t>(random.pick(all.size()))]);
    }
    const StabilityResult step_fast = fast.evaluate_step(pose, step, fingers, z_min, previous);
    no_fallback("step");
    const StabilityResult step_reference =
        reference.evaluate_step(pose, step, fingers, z_min, previous);
    const bool accepted = step_fast.z >= z_min;
    const bool reference_accepted = step_reference.z >= z_min;
    // Where the optimum's commands are not unique the two may pick different ones, and the
    // vertical-friction or determinate-forces rule may then hold at one and not the other: that
    // is no disagreement when GLPK confirms the rules at both choices (the pushers' drag only
    // where a finger presses from above, as the step check has it).
    const bool pressing = std::any_of(fingers.begin(), fingers.end(), [&](const FingerLocation& f) {
      return reference.model().on_top_face(f);
    });
    const auto rule_holds = [&](const StabilityResult& result) {
      return result.controls.size() == fingers.size() &&
             reference.holds_without_vertical_friction(pose, step, fingers, result.controls) &&
             (!pressing ||
              reference.holds_without_pressing_friction(pose, step, fingers, result.controls)) &&
             reference.force_range(pose, step, fingers, result.controls).margin >= z_min;
    };
    const bool explained_by_rule =
        accepted != reference_accepted &&
        same_z(fast.evaluate_fixed(pose, step, fingers, step_fast.controls),
               reference.evaluate_fixed(pose, step, fingers, step_reference.controls)) &&
        rule_holds(accepted ? step_fast : step_reference) &&
        !rule_holds(accepted ? step_reference : step_fast);
    // The lighter commands the determinate-forces rule tries start from the solvers' choices,
    // which differ where the optimum is not unique: the fast path may then miss a step GLPK
    // finds (a conservative miss, counted and bounded below), but never accepts a step whose
    // controls GLPK refuses (checked under "step holds" below).
    const bool conservative_miss = !accepted && reference_accepted && !explained_by_rule;
    if (conservative_miss) ++conservative_misses;
    disagreements.check(accepted == reference_accepted || explained_by_rule || conservative_miss,
                        text("step decision", previous) + " z_min " + std::to_string(z_min) +
                            " fast " + std::to_string(step_fast.z) + " glpk " +
                            std::to_string(step_reference.z));
    if (accepted && step.norm() > 0.0) {  // a zero step is no step the planner checks
      disagreements.check(rule_holds(step_fast),
                          text("step holds without vertical friction and with determinate forces",
                               step_fast.controls));
      const double again = reference.evaluate_fixed(pose, step, fingers, step_fast.controls);
      disagreements.check(same_z(again, step_fast.z) && again >= z_min - 1e-9,
                          text("step commands reproduce z", step_fast.controls) + " glpk " +
                              std::to_string(again) + " fast " + std::to_string(step_fast.z));
    }
    const StabilityResult closest_fast =
        fast_closest.evaluate_step(pose, step, fingers, z_min, previous);
    const StabilityResult closest_reference =
        reference_closest.evaluate_step(pose, step, fingers, z_min, previous);
    if (closest_fast.z >= z_min && closest_reference.z >= z_min && !previous.empty() &&
        closest_fast.controls.size() == previous.size()) {
      const StabilityResult& step_fast = closest_fast;
      const StabilityResult& step_reference = closest_reference;
      // The closest commands: at least as close to the previous ones as the reference's.
      const double fast_distance = command_distance(step_fast.controls, previous);
      const double reference_distance = command_distance(step_reference.controls, previous);
      bool same_modes = true;
      for (std::size_t i = 0; i < previous.size(); ++i) {
        same_modes = same_modes && step_fast.controls[i].mode == previous[i].mode &&
                     step_reference.controls[i].mode == previous[i].mode;
      }
      if (same_modes) {
        disagreements.check(
            fast_distance <= reference_distance + 1e-6 * scene.fingers.max_normal_force,
            text("step closest commands", step_fast.controls) + " fast distance " +
                std::to_string(fast_distance) + " glpk " + std::to_string(reference_distance));
      }
    }
  }
  EXPECT_EQ(disagreements.count(), 0) << "of " << disagreements.checks() << " checks";
  EXPECT_LE(conservative_misses, cases / 50) << "steps GLPK accepts and the fast path misses";
  EXPECT_EQ(fast.reference_fallbacks(), 0);
  RecordProperty("checks", disagreements.checks());
}

INSTANTIATE_TEST_SUITE_P(Scenes, CrossCheck, ::testing::Range(0, 4));

// A step turned down for z is labelled a pinch-ceiling refusal exactly when some controls
// without the ceilings reach z_min (the label's search stops at the first that do): the largest
// z without ceilings, evaluate_auto()'s, tells. Random cases over the cross-check scenes, with
// z_min 0.1, 0.5 or 2.
TEST(StepOutcomes, APinchCeilingRefusalIsOneThatControlsWithoutCeilingsWouldPass) {
  int ceiling = 0;
  int other = 0;
  for (const Scene& scene : cross_check_scenes()) {
    const Body body(scene.object);
    StabilityEvaluator evaluator(scene, body);
    StabilityEvaluator largest(scene, body);
    RandomCases random(scene, body, 77);
    for (int n = 0; n < 1500; ++n) {
      const Pose pose = random.pose();
      const Eigen::Vector3d step = random.step(pose);
      const auto fingers = random.fingers();
      const double z_min = random.z_min();
      const StabilityResult result = evaluator.evaluate_step(pose, step, fingers, z_min);
      const StepOutcome outcome = result.outcome;
      if (outcome != StepOutcome::kPinchCeiling && outcome != StepOutcome::kBelowZMin &&
          outcome != StepOutcome::kNoEquilibrium) {
        continue;
      }
      const double unbounded = largest.evaluate_auto(pose, step, fingers).z;
      if (std::abs(unbounded - z_min) < 1e-6 * std::max(1.0, z_min)) continue;  // a tie
      EXPECT_EQ(outcome == StepOutcome::kPinchCeiling, unbounded >= z_min)
          << "case " << n << ": z without ceilings " << unbounded << ", z_min " << z_min;
      ++(outcome == StepOutcome::kPinchCeiling ? ceiling : other);
    }
  }
  EXPECT_GT(ceiling, 5);
  EXPECT_GT(other, 50);
}

}  // namespace
}  // namespace graspless::mechanics

// One evaluator of each kind per thread (the planner's bench runs trials that way).
namespace graspless::mechanics {
namespace {

struct ThreadResults {
  std::vector<double> fast;
  std::vector<double> glpk;
  std::int64_t fallbacks = 0;
};

struct StepCase {
  Pose pose;
  Eigen::Vector3d step;
  std::vector<FingerLocation> fingers;
};

// Builds both evaluators in the calling thread: GLPK keeps its environment (and every block it
// allocates for a problem object) per thread, so a problem must live and die in one thread.
ThreadResults run_cases(const Scene& scene, const Body& body, const std::vector<StepCase>& cases) {
  StabilityEvaluator fast(scene, body);
  ReferenceStabilityEvaluator glpk(scene, body);
  ThreadResults results;
  for (const StepCase& c : cases) {
    results.fast.push_back(fast.evaluate_auto(c.pose, c.step, c.fingers).z);
    results.glpk.push_back(glpk.evaluate_auto(c.pose, c.step, c.fingers).z);
  }
  results.fallbacks = fast.reference_fallbacks();
  return results;
}

TEST(ThreadSafety, GlpkKeepsItsEnvironmentPerThread) {
  // Debian's libglpk40 5.0 is built with thread-local storage for its environment; a build
  // without it would make two evaluators in two threads share (and corrupt) one environment.
  ASSERT_NE(glp_config("TLS"), nullptr);
}

TEST(ThreadSafety, EvaluatorsInTwoThreadsMatchSerialResults) {
  const Scene scene;
  const Body body(scene.object);
  RandomCases random(scene, body, 77);
  std::vector<StepCase> cases;
  for (int n = 0; n < 150; ++n) {
    StepCase c;
    c.pose = random.pose();
    c.step = random.step(c.pose);
    c.fingers = random.fingers();
    cases.push_back(std::move(c));
  }
  const ThreadResults serial = run_cases(scene, body, cases);
  ThreadResults first;
  ThreadResults second;
  std::thread a([&] { first = run_cases(scene, body, cases); });
  std::thread b([&] { second = run_cases(scene, body, cases); });
  a.join();
  b.join();
  // Same calls in the same order from fresh evaluators: bit-identical results.
  EXPECT_EQ(first.fast, serial.fast);
  EXPECT_EQ(second.fast, serial.fast);
  EXPECT_EQ(first.glpk, serial.glpk);
  EXPECT_EQ(second.glpk, serial.glpk);
  EXPECT_EQ(serial.fallbacks, 0);
}

TEST(ThreadSafety, AnEvaluatorMayBeBuiltInOneThreadAndUsedInAnother) {
  // The fast path holds no GLPK state (a GLPK problem deleted in another thread than the one
  // that made it aborts the process), so an evaluator may change threads between calls.
  const Scene scene;
  const Body body(scene.object);
  auto evaluator = std::make_unique<StabilityEvaluator>(scene, body);
  const std::vector<FingerLocation> pinch{{0, 0, -2}, {1, 0, -2}};
  double z = kInfeasibleZ;
  std::thread worker([&] { z = evaluator->evaluate_auto(Pose{}, {0, 1, 0}, pinch).z; });
  worker.join();
  EXPECT_NEAR(z, 12.426, 1e-3 * 12.426);
  evaluator.reset();
}

// max x + y  s.t.  x + 2y + s1 = b0,  3x + y + s2 = 6, every variable in [0, upper].
void load_production_problem(DenseSimplex& lp, double b0, double upper = DenseSimplex::kInfinity) {
  lp.reset(2, 4);
  lp.set_coefficient(0, 0, 1);
  lp.set_coefficient(0, 1, 2);
  lp.set_coefficient(0, 2, 1);
  lp.set_coefficient(1, 0, 3);
  lp.set_coefficient(1, 1, 1);
  lp.set_coefficient(1, 3, 1);
  lp.set_rhs(0, b0);
  lp.set_rhs(1, 6);
  for (int j = 0; j < 4; ++j) lp.set_bounds(j, 0, upper);
  lp.set_objective(0, 1);
  lp.set_objective(1, 1);
}

// The dense simplex on small LPs whose answers are known by hand.
TEST(DenseSimplex, SolvesAProductionProblemWithDuals) {
  // b0 = 4: optimum (1.6, 1.2), duals (0.4, 0.2).
  DenseSimplex lp;
  load_production_problem(lp, 4);
  ASSERT_EQ(lp.maximize(), DenseSimplex::Status::kOptimal);
  EXPECT_NEAR(lp.objective_value(), 2.8, 1e-12);
  EXPECT_NEAR(lp.value(0), 1.6, 1e-12);
  EXPECT_NEAR(lp.value(1), 1.2, 1e-12);
  EXPECT_NEAR(lp.row_dual(0), 0.4, 1e-12);
  EXPECT_NEAR(lp.row_dual(1), 0.2, 1e-12);
}

TEST(DenseSimplex, ReportsInfeasibilityWithItsCertificate) {
  // x + y = -1 with x, y >= 0: infeasibility 1, and raising the rhs by 1 removes it.
  DenseSimplex lp;
  lp.reset(1, 2);
  lp.set_coefficient(0, 0, 1);
  lp.set_coefficient(0, 1, 1);
  lp.set_rhs(0, -1);
  ASSERT_EQ(lp.find_feasible_basis(), DenseSimplex::Status::kInfeasible);
  EXPECT_NEAR(lp.infeasibility(), 1.0, 1e-12);
  EXPECT_NEAR(lp.row_dual(0), 1.0, 1e-12);  // d(-infeasibility)/d rhs
}

TEST(DenseSimplex, ReportsUnboundedness) {
  DenseSimplex lp;  // max x  s.t.  x - y = 0
  lp.reset(1, 2);
  lp.set_coefficient(0, 0, 1);
  lp.set_coefficient(0, 1, -1);
  lp.set_objective(0, 1);
  EXPECT_EQ(lp.maximize(), DenseSimplex::Status::kUnbounded);
}

TEST(DenseSimplex, HonoursUpperAndMissingLowerBounds) {
  // max x - y  s.t.  x + y = 3,  0 <= x <= 2,  y in (-inf, 4]: x at its upper bound, then y.
  DenseSimplex lp;
  lp.reset(1, 2);
  lp.set_coefficient(0, 0, 1);
  lp.set_coefficient(0, 1, 1);
  lp.set_rhs(0, 3);
  lp.set_bounds(0, 0, 2);
  lp.set_bounds(1, -DenseSimplex::kInfinity, 4);
  lp.set_objective(0, 1);
  lp.set_objective(1, -1);
  ASSERT_EQ(lp.maximize(), DenseSimplex::Status::kOptimal);
  EXPECT_NEAR(lp.value(0), 2.0, 1e-12);
  EXPECT_NEAR(lp.value(1), 1.0, 1e-12);
}

TEST(DenseSimplex, ReplacesAColumnAndRestoresASnapshot) {
  // max r  s.t.  x1 + r a1 = 1,  x2 + r a2 = 1,  x >= 0, r in [0, 10]: r = 1 / max(a).
  DenseSimplex lp;
  lp.reset(2, 3);
  lp.set_coefficient(0, 1, 1);
  lp.set_coefficient(1, 2, 1);
  lp.set_rhs(0, 1);
  lp.set_rhs(1, 1);
  lp.set_bounds(0, 0, 10);
  lp.set_objective(0, 1);
  ASSERT_EQ(lp.find_feasible_basis(), DenseSimplex::Status::kOptimal);
  DenseSimplex::Snapshot at_zero;
  lp.save(at_zero);
  const std::vector<double> first{2.0, 1.0};
  ASSERT_TRUE(lp.replace_column(0, first));
  ASSERT_EQ(lp.maximize(), DenseSimplex::Status::kOptimal);
  EXPECT_NEAR(lp.value(0), 0.5, 1e-12);
  // r is basic now: replacing its column pivots it back in; the basis stays feasible here.
  const std::vector<double> second{4.0, 1.0};
  ASSERT_TRUE(lp.replace_column(0, second));
  EXPECT_TRUE(lp.primal_feasible());
  ASSERT_EQ(lp.maximize(), DenseSimplex::Status::kOptimal);
  EXPECT_NEAR(lp.value(0), 0.25, 1e-12);
  lp.restore(at_zero);
  const std::vector<double> third{0.5, 0.25};
  ASSERT_TRUE(lp.replace_column(0, third));
  ASSERT_EQ(lp.maximize(), DenseSimplex::Status::kOptimal);
  EXPECT_NEAR(lp.value(0), 2.0, 1e-12);
}

// A right-hand side changed in a solved basis moves the basic values as a fresh load would; a
// snapshot restores its own problem even after the simplex was reset to another shape.
TEST(DenseSimplex, ShiftsARightHandSideAndRestoresAcrossShapes) {
  const auto load = [](DenseSimplex& lp, double b0) { load_production_problem(lp, b0, 10.0); };
  DenseSimplex lp;
  load(lp, 4);
  ASSERT_EQ(lp.maximize(), DenseSimplex::Status::kOptimal);
  DenseSimplex::Snapshot solved;
  lp.save(solved);
  lp.shift_rhs(0, 5);
  ASSERT_TRUE(lp.primal_feasible());
  ASSERT_EQ(lp.maximize(), DenseSimplex::Status::kOptimal);
  DenseSimplex fresh;
  load(fresh, 5);
  ASSERT_EQ(fresh.maximize(), DenseSimplex::Status::kOptimal);
  EXPECT_NEAR(lp.objective_value(), fresh.objective_value(), 1e-12);
  EXPECT_NEAR(lp.value(0), fresh.value(0), 1e-12);
  EXPECT_NEAR(lp.value(1), fresh.value(1), 1e-12);
  lp.reset(3, 5);
  lp.restore(solved);
  EXPECT_NEAR(lp.objective_value(), 2.8, 1e-12);
  EXPECT_NEAR(lp.row_dual(0), 0.4, 1e-12);
  lp.shift_rhs(0, 5);
  ASSERT_EQ(lp.maximize(), DenseSimplex::Status::kOptimal);
  EXPECT_NEAR(lp.objective_value(), fresh.objective_value(), 1e-12);
}

TEST(DenseSimplex, TellsAColumnHeldBackByItsUpperBound) {
  // max x  s.t.  x + s = 4, x in [0, bound]: at bound 3 x stops there, nonbasic; at 5 the row
  // stops it at 4 and x is basic.
  const auto solve = [](double bound) {
    DenseSimplex lp;
    lp.reset(1, 2);
    lp.set_coefficient(0, 0, 1);
    lp.set_coefficient(0, 1, 1);
    lp.set_rhs(0, 4);
    lp.set_bounds(0, 0, bound);
    lp.set_bounds(1, 0, 10);
    lp.set_objective(0, 1);
    EXPECT_EQ(lp.maximize(), DenseSimplex::Status::kOptimal);
    return lp;
  };
  const DenseSimplex held = solve(3.0);
  EXPECT_NEAR(held.value(0), 3.0, 1e-12);
  EXPECT_TRUE(held.nonbasic_at_upper(0));
  EXPECT_FALSE(held.nonbasic_at_upper(1));  // basic
  const DenseSimplex free = solve(5.0);
  EXPECT_NEAR(free.value(0), 4.0, 1e-12);
  EXPECT_FALSE(free.nonbasic_at_upper(0));
  EXPECT_FALSE(free.nonbasic_at_upper(1));  // nonbasic at its lower bound
}

// The corners are solved with r capped at the smallest z so far. Over random placements and
// steps: z is the GLPK reference's, every corner that reached its cap (in its own solve, or
// shown where the previous solve ended) is left out of the record, and every corner recorded
// has the z and supergradient of that corner solved on its own.
TEST(CornerSolver, CornersThatCannotLowerTheSmallestStopAtItExactly) {
  const Scene scene;
  const Body body(scene.object);
  const ContactModel model(scene, body);
  CornerSolver capped(model);
  CornerSolver alone(model);
  ReferenceStabilityEvaluator reference(scene, body);
  std::mt19937 random(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_int_distribution<int> face(0, 3);  // the side faces
  int left_out = 0;
  int solved = 0;
  for (int n = 0; n < 200; ++n) {
    const std::vector<FingerLocation> fingers{{face(random), 2.0 * unit(random), -3.0},
                                              {face(random), 2.0 * unit(random), -3.0}};
    const Eigen::Vector3d step(unit(random), unit(random), 0.05 * unit(random));
    std::vector<Generator> generators;
    model.build_generators(Pose{}, step, fingers, generators);
    const std::vector<FingerControl> controls(2, FingerControl{});
    capped.load_step(generators, 2);
    capped.set_controls(controls);
    const CornerEvaluation e = capped.evaluate(-1.0);
    const double expected = reference.evaluate_fixed(Pose{}, step, fingers, controls);
    if (e.outcome != CornerEvaluation::Outcome::kSolved) {
      EXPECT_EQ(expected, kInfeasibleZ) << "case " << n;
      continue;
    }
    ++solved;
    ASSERT_TRUE(e.complete);
    EXPECT_NEAR(e.z, expected, 1e-7 * std::max(1.0, expected)) << "case " << n;
    left_out += kCorners - static_cast<int>(e.corners.size());
    alone.load_step(generators, 2);
    alone.set_controls(controls);
    for (std::size_t k = 0; k < e.corners.size(); ++k) {
      std::vector<double> only(kCorners, DenseSimplex::kInfinity);
      only[static_cast<std::size_t>(e.corners[k])] = -DenseSimplex::kInfinity;
      const CornerEvaluation& single = alone.evaluate(-1.0, only);
      ASSERT_EQ(single.corners.size(), 1u);
      EXPECT_NEAR(e.corner_z[k], single.corner_z[0], 1e-9) << "case " << n;
      for (std::size_t i = 0; i < 2; ++i) {
        EXPECT_NEAR(e.slopes[k * 2 + i], single.slopes[i], 1e-9) << "case " << n;
      }
    }
  }
  EXPECT_GT(solved, 20);
  EXPECT_GT(left_out, solved);  // the cap ends most corners' solves
  // Some corners were shown to reach the cap where the previous solve ended, without a solve:
  // z above matches GLPK, so none of them was below it.
  EXPECT_GT(capped.certified_at_cap(), solved);
}

// Random pinches: two fingers on random side faces, the first force-controlled at 5 to 45 N.
class SidePinches {
 public:
  explicit SidePinches(unsigned seed) : random_(seed) {}
  std::vector<FingerLocation> fingers() {
    return {{face_(random_), 2.0 * unit(), -3.0}, {face_(random_), 2.0 * unit(), -3.0}};
  }
  std::vector<FingerControl> controls() { return {{F, 25.0 + 20.0 * unit()}, {}}; }
  double unit() { return unit_(random_); }

 private:
  std::mt19937 random_;
  std::uniform_real_distribution<double> unit_{-1.0, 1.0};
  std::uniform_int_distribution<int> face_{0, 3};  // the side faces
};

// every_corner_reaches(cap) shows most corners at a basis it is at, by how the basic values move
// with the disturbance, without a search. Along random moves (one solver, so its warm starts are
// exercised too), with caps just above and below each step's exact z and far from it, it answers
// as the exact z does wherever the two are more than rounding apart.
TEST(CornerSolver, EveryCornerReachingTheCapAgreesWithTheExactZ) {
  const Scene scene;
  const Body body(scene.object);
  const ContactModel model(scene, body);
  CornerSolver shown(model);
  CornerSolver exact(model);
  SidePinches random(17);
  std::vector<Generator> generators;
  int reached = 0;
  int missed = 0;
  for (int move = 0; move < 40; ++move) {
    const std::vector<FingerLocation> fingers = random.fingers();
    const std::vector<FingerControl> controls = random.controls();
    const Eigen::Vector3d step(0.1 * random.unit(), 0.1 * random.unit(), 0.01 * random.unit());
    Pose pose{0, 0, random.unit()};
    for (int i = 0; i < 10; ++i, pose = pose_plus(pose, step)) {
      model.build_generators(pose, step, fingers, generators);
      exact.load_step(generators, 2);
      exact.set_controls(controls);
      const CornerEvaluation& e = exact.evaluate(-1.0);
      if (e.outcome != CornerEvaluation::Outcome::kSolved || e.z <= 0.0 || e.z >= kZCap) continue;
      for (const double cap : {e.z * (1.0 - 1e-6), e.z * (1.0 + 1e-6), 0.5 * e.z, 2.0 * e.z}) {
        if (cap >= kZCap) continue;
        shown.load_step(generators, 2);
        shown.set_controls(controls);
        const bool answer = shown.every_corner_reaches(cap);
        EXPECT_EQ(answer, e.z >= cap)
            << "move " << move << " step " << i << " z " << e.z << " cap " << cap;
        ++(answer ? reached : missed);
      }
    }
  }
  EXPECT_GT(reached, 100);
  EXPECT_GT(missed, 100);
  // Most corners needed no search: 16 per call that reached the cap at most.
  EXPECT_GT(shown.shown_at_basis(), 8 * reached);
}

// maximize() with `enough` stops at the first commands whose z reaches it: that z is at least
// `enough` and at most the largest, and where the largest is below `enough` the search is the
// full one. Random pinches with one force finger, from a weak start (0.1 Nmax).
TEST(CommandSearch, EnoughStopsAtTheFirstCommandsReachingIt) {
  const Scene scene;
  const Body body(scene.object);
  const ContactModel model(scene, body);
  CornerSolver corners(model);
  CommandSearch search(scene.fingers.max_normal_force);
  std::mt19937 random(23);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<Generator> generators;
  const std::vector<ControlMode> modes{F, P};
  const std::vector<double> start{0.1 * scene.fingers.max_normal_force, 0.0};
  int stopped_early = 0;
  int solved = 0;
  for (int n = 0; n < 600; ++n) {
    const std::vector<FingerLocation> fingers{{1, 2.0 * unit(random), -3.0},
                                              {3, 2.0 * unit(random), -3.0}};
    const Eigen::Vector3d step(unit(random), unit(random), 0.05 * unit(random));
    model.build_generators(Pose{}, step, fingers, generators);
    corners.load_step(generators, 2);
    const std::int64_t before = search.evaluations();
    const CommandChoice full = search.maximize(corners, modes, start, -kZCap);
    const std::int64_t full_evaluations = search.evaluations() - before;
    if (full.outcome != CommandChoice::Outcome::kFound || full.z <= 0.0) continue;
    ++solved;
    // The full search ends within its gap tolerance (1e-8, relative) of the optimum.
    const double tolerance = 1e-8 * std::max(1.0, full.z);
    const std::int64_t before_half = search.evaluations();
    const CommandChoice half = search.maximize(corners, modes, start, -kZCap, {}, 0.5 * full.z);
    ASSERT_EQ(half.outcome, CommandChoice::Outcome::kFound) << "case " << n;
    EXPECT_GE(half.z, 0.5 * full.z) << "case " << n;
    EXPECT_LE(half.z, full.z + tolerance) << "case " << n;
    EXPECT_LE(search.evaluations() - before_half, full_evaluations) << "case " << n;
    if (half.z < full.z * (1.0 - 1e-6)) ++stopped_early;
    const CommandChoice above =
        search.maximize(corners, modes, start, -kZCap, {}, 2.0 * full.z + 1.0);
    ASSERT_EQ(above.outcome, CommandChoice::Outcome::kFound) << "case " << n;
    EXPECT_NEAR(above.z, full.z, tolerance) << "case " << n;
  }
  EXPECT_GT(solved, 100);
  EXPECT_GT(stopped_early, 20);
}

// Along a move the corner solver starts each phase 1 from the last feasible basis. With the
// commands and modes changing on the way (some steps without an equilibrium), every step's
// outcome and z are those of a solver built for that step alone.
TEST(CornerSolver, WarmStartsAlongAMoveMatchColdSolves) {
  const Scene scene;
  const Body body(scene.object);
  const ContactModel model(scene, body);
  CornerSolver warm(model);
  const std::vector<FingerLocation> fingers{{4, 0, 0}, {1, 1.0, -3}, {3, -1.0, -3}};
  const std::array<std::vector<FingerControl>, 4> controls{{
      {{F, 10.0}, {}, {}},
      {{F, 12.0}, {}, {}},
      {{F, 45.0}, {}, {}},
      {{F, 6.0}, {F, 30.0}, {}},
  }};
  const Eigen::Vector3d step{0.1, 0.02, 0.004};
  Pose pose{10, 10, 0.3};
  std::vector<Generator> generators;
  int feasible = 0;
  int infeasible = 0;
  for (int i = 0; i < 40; ++i) {
    model.build_generators(pose, step, fingers, generators);
    const auto& at = controls[static_cast<std::size_t>(i / 3) % controls.size()];
    CornerSolver cold(model);
    for (CornerSolver* solver : {&warm, &cold}) {
      solver->load_step(generators, 3);
      solver->set_controls(at);
    }
    const CornerEvaluation w = warm.evaluate(-1.0);
    const CornerEvaluation c = cold.evaluate(-1.0);
    ASSERT_EQ(w.outcome, c.outcome) << "step " << i;
    if (c.outcome == CornerEvaluation::Outcome::kSolved) {
      ++feasible;
      EXPECT_TRUE(w.complete);
      EXPECT_NEAR(w.z, c.z, 1e-9 * std::max(1.0, c.z)) << "step " << i;
    } else {
      ++infeasible;
    }
    pose = pose_plus(pose, step);
  }
  EXPECT_GT(feasible, 10);
  EXPECT_GT(infeasible, 0);
  EXPECT_GT(warm.warm_starts(), feasible / 2);
}

// Two side fingers with horizontal friction, one of them force-controlled, make a balance with as
// many unknowns as equations: the spread is answered by one linear solve. Over random placements
// and steps (with and without free sliding loads, some without an equilibrium), that answer is
// the LPs' in every field, and most spreads were answered that way.
TEST(ForceSpreadSolver, ADeterminateBalanceSolvedDirectlyMatchesItsLps) {
  const Scene scene;
  const Body body(scene.object);
  const ContactModel model(scene, body);
  ForceSpreadSolver direct(model);
  ForceSpreadSolver lps(model, /*solve_points=*/false);
  SidePinches random(5);
  std::vector<Generator> generators;
  int solved = 0;
  int without_equilibrium = 0;
  int nonnegative = 0;
  for (int n = 0; n < 900; ++n) {
    const std::vector<FingerLocation> fingers = random.fingers();
    const std::vector<FingerControl> controls = random.controls();
    const Eigen::Vector3d step(random.unit(), random.unit(), 0.05 * random.unit());
    model.build_generators(Pose{}, step, fingers, generators,
                           ContactModel::FingerFriction::kHorizontal);
    SpreadModel spread;
    spread.free_sliding_loads = n % 3 != 0;
    const ForceSpread a = direct.solve(generators, controls, spread, -kZCap);
    const ForceSpread b = lps.solve(generators, controls, spread, -kZCap);
    ASSERT_EQ(a.outcome, b.outcome) << "case " << n;
    if (b.outcome != ForceSpread::Outcome::kSolved) {
      ++without_equilibrium;
      continue;
    }
    ++solved;
    // A point without pulling loads and with a margin >= 0 (each position finger's force within
    // [0, Nmax]) is an undisturbed equilibrium of the same generators as the corner LPs take
    // them (the vertical-friction rule's LP): that LP has it.
    if (a.nonnegative_point && a.margin >= 0.0) {
      ++nonnegative;
      CornerSolver planar(model);
      planar.load_step(generators, 2);
      planar.set_controls(controls);
      EXPECT_EQ(planar.undisturbed(), CornerEvaluation::Outcome::kSolved) << "case " << n;
    }
    EXPECT_NEAR(a.margin, b.margin, 1e-9 * std::max(1.0, std::abs(b.margin))) << "case " << n;
    EXPECT_EQ(a.binding_finger, b.binding_finger) << "case " << n;
    ASSERT_EQ(a.lowest_support.has_value(), b.lowest_support.has_value()) << "case " << n;
    if (b.lowest_support) {
      EXPECT_NEAR(*a.lowest_support, *b.lowest_support, 1e-9) << "case " << n;
    }
    for (std::size_t i = 0; i < fingers.size(); ++i) {
      EXPECT_NEAR(a.lowest[i], b.lowest[i], 1e-9) << "case " << n;
      EXPECT_NEAR(a.highest[i], b.highest[i], 1e-9) << "case " << n;
    }
  }
  EXPECT_GT(solved, 150);
  EXPECT_GT(without_equilibrium, 150);
  EXPECT_GT(nonnegative, 50);
  EXPECT_EQ(lps.point_solves(), 0);
  EXPECT_GT(direct.point_solves(), 600);
  EXPECT_LT(direct.solves(), lps.solves() / 4);
}

// n values drawn uniformly from [-1, 1].
std::vector<double> random_values(std::size_t n, std::mt19937& generator) {
  std::uniform_real_distribution<double> coefficient(-1.0, 1.0);
  std::vector<double> values(n);
  for (double& v : values) v = coefficient(generator);
  return values;
}

// max cost^T x s.t. matrix x = rhs (row-major, `columns` wide), 0 <= x <= upper.
void load_boxed_lp(DenseSimplex& lp, int columns, const std::vector<double>& matrix,
                   const std::vector<double>& rhs, const std::vector<double>& cost, double upper) {
  const auto rows = static_cast<int>(rhs.size());
  lp.reset(rows, columns);
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < columns; ++j) {
      lp.set_coefficient(i, j, matrix[static_cast<std::size_t>(i * columns + j)]);
    }
    lp.set_rhs(i, rhs[static_cast<std::size_t>(i)]);
  }
  for (int j = 0; j < columns; ++j) lp.set_bounds(j, 0.0, upper);
  lp.set_objective(cost);
}

// A mirror column (the negation of another, as the force spread's sliding loads use) installed
// into a solved basis gives the optimum of the same LP loaded and solved from scratch, whether
// the mirror was basic or not.
TEST(DenseSimplex, ReplacesAColumnWithTheNegationOfAnother) {
  constexpr int kRows = 3;
  constexpr int kColumns = 6;
  std::mt19937 generator(7);
  std::uniform_real_distribution<double> coefficient(-1.0, 1.0);
  std::uniform_real_distribution<double> start(0.0, 5.0);
  int compared = 0;
  int basic_mirrors = 0;
  for (int trial = 0; trial < 40; ++trial) {
    std::vector<double> matrix = random_values(kRows * kColumns, generator);
    const std::vector<double> cost = random_values(kColumns, generator);
    // Feasible for any columns 0 and 1: a point with both at zero.
    std::vector<double> rhs(kRows, 0.0);
    for (int j = 2; j < kColumns; ++j) {
      const double x = start(generator);
      for (int i = 0; i < kRows; ++i)
        rhs[static_cast<std::size_t>(i)] += matrix[i * kColumns + j] * x;
    }
    DenseSimplex lp;
    load_boxed_lp(lp, kColumns, matrix, rhs, cost, 5.0);
    ASSERT_EQ(lp.maximize(), DenseSimplex::Status::kOptimal);
    std::vector<double> replacement(kRows);
    for (double& a : replacement) a = coefficient(generator);
    for (int i = 0; i < kRows; ++i) {
      matrix[i * kColumns] = replacement[static_cast<std::size_t>(i)];
      matrix[i * kColumns + 1] = -replacement[static_cast<std::size_t>(i)];
    }
    ASSERT_TRUE(lp.replace_column(0, replacement));
    const bool mirror_basic = lp.value(1) > 1e-9 && lp.value(1) < 5.0 - 1e-9;
    if (!lp.replace_column_with_negation(1, 0) || !lp.primal_feasible()) continue;
    ASSERT_EQ(lp.maximize(), DenseSimplex::Status::kOptimal);
    DenseSimplex fresh;
    load_boxed_lp(fresh, kColumns, matrix, rhs, cost, 5.0);
    ASSERT_EQ(fresh.maximize(), DenseSimplex::Status::kOptimal);
    EXPECT_NEAR(lp.objective_value(), fresh.objective_value(), 1e-9) << "trial " << trial;
    ++compared;
    basic_mirrors += mirror_basic ? 1 : 0;
  }
  EXPECT_GE(compared, 10);
  EXPECT_GE(basic_mirrors, 1);
}

// restore_feasibility() from a basis that a right-hand side change left outside its bounds:
// when it reports a feasible basis, the basis keeps every bound and its point satisfies the
// equations (the objective then finds the optimum a fresh solve finds); when it reports none, a
// fresh phase 1 finds none either. Over random LPs each answer occurs; the search, without costs
// to steer it, may also cycle, which its step limit ends without an answer.
TEST(DenseSimplex, RestoresFeasibilityFromABasisOutsideItsBounds) {
  constexpr int kRows = 4;
  constexpr int kColumns = 8;
  std::mt19937 generator(13);
  std::uniform_real_distribution<double> coefficient(-1.0, 1.0);
  int restored = 0;
  int infeasible = 0;
  int undecided = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<double> matrix = random_values(kRows * kColumns, generator);
    const std::vector<double> cost = random_values(kColumns, generator);
    std::vector<double> rhs(kRows, 0.0);  // feasible: every column at 1
    for (int i = 0; i < kRows; ++i) {
      for (int j = 0; j < kColumns; ++j)
        rhs[static_cast<std::size_t>(i)] += matrix[i * kColumns + j];
    }
    DenseSimplex lp;
    load_boxed_lp(lp, kColumns, matrix, rhs, cost, 2.0);
    ASSERT_EQ(lp.maximize(), DenseSimplex::Status::kOptimal);
    const int row = trial % kRows;
    rhs[static_cast<std::size_t>(row)] += 3.0 * coefficient(generator);
    lp.shift_rhs(row, rhs[static_cast<std::size_t>(row)]);
    DenseSimplex fresh;
    load_boxed_lp(fresh, kColumns, matrix, rhs, cost, 2.0);
    const DenseSimplex::Status expected = fresh.maximize();
    const DenseSimplex::Status status = lp.restore_feasibility(-1, 50);
    if (status == DenseSimplex::Status::kIterationLimit) {  // the search can cycle: no answer
      ++undecided;
      continue;
    }
    if (status == DenseSimplex::Status::kInfeasible) {
      EXPECT_EQ(expected, DenseSimplex::Status::kInfeasible) << "trial " << trial;
      ++infeasible;
      continue;
    }
    ASSERT_EQ(status, DenseSimplex::Status::kOptimal) << "trial " << trial;
    ASSERT_TRUE(lp.primal_feasible()) << "trial " << trial;
    for (int i = 0; i < kRows; ++i) {
      double lhs = 0.0;
      for (int j = 0; j < kColumns; ++j) lhs += matrix[i * kColumns + j] * lp.value(j);
      EXPECT_NEAR(lhs, rhs[static_cast<std::size_t>(i)], 1e-9) << "trial " << trial;
    }
    ASSERT_EQ(expected, DenseSimplex::Status::kOptimal) << "trial " << trial;
    lp.set_objective(cost);
    ASSERT_EQ(lp.maximize(), DenseSimplex::Status::kOptimal);
    EXPECT_NEAR(lp.objective_value(), fresh.objective_value(), 1e-9) << "trial " << trial;
    ++restored;
  }
  EXPECT_GT(restored, 200);
  EXPECT_GT(infeasible, 20);
  EXPECT_LT(undecided, 30);
}

}  // namespace
}  // namespace graspless::mechanics
