#include "graspless/planner/plan_checker.hpp"

#include <cmath>
#include <sstream>

#include "graspless/mechanics/stability.hpp"
#include "graspless/model/body.hpp"
#include "graspless/model/collision.hpp"
#include "graspless/planner/move_checker.hpp"

namespace graspless::planner {
namespace {

constexpr double kPoseTolerance = 1e-9;
// The planner and the checker solve the same LP, from different warm starts.
constexpr double kZTolerance = 1e-6;

std::string describe(const Pose& pose) {
  std::ostringstream text;
  text << "(" << pose.x << ", " << pose.y << ", " << pose.theta << ")";
  return text.str();
}

class Checker {
 public:
  explicit Checker(const Plan& plan)
      : plan_(plan),
        scene_(plan.scene),
        body_(scene_.object),
        collision_(scene_, body_),
        stability_(scene_, body_) {}

  PlanCheck run();

 private:
  std::string check_configuration(const Waypoint& waypoint) const;
  std::string check_controls(const Waypoint& waypoint) const;
  std::string check_move(const Waypoint& previous, const Waypoint& waypoint);
  std::string check_rules(const Waypoint& previous, const Waypoint& waypoint,
                          const Eigen::Vector3d& step);
  std::string check_regrasp(const Waypoint& previous, const Waypoint& waypoint) const;

