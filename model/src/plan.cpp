#include "graspless/model/plan.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "graspless/model/atomic_file.hpp"
#include "graspless/model/digest.hpp"
#include "graspless/model/json_reader.hpp"
#include "graspless/model/version.hpp"

namespace graspless {
namespace {

using nlohmann::json;

// Version 2 added "digest" and "graspless_version", version 3 "physics_check"; older files are
// still read (a version 1 file's digest is computed from its content).
constexpr int kPlanVersion = 3;
constexpr int kOldestPlanVersion = 1;

json finger_to_json(const PlannedFinger& finger) {
  json out = {{"face", finger.location.face},
              {"u", finger.location.u},
              {"v", finger.location.v},
              {"mode", to_string(finger.control.mode)}};
  if (finger.control.mode == ControlMode::kForce) {
    out["normal_force"] = finger.control.normal_force;
  } else {
    out["normal_force"] = nullptr;
  }
  if (finger.force_range) out["force_range"] = {(*finger.force_range)[0], (*finger.force_range)[1]};
  return out;
}

json waypoint_to_json(const Waypoint& waypoint) {
  json fingers = json::array();
  for (const auto& finger : waypoint.fingers) fingers.push_back(finger_to_json(finger));
  json out = {{"action", to_string(waypoint.action)},
              {"pose", {waypoint.pose.x, waypoint.pose.y, waypoint.pose.theta}},
              {"fingers", fingers}};
  if (waypoint.z) {
    out["z"] = *waypoint.z;
  } else {
    out["z"] = nullptr;
  }
  if (waypoint.force_margin) out["force_margin"] = *waypoint.force_margin;
  return out;
}

// Face coordinates must lie on the face: a location far outside it has no meaning and would send
// the replay's finger on an endless journey.
double read_face_coordinate(const JsonNode& node, const Face& face, int axis) {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (const Eigen::Vector2d& corner : face.outline) {
    lo = std::min(lo, corner[axis]);
    hi = std::max(hi, corner[axis]);
  }
  return node.in_range(lo, hi);
}

PlannedFinger read_finger(const JsonNode& node, const Body& body) {
  node.require_object({"face", "u", "v", "mode", "normal_force", "force_range"});
  PlannedFinger finger;
  finger.location.face = static_cast<int>(node.child("face").integer(0, body.face_count() - 1));
  const Face& face = body.face(finger.location.face);
  finger.location.u = read_face_coordinate(node.child("u"), face, 0);
  finger.location.v = read_face_coordinate(node.child("v"), face, 1);
  const std::string mode = node.child("mode").one_of({"position", "force"});
  finger.control.mode = mode == "force" ? ControlMode::kForce : ControlMode::kPosition;
  const JsonNode force = node.child("normal_force");
  if (finger.control.mode == ControlMode::kForce) {
    finger.control.normal_force = force.non_negative();
  } else if (!force.raw().is_null()) {
    force.fail("null for a position-controlled finger");
  }
  if (auto range = node.optional_child("force_range")) {
    const auto bounds = range->numbers(2);
    if (bounds[0] > bounds[1]) range->fail("[lowest, highest] with lowest <= highest");
    finger.force_range = std::array<double, 2>{bounds[0], bounds[1]};
  }
  return finger;
}

Waypoint read_waypoint(const JsonNode& node, const Body& body, const Scene& scene) {
  node.require_object({"action", "pose", "fingers", "z", "force_margin"});
  Waypoint waypoint;
  const std::string action = node.child("action").one_of({"start", "move", "regrasp"});
  waypoint.action = action == "start"  ? WaypointAction::kStart
                    : action == "move" ? WaypointAction::kMove
                                       : WaypointAction::kRegrasp;
  const JsonNode pose_node = node.child("pose");
  const auto pose = pose_node.numbers(3);
  if (pose[0] < 0.0 || pose[0] > scene.field.x() || pose[1] < 0.0 || pose[1] > scene.field.y()) {
    std::ostringstream expected;
    expected << "a pose [x, y, theta] with x in [0, " << scene.field.x() << "] and y in [0, "
             << scene.field.y() << "] (inside the scene's field)";
    pose_node.fail(expected.str());
  }
  waypoint.pose = {pose[0], pose[1], pose[2]};
  const int finger_count = scene.fingers.count;
  const JsonNode fingers = node.child("fingers");
  if (fingers.array_size() != static_cast<std::size_t>(finger_count)) {
    fingers.fail("an array of " + std::to_string(finger_count) + " fingers (scene fingers.count)");
  }
  for (std::size_t i = 0; i < fingers.array_size(); ++i) {
    waypoint.fingers.push_back(read_finger(fingers.element(i), body));
  }
  const JsonNode z = node.child("z");
  if (!z.raw().is_null()) waypoint.z = z.number();
  if (auto margin = node.optional_child("force_margin")) waypoint.force_margin = margin->number();
  return waypoint;
}

json physics_check_to_json(const PhysicsCheckRecord& record) {
  return {{"passed", record.passed},
          {"replays", record.replays},
          {"trace_digest", record.trace_digest},
          {"failures", record.failures},
          {"repair_iterations", record.repair_iterations},
          {"cpu_time_s", record.cpu_time_s}};
}

PhysicsCheckRecord read_physics_check(const JsonNode& node) {
  node.require_object(
      {"passed", "replays", "trace_digest", "failures", "repair_iterations", "cpu_time_s"});
  PhysicsCheckRecord record;
  record.passed = node.child("passed").boolean();
  record.replays = static_cast<int>(node.child("replays").integer(1, INT32_MAX));
  record.trace_digest = node.child("trace_digest").string();
  const JsonNode failures = node.child("failures");
  for (std::size_t i = 0; i < failures.array_size(); ++i) {
    record.failures.push_back(failures.element(i).string());
  }
  record.repair_iterations = node.child("repair_iterations").integer(0, INT64_MAX);
  record.cpu_time_s = node.child("cpu_time_s").non_negative();
  return record;
}

StepOutcomeCounts read_step_outcomes(const JsonNode& node) {
  std::array<std::string_view, kStepOutcomeCount> names;
  for (int i = 0; i < kStepOutcomeCount; ++i) {
    names[static_cast<std::size_t>(i)] = to_string(static_cast<StepOutcome>(i));
  }
  node.require_object(names);
  StepOutcomeCounts counts;
  for (int i = 0; i < kStepOutcomeCount; ++i) {
    const auto outcome = static_cast<StepOutcome>(i);
    if (auto v = node.optional_child(to_string(outcome)))
      counts[outcome] = v->integer(0, INT64_MAX);
  }
  return counts;
}

}  // namespace

PlanStats plan_stats_from_json(const JsonNode& node) {
  node.require_object({"cpu_time_s", "regrasps", "candidates_per_face", "samples", "iterations",
                       "tree_nodes", "step_checks", "lp_solves", "step_outcomes",
                       "search_path_length", "search_rotation", "path_regrasps", "path_length",
                       "rotation", "simplify_cpu_s", "candidate_cap_reached", "step_check_s"});
  PlanStats stats;
  stats.cpu_time_s = node.child("cpu_time_s").non_negative();
  stats.regrasps = static_cast<int>(node.child("regrasps").integer(0, INT32_MAX));
  stats.candidates_per_face = node.child("candidates_per_face").non_negative();
  stats.samples = node.child("samples").integer(0, INT64_MAX);
  stats.iterations = node.child("iterations").integer(0, INT64_MAX);
  stats.tree_nodes = node.child("tree_nodes").integer(0, INT64_MAX);
  stats.step_checks = node.child("step_checks").integer(0, INT64_MAX);
  stats.lp_solves = node.child("lp_solves").integer(0, INT64_MAX);
  if (auto outcomes = node.optional_child("step_outcomes")) {
    stats.step_outcomes = read_step_outcomes(*outcomes);
  }
  // Path measures came later: older plans do not have them.
  const auto optional_length = [&](std::string_view key) {
    const auto child = node.optional_child(key);
    return child ? child->non_negative() : 0.0;
  };
  stats.search_path_length = optional_length("search_path_length");
  stats.search_rotation = optional_length("search_rotation");
  stats.path_length = optional_length("path_length");
  stats.rotation = optional_length("rotation");
  stats.simplify_cpu_s = optional_length("simplify_cpu_s");
  stats.step_check_s = optional_length("step_check_s");
  const auto path_regrasps = node.optional_child("path_regrasps");
  stats.path_regrasps =
      path_regrasps ? static_cast<int>(path_regrasps->integer(0, INT32_MAX)) : stats.regrasps;
  // Absent from version 1 files, which had no cap.
  if (auto v = node.optional_child("candidate_cap_reached"))
    stats.candidate_cap_reached = v->boolean();
  return stats;
}

nlohmann::json step_outcomes_to_json(const StepOutcomeCounts& counts) {
  json out = json::object();
  for (int i = 0; i < kStepOutcomeCount; ++i) {
    const auto outcome = static_cast<StepOutcome>(i);
    out[std::string(to_string(outcome))] = counts[outcome];
  }
  return out;
}

nlohmann::json plan_stats_to_json(const PlanStats& stats) {
  return {{"cpu_time_s", stats.cpu_time_s},
          {"regrasps", stats.regrasps},
          {"candidates_per_face", stats.candidates_per_face},
          {"samples", stats.samples},
          {"iterations", stats.iterations},
          {"tree_nodes", stats.tree_nodes},
          {"step_checks", stats.step_checks},
          {"lp_solves", stats.lp_solves},
          {"step_check_s", stats.step_check_s},
          {"step_outcomes", step_outcomes_to_json(stats.step_outcomes)},
          {"search_path_length", stats.search_path_length},
          {"search_rotation", stats.search_rotation},
          {"path_regrasps", stats.path_regrasps},
          {"path_length", stats.path_length},
          {"rotation", stats.rotation},
          {"simplify_cpu_s", stats.simplify_cpu_s},
          {"candidate_cap_reached", stats.candidate_cap_reached}};
}

std::vector<FingerLocation> locations_of(const Waypoint& waypoint) {
  std::vector<FingerLocation> locations;
  for (const PlannedFinger& finger : waypoint.fingers) locations.push_back(finger.location);
  return locations;
}

std::vector<FingerControl> controls_of(const Waypoint& waypoint) {
  std::vector<FingerControl> controls;
  for (const PlannedFinger& finger : waypoint.fingers) controls.push_back(finger.control);
  return controls;
}

const char* to_string(WaypointAction action) {
  switch (action) {
    case WaypointAction::kStart:
      return "start";
    case WaypointAction::kMove:
      return "move";
    case WaypointAction::kRegrasp:
      return "regrasp";
  }
  return "?";
}

std::string plan_digest(const Plan& plan) {
  json path = json::array();
  for (const auto& waypoint : plan.path) path.push_back(waypoint_to_json(waypoint));
  // nlohmann's objects keep their keys sorted and print doubles in their shortest round-trip
  // form, so dump() is canonical.
  const json content = {{"scene", scene_to_json(plan.scene)}, {"path", std::move(path)}};
  return sha256_digest(content.dump());
}

json plan_to_json(const Plan& plan) {
  json path = json::array();
  for (const auto& waypoint : plan.path) path.push_back(waypoint_to_json(waypoint));
  json out = {{"format", "graspless-plan"},
              {"version", kPlanVersion},
              {"graspless_version", version_string()},
              {"digest", plan_digest(plan)},
              {"status", plan.reached ? "reached" : "failed"}};
  if (!plan.reached) out["reason"] = plan.reason;
  out["seed"] = plan.seed;
  out["profile"] = plan.profile;
  out["scene"] = scene_to_json(plan.scene);
  out["stats"] = plan_stats_to_json(plan.stats);
  out["path"] = path;
  if (plan.physics_check) out["physics_check"] = physics_check_to_json(*plan.physics_check);
  return out;
}

Plan parse_plan(const json& document, std::string_view source_view) {
  const std::string source(source_view);
  const JsonNode root(document, source, "");
  // Format and version first: another kind of file should be named as such, not by its keys.
  const JsonNode format = root.child("format");
  if (!format.raw().is_string() || format.raw().get<std::string>() != "graspless-plan") {
    format.fail("\"graspless-plan\" (this is not a graspless plan file)");
  }
  const auto version = root.child("version").integer(kOldestPlanVersion, kPlanVersion);
  if (version >= 3) {
    root.require_object({"format", "version", "graspless_version", "digest", "status", "reason",
                         "seed", "profile", "scene", "stats", "path", "physics_check"});
  } else if (version == 2) {
    root.require_object({"format", "version", "graspless_version", "digest", "status", "reason",
                         "seed", "profile", "scene", "stats", "path"});
  } else {
    root.require_object(
        {"format", "version", "status", "reason", "seed", "profile", "scene", "stats", "path"});
  }
  Plan plan;
  if (version >= 2) {
    plan.written_by = root.child("graspless_version").string();
    plan.recorded_digest = root.child("digest").string();
  }
  plan.reached = root.child("status").one_of({"reached", "failed"}) == "reached";
  if (!plan.reached) plan.reason = root.child("reason").string();
  plan.seed = root.child("seed").unsigned_integer();
  plan.profile = root.child("profile").string();
  plan.scene = parse_scene(root.child("scene").raw(), source + " (key 'scene')");
  plan.stats = plan_stats_from_json(root.child("stats"));
  const Body body(plan.scene.object);
  const JsonNode path = root.child("path");
  for (std::size_t i = 0; i < path.array_size(); ++i) {
    plan.path.push_back(read_waypoint(path.element(i), body, plan.scene));
  }
  if (auto record = root.optional_child("physics_check")) {
    plan.physics_check = read_physics_check(*record);
  }
  return plan;
}

Plan load_plan(const std::filesystem::path& path) {
  return parse_plan(read_json_file(path), path.string());
}

void save_plan(const Plan& plan, const std::filesystem::path& path) {
  write_file_atomically(path, plan_to_json(plan).dump(1) + "\n");
}

PathMeasure measure_path(std::span<const Waypoint> path, const Eigen::Vector3d& weights) {
  PathMeasure measure;
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (path[i].action == WaypointAction::kRegrasp) ++measure.regrasps;
    if (path[i].action != WaypointAction::kMove || i == 0) continue;
    ++measure.moves;
    measure.length += pose_distance(weights, path[i - 1].pose, path[i].pose);
    measure.rotation += std::abs(pose_difference(path[i - 1].pose, path[i].pose).z());
  }
  return measure;
}

}  // namespace graspless
