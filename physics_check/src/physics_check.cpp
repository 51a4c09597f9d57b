#include "graspless/physics_check/physics_check.hpp"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

#include "checked_trace.hpp"
#include "graspless/model/thread_cpu_time.hpp"
#include "graspless/planner/plan_checker.hpp"

namespace graspless::physics_check {
namespace {

using motion::SegmentKind;

// A ban covers steps this share of Delta from the failing one: the neighbouring steps of the
// same move and any other path crossing that spot with those fingers.
constexpr double kBanRadiusShare = 0.5;
// A model failure (the step check accepted what physics did otherwise) bans the failing step's
// direction in the object's frame with those fingers everywhere, within this angle.
constexpr double kModelDirectionTolerance = 10.0 * kPi / 180.0;

const Waypoint& waypoint(const Plan& plan, int index) {
  return plan.path[static_cast<std::size_t>(index)];
}

planner::StepBan step_ban(const Plan& plan, int move, double radius) {
  return {waypoint(plan, move - 1).pose, waypoint(plan, move).pose,
          locations_of(waypoint(plan, move)), radius, std::nullopt};
}

int last_move(const Plan& plan) {
  for (int w = static_cast<int>(plan.path.size()) - 1; w >= 1; --w) {
    if (waypoint(plan, w).action == WaypointAction::kMove) return w;
  }
  return -1;
}

// The fingers being placed at a rest waypoint: those of the move that leaves it.
std::vector<FingerLocation> fingers_placed_at(const Plan& plan, int rest) {
  const int next = std::min(rest + 1, static_cast<int>(plan.path.size()) - 1);
  return locations_of(waypoint(plan, next));
}

const validate::Check* check_named(const validate::Validation& validation,
                                   const std::string& name) {
  for (const validate::Check& check : validation.checks) {
    if (check.name == name && !check.passed) return &check;
  }
  return nullptr;
}

}  // namespace

std::vector<planner::StepBan> bans_for_failure(const Plan& plan, const motion::Trace& trace,
                                               const validate::Validation& validation) {
  if (validation.passed || !validation.diagnosis || plan.path.size() < 2) return {};
  const validate::Diagnosis& diagnosis = *validation.diagnosis;
  const double radius = kBanRadiusShare * plan.scene.planner.step;
  const auto segment_index = static_cast<std::size_t>(diagnosis.segment);
  if (segment_index >= trace.segments.size()) return {};
  const motion::Segment& segment = trace.segments[segment_index];
  std::vector<planner::StepBan> bans;
  switch (segment.kind) {
    case SegmentKind::kMove: {
      const int failed = diagnosis.waypoint >= 1 ? diagnosis.waypoint : segment.last_waypoint;
      for (int move = std::max(segment.first_waypoint, 1); move <= failed; ++move) {
        bans.push_back(step_ban(plan, move, radius));
      }
      if (diagnosis.classification == validate::FailureClass::kModel) {
        bans.back().direction_tolerance = kModelDirectionTolerance;
      }
      break;
    }
    case SegmentKind::kSettle:
    case SegmentKind::kRegrasp: {
      const int rest = segment.first_waypoint;
      bans.push_back({waypoint(plan, rest).pose, std::nullopt, fingers_placed_at(plan, rest),
                      radius, std::nullopt});
      break;
    }
    case SegmentKind::kHold: {
      const int move = last_move(plan);
      if (move >= 1) bans.push_back(step_ban(plan, move, radius));
      break;
    }
  }
  return bans;
}

std::string describe_first_failure(const validate::Validation& validation) {
  if (!validation.diagnosis) return "validation failed";
  const validate::Diagnosis& d = *validation.diagnosis;
  char text[256];
  const validate::Check* check = check_named(validation, d.check);
  if (check != nullptr) {
    std::snprintf(text, sizeof text, "%s = %.4g > %.4g in segment %d (%s) at t = %.2f s",
                  d.check.c_str(), check->value, check->threshold, d.segment,
                  d.segment_kind.c_str(), d.time);
  } else {
    std::snprintf(text, sizeof text, "%s in segment %d (%s) at t = %.2f s", d.check.c_str(),
                  d.segment, d.segment_kind.c_str(), d.time);
  }
  return text;
}

PhysicsChecked plan_with_physics_check(const Scene& scene, const planner::PlannerOptions& planner,
                                       const PhysicsCheckOptions& options) {
  planner::PlanSearch search(scene, planner);
  PhysicsChecked result;
  PhysicsCheckRecord record;
  std::int64_t first_iterations = -1;
  double first_search_cpu = 0.0;
  const double cpu_start = thread_cpu_seconds();
  const auto finish = [&](Plan plan) {
    record.repair_iterations = search.iterations() - first_iterations;
    record.cpu_time_s = thread_cpu_seconds() - cpu_start - first_search_cpu;
    if (record.replays > 0) plan.physics_check = record;
    result.plan = std::move(plan);
    return std::move(result);
  };
  while (true) {
    Plan plan = search.next();
    if (first_iterations < 0) {
      first_iterations = search.iterations();
      first_search_cpu = thread_cpu_seconds() - cpu_start;
    }
    if (!plan.reached) return finish(std::move(plan));
    if (const planner::PlanCheck check = planner::check_plan(plan); !check.valid) {
      throw std::logic_error("the planned path fails check-plan at waypoint " +
                             std::to_string(check.waypoint) + ": " + check.reason);
    }
    result.trace = sim::replay_plan(plan, options.replay, options.on_replay_progress);
    CheckedTrace checked = validate_and_serialize(plan, *result.trace, options.thresholds);
    result.trace_file = std::move(checked.file);
    result.validation = std::move(checked.validation);
    ++record.replays;
    record.passed = result.validation->passed;
    record.trace_digest = result.trace_file->digest;
    PhysicsCheckReplay verdict{record.replays, record.passed, ""};
    if (!record.passed) {
      verdict.failure = describe_first_failure(*result.validation);
      record.failures.push_back(verdict.failure);
    }
    if (options.on_verdict) options.on_verdict(verdict);
    if (record.passed) return finish(std::move(plan));
    const std::vector<planner::StepBan> bans =
        bans_for_failure(plan, *result.trace, *result.validation);
    // Without a step to ban the search would only find the same plan again.
    if (record.replays >= options.max_replays || bans.empty()) {
      plan.reached = false;
      plan.reason = "physics_check_budget";
      return finish(std::move(plan));
    }
    search.reject(bans);
  }
}

}  // namespace graspless::physics_check