  const Plan& plan_;
  const Scene& scene_;
  Body body_;
  CollisionChecker collision_;
  mechanics::StabilityEvaluator stability_;
};

std::string Checker::check_configuration(const Waypoint& waypoint) const {
  if (!collision_.object_inside_field(waypoint.pose)) return "the object leaves the field";
  if (!collision_.object_clear_of_obstacles(waypoint.pose)) return "the object hits an obstacle";
  for (std::size_t i = 0; i < waypoint.fingers.size(); ++i) {
    if (!body_.location_on_usable_area(waypoint.fingers[i].location, scene_.fingers)) {
      return "finger " + std::to_string(i) +
             " is not on a usable face area (bottom face, within edge_margin of an edge, or its "
             "sphere below the floor)";
    }
  }
  if (!collision_.fingers_free(waypoint.pose, locations_of(waypoint))) {
    return "a finger sphere hits the floor, an obstacle or another finger";
  }
  return {};
}

std::string Checker::check_controls(const Waypoint& waypoint) const {
  const auto locations = locations_of(waypoint);
  std::vector<ControlMode> modes;
  for (const auto& finger : waypoint.fingers) modes.push_back(finger.control.mode);
  if (!stability_.modes_admissible(locations, modes)) {
    return "the control modes break the rules (top-face fingers are force-controlled, at most one "
           "finger of a pinch is position-controlled, all others position-controlled)";
  }
  for (std::size_t i = 0; i < waypoint.fingers.size(); ++i) {
    const FingerControl& control = waypoint.fingers[i].control;
    if (control.mode == ControlMode::kForce &&
        (control.normal_force < 0.0 || control.normal_force > scene_.fingers.max_normal_force)) {
      return "finger " + std::to_string(i) + " commands a normal force outside [0, " +
             std::to_string(scene_.fingers.max_normal_force) + "]";
    }
  }
  return {};
}

std::string Checker::check_move(const Waypoint& previous, const Waypoint& waypoint) {
  if (locations_of(previous) != locations_of(waypoint)) {
    return "the fingers change during a move (only a regrasp may move them)";
  }
  const double distance = pose_distance(scene_.planner.weights, previous.pose, waypoint.pose);
  if (distance > scene_.planner.step * (1 + 1e-9)) {
    std::ostringstream text;
    text << "the step is " << distance << " long, longer than Delta = " << scene_.planner.step;
    return text.str();
  }
  if (distance == 0.0) return "a move that does not move";
  const Eigen::Vector3d step = pose_difference(previous.pose, waypoint.pose);
  const double z =
      stability_.evaluate_fixed(previous.pose, step, locations_of(waypoint), controls_of(waypoint));
  if (z < scene_.planner.step_z_min() - kZTolerance) {
    std::ostringstream text;
    text << "z = " << z << " is below " << scene_.planner.step_z_min()
         << " (the larger of z_min and planner.step_rules.min_z)";
    return text.str();
  }
  if (!waypoint.z || std::abs(*waypoint.z - z) > kZTolerance * std::max(1.0, z)) {
    std::ostringstream text;
    text << "the plan says z = " << (waypoint.z ? std::to_string(*waypoint.z) : "null")
         << " but the step's z is " << z;
    return text.str();
  }
  return check_rules(previous, waypoint, step);
}

std::string Checker::check_rules(const Waypoint& previous, const Waypoint& waypoint,
                                 const Eigen::Vector3d& step) {
  std::optional<ForceRange> range;
  const StepOutcome outcome =
      stability_.check_rules(previous.pose, step, locations_of(waypoint), controls_of(waypoint),
                             scene_.planner.step_z_min(), range);
  switch (outcome) {
    case StepOutcome::kAccepted:
      break;
    case StepOutcome::kPinchCeiling:
      return "a pinch command is above its ceiling (planner.step_rules.pinch_ceilings)";
    case StepOutcome::kVerticalFriction:
      return "the step needs vertical fingertip friction "
             "(planner.step_rules.horizontal_finger_friction)";
    case StepOutcome::kPressingDrag:
      return "the step needs the friction of a finger pressing from above: the other fingers "
             "cannot carry the drag alone (planner.step_rules.pushers_carry_the_drag)";
    case StepOutcome::kIndeterminate: {
      std::ostringstream text;
      text << "force margin " << range->margin << " is below " << scene_.planner.step_z_min()
           << " (the larger of z_min and planner.step_rules.min_z): a position finger's force "
              "is left free to come that close to zero or its limit, a force finger's command "
              "is below it, or a split of the forces tips the object "
              "(planner.step_rules.determinate_forces, determinate_support)";
      return text.str();
    }
    default:
      return std::string("the step fails ") + std::string(to_string(outcome));
  }
  if (!range) return {};
  if (!waypoint.force_margin || std::abs(*waypoint.force_margin - range->margin) >
                                    kZTolerance * std::max(1.0, std::abs(range->margin))) {
    std::ostringstream text;
    text << "the plan says force_margin = "
         << (waypoint.force_margin ? std::to_string(*waypoint.force_margin) : "null")
         << " but the step's is " << range->margin;
    return text.str();
  }
  return {};
}

std::string Checker::check_regrasp(const Waypoint& previous, const Waypoint& waypoint) const {
  if (pose_distance(scene_.planner.weights, previous.pose, waypoint.pose) > kPoseTolerance) {
    return "a regrasp moves the object (it must keep the pose)";
  }
  if (waypoint.z) return "a regrasp carries a z (it must be null)";
  return {};
}

PlanCheck Checker::run() {
  const auto fail = [](int index, std::string reason) {
    return PlanCheck{false, index, std::move(reason)};
  };
  if (plan_.path.empty()) {
    return plan_.reached ? fail(-1, "the plan says reached but its path is empty") : PlanCheck{};
  }
  const Waypoint& first = plan_.path.front();
  if (first.action != WaypointAction::kStart) return fail(0, "the path must begin with a start");
  if (pose_distance(scene_.planner.weights, first.pose, scene_.start) > kPoseTolerance) {
    return fail(0, "the start waypoint " + describe(first.pose) + " is not the scene's start " +
                       describe(scene_.start));
  }
  for (std::size_t i = 0; i < plan_.path.size(); ++i) {
    const Waypoint& waypoint = plan_.path[i];
    const int index = static_cast<int>(i);
    if (std::string why = check_configuration(waypoint); !why.empty()) return fail(index, why);
    if (std::string why = check_controls(waypoint); !why.empty()) return fail(index, why);
    if (i == 0) continue;
    const Waypoint& previous = plan_.path[i - 1];
    std::string why;
    switch (waypoint.action) {
      case WaypointAction::kStart:
        why = "a second start waypoint";
        break;
      case WaypointAction::kMove:
        why = check_move(previous, waypoint);
        break;
      case WaypointAction::kRegrasp:
        why = check_regrasp(previous, waypoint);
        break;
    }
    if (!why.empty()) return fail(index, why);
  }
  const Waypoint& last = plan_.path.back();
  if (plan_.reached &&
      pose_distance(scene_.planner.weights, last.pose, scene_.goal) > kPoseTolerance) {
    return fail(static_cast<int>(plan_.path.size()) - 1,
                "the last waypoint " + describe(last.pose) + " is not the scene's goal " +
                    describe(scene_.goal));
  }
  return {};
}

}  // namespace

PlanCheck check_plan(const Plan& plan) { return Checker(plan).run(); }

}  // namespace graspless::planner
