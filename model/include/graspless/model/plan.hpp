#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "graspless/model/body.hpp"
#include "graspless/model/mechanics.hpp"
#include "graspless/model/scene.hpp"

namespace graspless {

enum class WaypointAction { kStart, kMove, kRegrasp };
const char* to_string(WaypointAction action);

struct PlannedFinger {
  FingerLocation location;
  FingerControl control;

  friend bool operator==(const PlannedFinger&, const PlannedFinger&) = default;
};

// For a move, `fingers` and `z` belong to the step from the previous waypoint to this one.
struct Waypoint {
  WaypointAction action = WaypointAction::kStart;
  Pose pose;
  std::vector<PlannedFinger> fingers;
  std::optional<double> z;
};

struct PlanStats {
  double cpu_time_s = 0.0;
  int regrasps = 0;
  double candidates_per_face = 0.0;
  std::int64_t samples = 0;
  std::int64_t iterations = 0;
  std::int64_t tree_nodes = 0;
  std::int64_t step_checks = 0;
  std::int64_t lp_solves = 0;
  // The candidate set reached planner.max_candidates_per_face and stopped growing.
  bool candidate_cap_reached = false;
};

struct Plan {
  bool reached = false;
  std::string reason;  // why planning failed ("time_limit" or "max_iterations")
  std::uint64_t seed = 0;
  std::string profile = "paper";
  Scene scene;
  PlanStats stats;
  std::vector<Waypoint> path;
  // As read from a file: the digest it records (empty for files older than digests) and the
  // graspless that wrote it. Writing a plan records fresh values instead.
  std::string recorded_digest;
  std::string written_by;
};

// The SHA-256 of the plan's canonical content ("sha256:<hex>"): the scene and the path (poses,
// fingers, modes, commands, z) serialised with sorted keys and shortest round-trip numbers. It
// leaves out the statistics, timings and the status, so two runs with the same seed and scene
// have the same digest, and reading a file back gives the digest it was written with.
std::string plan_digest(const Plan& plan);

nlohmann::json plan_to_json(const Plan& plan);
Plan parse_plan(const nlohmann::json& json, std::string_view source);
Plan load_plan(const std::filesystem::path& path);
void save_plan(const Plan& plan, const std::filesystem::path& path);

}  // namespace graspless
