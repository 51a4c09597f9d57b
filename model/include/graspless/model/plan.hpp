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
  // The path as the search found it (regrasps above) and as returned after simplification.
  double search_path_length = 0.0;  // sum of d over the moves
  double search_rotation = 0.0;     // sum of |dtheta| over the moves, radians
  int path_regrasps = 0;
  double path_length = 0.0;
  double rotation = 0.0;
  double simplify_cpu_s = 0.0;
};

struct Plan {
  bool reached = false;
  std::string reason;  // why planning failed ("time_limit" or "max_iterations")
  std::uint64_t seed = 0;
  std::string profile = "paper";
  Scene scene;
  PlanStats stats;
  std::vector<Waypoint> path;
};

nlohmann::json plan_to_json(const Plan& plan);
Plan parse_plan(const nlohmann::json& json, std::string_view source);
Plan load_plan(const std::filesystem::path& path);
void save_plan(const Plan& plan, const std::filesystem::path& path);

}  // namespace graspless
