#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "graspless/model/control.hpp"
#include "graspless/model/plan.hpp"
#include "graspless/model/scene.hpp"

namespace graspless::test {

// The reference problem of docs/mechanics.md: box 5 x 5 x 10, mass 1, mu 0.5 / 0.7, g 9.8, two fingers of
// radius 1 and max force 50, on a 100 x 100 field.
Scene reference_box_scene();

// A plan that starts at `start` with `fingers` and moves by `displacement` (dx, dy, dtheta) in
// straight Delta-steps (the scene's planner step in the metric d). Modes come from `modes` when
// given, else from the mode rules of docs/mechanics.md; commands and z from the stability LP. Steps the LP finds
// infeasible keep their modes, and force-controlled fingers then get `fallback_force`.
Plan straight_plan(const Scene& scene, const Pose& start, const Eigen::Vector3d& displacement,
                   const std::vector<FingerLocation>& fingers,
                   const std::optional<std::vector<ControlMode>>& modes = std::nullopt,
                   double fallback_force = 10.0);

// Appends a regrasp to `fingers` at the plan's last pose and a straight move by `displacement`.
void append_regrasp_and_move(Plan& plan, const std::vector<FingerLocation>& fingers,
                             const Eigen::Vector3d& displacement,
                             const std::optional<std::vector<ControlMode>>& modes = std::nullopt,
                             double fallback_force = 10.0);

}  // namespace graspless::test
