#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "graspless/model/pose.hpp"

namespace graspless {

// Bad input (a scene, plan or trace file, or a command-line value). The message names the file,
// the key and what would be accepted.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class ShapeKind { kBox, kPrism, kPolyhedron };

struct ObjectSpec {
  ShapeKind shape = ShapeKind::kBox;
  Eigen::Vector3d size{5.0, 5.0, 10.0};  // box only: full side lengths x, y, z
  std::vector<Eigen::Vector2d> polygon;  // prism only: CCW footprint, centroid at the origin
  double height = 10.0;                  // prism only
  // Polyhedron only: the object is the convex hull of these points, written in the object frame,
  // whose lowest face (the one resting on the floor) lies in z = 0.
  std::vector<Eigen::Vector3d> vertices;
  double mass = 1.0;

  // Height of the object: size.z for a box, the highest vertex of a polyhedron.
  double object_height() const;
};

struct FingerSpec {
  int count = 2;
  double radius = 1.0;
  double max_normal_force = 50.0;
  double edge_margin = 0.5;
};

struct FrictionSpec {
  double object_floor = 0.5;
  double object_finger = 0.7;
  int cone_edges = 8;
};

// A static obstacle standing on the floor: a box, or a convex polyhedron. Its frame has its
// origin on the floor at `center`, turned by `yaw` about z (obstacle.hpp has its geometry).
struct Obstacle {
  Eigen::Vector2d center{0.0, 0.0};
  Eigen::Vector3d size{1.0, 1.0, 1.0};  // a box: full side lengths, centred on `center`
  double yaw = 0.0;
  // A polyhedron when not empty: the convex hull of these points in the obstacle's frame, whose
  // lowest face lies in z = 0 (`size` is then unused).
  std::vector<Eigen::Vector3d> vertices{};

  bool is_polyhedron() const { return !vertices.empty(); }
};

// The planner's step check beyond z. Each rule can be switched off to measure what it buys
// (plans then pass check-plan but may fail in the replay); docs/mechanics.md explains them.
struct StepRules {
  // Commands of fingers in a pinch stay below ceilings the grip holds without vertical finger
  // friction (ContactModel::planning_command_ceilings).
  bool pinch_ceilings = true;
  // The undisturbed equilibrium exists with only the horizontal part of the finger cones.
  bool horizontal_finger_friction = true;
  // The undisturbed equilibrium exists, too, when the fingers that press from above (faces with
  // normal z >= 0.5) exert no friction: the fingers on the other faces, which follow the plan
  // rigidly, carry the drag. A pressing finger's tangential tracking gives way under load, so the
  // object would lag behind the fingers it was meant to move with.
  bool pushers_carry_the_drag = true;
  // Under that rule the pushers may use only this fraction of their friction coefficient: a
  // pusher whose friction carries the drag at the edge of its cone creeps (the pressing fingers'
  // tracking gives way rather than take the load), and the object turns away from its fingers.
  double drag_friction_fraction = 0.8;
  // Every position finger keeps pushing, and stays within its limit, over every resolution of
  // the forces the rigid model leaves free (see force_spread.hpp).
  bool determinate_forces = true;
  // With determinate forces: no resolution of the free forces unloads a sliding support vertex
  // below z_min, so no split of a drag between fingers tips the object.
  bool determinate_support = true;
  // The executed motion strays from the planned one: the determinate-forces rule holds for
  // every step direction within this angle of the planned one (at the footprint's rim), so a
  // finger that keeps contact only along the exact planned motion is refused. 0: only the
  // planned direction.
  double direction_tolerance_deg = 10.0;
  // The z every step must reach however low z_min is: the replay's own disturbances (the
  // accelerations where moves start and stop, contact compliance, the force fingers' tracking)
  // unsettle steps that hold only a smaller one. 0: z_min alone, as the paper has it.
  double min_z = 1.0;

  friend bool operator==(const StepRules&, const StepRules&) = default;
};

struct PlannerParams {
  double z_min = 0.5;
  Eigen::Vector3d weights{1.0, 1.0, (50.0 / kPi) * (50.0 / kPi)};
  double step = 0.1;
  double p_regrasp = 0.05;
  double goal_bias = 0.05;
  double R_f = 0.8;
  int M_f = 10;
  int initial_candidates = 4;
  // Candidate locations per face stop growing here: without a cap, a goal the planner cannot
  // reach (walled in by obstacles) grows the set, and its memory, without bound. A count, not a
  // memory size, so the plan stays the same on every machine. 2500 (50 x 50) is hundreds of
  // times what solvable problems use and a few hundred kilobytes.
  int max_candidates_per_face = 2500;
  std::int64_t max_iterations = 1000000;
  double time_limit_s = 60.0;
  std::uint64_t seed = 1;
  // "fast" goes beyond the paper (pinch-biased fingers, goal connection, chosen regrasps);
  // "paper" is the algorithm exactly as published.
  std::string profile = "fast";
  StepRules rules;

  // What every step of a plan must reach: z and the force margin at least z_min and at least
  // rules.min_z.
  double step_z_min() const { return z_min > rules.min_z ? z_min : rules.min_z; }
};

// Every planner profile, the default first: scene files, the command line and the planner accept
// these names and no others.
inline constexpr std::array<std::string_view, 2> kPlannerProfiles = {"fast", "paper"};

// An immutable, validated problem description. All defaults live in the member initialisers above.
struct Scene {
  ObjectSpec object;
  FingerSpec fingers;
  FrictionSpec friction;
  double gravity = 9.8;
  Eigen::Vector2d field{100.0, 100.0};
  std::vector<Obstacle> obstacles;
  Pose start{10.0, 10.0, 0.0};
  Pose goal{50.0, 50.0, kPi / 2};
  PlannerParams planner;
};

// Parses and validates a scene. `source` names the input in error messages (usually the path).
// Throws InputError naming the source, the key and what would be accepted.
Scene parse_scene(const nlohmann::json& json, std::string_view source);
Scene load_scene(const std::filesystem::path& path);

// The scene with every default filled in, in the scene file format.
nlohmann::json scene_to_json(const Scene& scene);

// Reads a JSON document, throwing InputError (with the path) when it cannot be read or parsed.
nlohmann::json read_json_file(const std::filesystem::path& path);
// The same for text already in memory; `source` names it in the message.
nlohmann::json parse_json_text(std::string_view text, std::string_view source);

}  // namespace graspless
