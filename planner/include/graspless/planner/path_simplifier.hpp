#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

#include "graspless/model/collision.hpp"
#include "graspless/model/plan.hpp"
#include "graspless/planner/move_checker.hpp"
#include "graspless/planner/random.hpp"

namespace graspless::planner {

// Effort limits. Shortcuts are drawn at random; simplification ends after `max_attempts` draws,
// after `max_failures` draws in a row that improved nothing, or when its step checks exceed
// `step_budget` times the Delta-steps of the path it was given, whichever comes first. The
// budget grows with that path because a longer, more winding path has more to shorten: counted
// against the straight line from start to goal, the paper profile's paths (about 4.6 times
// that line on Plan B) ran out of checks with most of their detours left.
// All three count work, not time, so the result does not depend on the machine.
struct SimplifyOptions {
  int max_attempts = 200;
  int max_failures = 40;
  double step_budget = 3.0;
  // A shortcut's far end is drawn within this share of the path's waypoints of its near end
  // (but at least a few), so that most draws are short and cheap and some reach far.
  double range_ratio = 1.0;
  // Where a shortcut joins the path, force commands may jump by this much (in force units)
  // before the steps after the junction are checked again from the shortcut's commands.
  double command_tolerance = 0.0;
};

struct SimplifyReport {
  std::int64_t step_checks = 0;
  int shortcuts = 0;         // accepted shortcuts
  int regrasps_removed = 0;  // regrasps dropped where one finger set covers both neighbours
};

// Shortens a path as a motion planner's path simplifier does: random shortcuts between two of its
// poses, each a new straight move with one finger set of the path that every step check accepts,
// and regrasps dropped where one finger set can carry the moves on both sides. A change is kept
// only when the path gets no longer and has no more regrasps, and one of the two strictly
// improves. The result keeps the plan format: moves of single Delta-steps, regrasps that keep the
// pose. `params` gives the metric d and Delta; `random` is the run's generator, so the same seed
// gives the same path.
//
// A move waypoint of `path` may lack its z when its step check only showed z >= z_min
// (mechanics::StepZ::kAtLeastZMin); `move_steps` then holds, per waypoint, the step vector that
// check used (MoveResult::step), and the z of such a step is computed if it stays in the path
// (std::invalid_argument when a move lacks its z and `move_steps` does not cover the path). Every
// move of the result has its z, unless `path` does not start with its start waypoint or has no
// moves: it is then returned as it is.
std::vector<Waypoint> simplify_path(std::span<const Waypoint> path, MoveChecker& mover,
                                    const CollisionChecker& collision, Random& random,
                                    const PlannerParams& params,
                                    const SimplifyOptions& options = {},
                                    SimplifyReport* report = nullptr,
                                    std::span<const Eigen::Vector3d> move_steps = {});

}  // namespace graspless::planner
