#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "graspless/model/body.hpp"
#include "graspless/model/control.hpp"
#include "graspless/model/scene.hpp"
#include "graspless/model/step_outcome.hpp"

namespace graspless {

class JsonNode;  // graspless/model/json_reader.hpp

enum class WaypointAction { kStart, kMove, kRegrasp };
const char* to_string(WaypointAction action);

struct PlannedFinger {
  PlannedFinger() = default;
  PlannedFinger(FingerLocation where, FingerControl how,
                std::optional<std::array<double, 2>> range = std::nullopt)
      : location(where), control(how), force_range(range) {}

  FingerLocation location;
  FingerControl control;
  // For a move step checked with the determinate-forces rule: the lowest and highest normal
  // force this finger can carry over the step's undisturbed equilibria (a force finger's is its
  // command). What the replay's measured force is compared with; never sent to the replay.
  std::optional<std::array<double, 2>> force_range;

  friend bool operator==(const PlannedFinger&, const PlannedFinger&) = default;
};

// For a move, `fingers` and `z` belong to the step from the previous waypoint to this one.
struct Waypoint {
  Waypoint() = default;
  Waypoint(WaypointAction what, Pose where, std::vector<PlannedFinger> with,
           std::optional<double> stability, std::optional<double> margin = std::nullopt)
      : action(what), pose(where), fingers(std::move(with)), z(stability), force_margin(margin) {}

  WaypointAction action = WaypointAction::kStart;
  Pose pose;
  std::vector<PlannedFinger> fingers;
  std::optional<double> z;
  // How far every position finger's force stays inside (0, max_normal_force) over those
  // equilibria; absent where the rule was off and for a start or regrasp.
  std::optional<double> force_margin;
};

// Search statistics (the paper's Table 1 and more); cpu_time_s, step_checks and lp_solves cover the
// search, not the simplification of its path.
struct PlanStats {
  double cpu_time_s = 0.0;
  int regrasps = 0;
  double candidates_per_face = 0.0;
  std::int64_t samples = 0;
  std::int64_t iterations = 0;
  std::int64_t tree_nodes = 0;
  std::int64_t step_checks = 0;
  std::int64_t lp_solves = 0;
  // Time in the step checks' mechanics (equilibrium, z and the step rules) during the search, by
  // the steady clock: a CPU clock read costs over a microsecond, a tenth of a check.
  double step_check_s = 0.0;
  StepOutcomeCounts step_outcomes;  // the step checks by how they ended
  // The path as the search found it (regrasps above) and as returned after simplification.
  double search_path_length = 0.0;  // sum of d over the moves
  double search_rotation = 0.0;     // sum of |dtheta| over the moves, radians
  int path_regrasps = 0;
  double path_length = 0.0;
  double rotation = 0.0;
  double simplify_cpu_s = 0.0;
  // The candidate set reached planner.max_candidates_per_face and stopped growing.
  bool candidate_cap_reached = false;
};

// What `plan --physics-check` found: the plan was replayed in physics (and repaired where a
// replay failed) before it was returned. Not part of the plan's digest: the replay can be
// repeated, and its trace digest says which one this was.
struct PhysicsCheckRecord {
  bool passed = false;       // the last replay passed validation
  int replays = 0;           // replays run, the last one included
  std::string trace_digest;  // of the last replay
  // The first failing check of each failed replay, in order ("slip in segment 3 (move) at t =
  // 4.21 s"): the first-try verdict is replays == 1 && passed.
  std::vector<std::string> failures;
  std::int64_t repair_iterations = 0;  // planner iterations spent after the first plan
  double cpu_time_s = 0.0;             // replays and repairs, on top of the first search

  friend bool operator==(const PhysicsCheckRecord&, const PhysicsCheckRecord&) = default;
};

struct Plan {
  bool reached = false;
  // Why planning failed: "time_limit", "max_iterations", "interrupted", "no_usable_fingers", or
  // "physics_check_budget" (every replay --physics-check allowed failed).
  std::string reason;
  std::uint64_t seed = 0;
  std::string profile = "paper";
  Scene scene;
  PlanStats stats;
  std::vector<Waypoint> path;
  std::optional<PhysicsCheckRecord> physics_check;
  // As read from a file: the digest it records (empty for files older than digests) and the
  // graspless that wrote it. Writing a plan records fresh values instead.
  std::string recorded_digest;
  std::string written_by;
};

// A path's length in the planner's metric d, its total rotation and its moves and regrasps: what
// path simplification trades, and what plans and reports show.
struct PathMeasure {
  double length = 0.0;    // sum of d over the moves
  double rotation = 0.0;  // sum of |dtheta| over the moves, radians
  int moves = 0;          // move waypoints
  int regrasps = 0;       // regrasp waypoints
};

PathMeasure measure_path(std::span<const Waypoint> path, const Eigen::Vector3d& weights);

// The SHA-256 of the plan's canonical content ("sha256:<hex>"): the scene and the path (poses,
// fingers, modes, commands, z) serialised with sorted keys and shortest round-trip numbers. It
// leaves out the statistics, timings, the status and the physics-check record, so two runs with the
// same seed and scene have the same digest, and reading a file back gives the digest it was written
// with.
std::string plan_digest(const Plan& plan);

nlohmann::json plan_to_json(const Plan& plan);
// The "stats" object of a plan file, and back (InputError naming the key for a bad one).
nlohmann::json plan_stats_to_json(const PlanStats& stats);
PlanStats plan_stats_from_json(const JsonNode& node);
// A waypoint's finger locations and controls, in finger order.
std::vector<FingerLocation> locations_of(const Waypoint& waypoint);
std::vector<FingerControl> controls_of(const Waypoint& waypoint);
// {"accepted": n, "object_collision": n, ...}
nlohmann::json step_outcomes_to_json(const StepOutcomeCounts& counts);
Plan parse_plan(const nlohmann::json& json, std::string_view source);
Plan load_plan(const std::filesystem::path& path);
void save_plan(const Plan& plan, const std::filesystem::path& path);

}  // namespace graspless
