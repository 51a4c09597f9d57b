#include "graspless/model/scene.hpp"

#include <cmath>
#include <sstream>

#include "graspless/model/body.hpp"
#include "graspless/model/candidates.hpp"
#include "graspless/model/collision.hpp"
#include "graspless/model/json_reader.hpp"

namespace graspless {
namespace {

using nlohmann::json;

Eigen::Vector2d read_vector2(const JsonNode& node) {
  const auto values = node.numbers(2);
  return {values[0], values[1]};
}

Eigen::Vector3d read_positive_size3(const JsonNode& node) {
  node.require_array_size(3);
  return {node.element(0).positive(), node.element(1).positive(), node.element(2).positive()};
}

Pose read_pose(const JsonNode& node) {
  const auto values = node.numbers(3);
  return {values[0], values[1], values[2]};
}

double polygon_signed_area(const std::vector<Eigen::Vector2d>& polygon) {
  double twice_area = 0.0;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const auto& a = polygon[i];
    const auto& b = polygon[(i + 1) % polygon.size()];
    twice_area += a.x() * b.y() - b.x() * a.y();
  }
  return twice_area / 2;
}

Eigen::Vector2d polygon_centroid(const std::vector<Eigen::Vector2d>& polygon) {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  double twice_area = 0.0;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const auto& a = polygon[i];
    const auto& b = polygon[(i + 1) % polygon.size()];
    const double cross = a.x() * b.y() - b.x() * a.y();
    sum += (a + b) * cross;
    twice_area += cross;
  }
  return sum / (3 * twice_area);
}

void validate_polygon(const JsonNode& node, const std::vector<Eigen::Vector2d>& polygon) {
  double scale = 0.0;
  for (const auto& p : polygon) scale = std::max(scale, p.norm());
  // Negated comparisons so that overflow (inf - inf = NaN, from coordinates near 1e150) fails.
  if (!(polygon_signed_area(polygon) > 1e-12 * scale * scale)) {
    node.fail("a counter-clockwise polygon with positive area");
  }
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const auto& a = polygon[i];
    const auto& b = polygon[(i + 1) % polygon.size()];
    const auto& c = polygon[(i + 2) % polygon.size()];
    const Eigen::Vector2d ab = b - a;
    const Eigen::Vector2d bc = c - b;
    if (!(ab.x() * bc.y() - ab.y() * bc.x() > 1e-9 * ab.norm() * bc.norm())) {
      node.fail("a strictly convex counter-clockwise polygon (vertex " +
                std::to_string((i + 1) % polygon.size()) + " turns clockwise or is collinear)");
    }
  }
  if (!(polygon_centroid(polygon).norm() <= 1e-6 * std::max(scale, 1.0))) {
    node.fail("a polygon whose centroid is at the origin");
  }
}

ObjectSpec read_object(const JsonNode& node) {
  ObjectSpec object;
  node.require_object({"shape", "size", "polygon", "height", "mass"});
  const std::string shape =
      node.has("shape") ? node.child("shape").one_of({"box", "prism"}) : std::string("box");
  object.shape = shape == "box" ? ShapeKind::kBox : ShapeKind::kPrism;
  if (auto mass = node.optional_child("mass")) object.mass = mass->positive();
  if (object.shape == ShapeKind::kBox) {
    if (node.has("polygon") || node.has("height")) {
      throw InputError(node.source() + ": key '" + node.key() +
                       "': a box takes 'size' [sx, sy, sz]; 'polygon' and 'height' belong to "
                       "\"shape\": \"prism\"");
    }
    if (auto size = node.optional_child("size")) object.size = read_positive_size3(*size);
    return object;
  }
  if (node.has("size")) {
    throw InputError(node.source() + ": key '" + node.key() +
                     ".size': a prism takes 'polygon' and 'height', not 'size'");
  }
  const JsonNode polygon = node.child("polygon");
  const std::size_t count = polygon.array_size();
  if (count < 3) polygon.fail("an array of at least 3 [x, y] vertices");
  for (std::size_t i = 0; i < count; ++i)
    object.polygon.push_back(read_vector2(polygon.element(i)));
  validate_polygon(polygon, object.polygon);
  object.height = node.child("height").positive();
  return object;
}

FingerSpec read_fingers(const JsonNode& node) {
  FingerSpec fingers;
  node.require_object({"count", "radius", "max_normal_force", "edge_margin"});
  if (auto v = node.optional_child("count")) fingers.count = static_cast<int>(v->integer(1, 8));
  if (auto v = node.optional_child("radius")) fingers.radius = v->positive();
  if (auto v = node.optional_child("max_normal_force")) fingers.max_normal_force = v->positive();
  if (auto v = node.optional_child("edge_margin")) fingers.edge_margin = v->non_negative();
  return fingers;
}

FrictionSpec read_friction(const JsonNode& node) {
  FrictionSpec friction;
  node.require_object({"object_floor", "object_finger", "cone_edges"});
  if (auto v = node.optional_child("object_floor")) friction.object_floor = v->positive();
  if (auto v = node.optional_child("object_finger")) friction.object_finger = v->positive();
  if (auto v = node.optional_child("cone_edges")) {
    friction.cone_edges = static_cast<int>(v->integer(3, 64));
  }
  return friction;
}

Obstacle read_obstacle(const JsonNode& node) {
  Obstacle obstacle;
  node.require_object({"center", "size", "yaw"});
  obstacle.center = read_vector2(node.child("center"));
  obstacle.size = read_positive_size3(node.child("size"));
  if (auto v = node.optional_child("yaw")) obstacle.yaw = v->number();
  return obstacle;
}

StepRules read_step_rules(const JsonNode& node) {
  StepRules rules;
  node.require_object({"pinch_ceilings", "horizontal_finger_friction", "determinate_forces",
                       "determinate_support", "direction_tolerance_deg", "min_z"});
  if (auto v = node.optional_child("pinch_ceilings")) rules.pinch_ceilings = v->boolean();
  if (auto v = node.optional_child("horizontal_finger_friction")) {
    rules.horizontal_finger_friction = v->boolean();
  }
  if (auto v = node.optional_child("determinate_forces")) rules.determinate_forces = v->boolean();
  if (auto v = node.optional_child("determinate_support")) {
    rules.determinate_support = v->boolean();
  }
  if (auto v = node.optional_child("direction_tolerance_deg")) {
    rules.direction_tolerance_deg = v->in_range(0.0, 45.0);
  }
  if (auto v = node.optional_child("min_z")) rules.min_z = v->non_negative();
  return rules;
}

PlannerParams read_planner(const JsonNode& node) {
  PlannerParams planner;
  node.require_object({"z_min", "weights", "step", "p_regrasp", "goal_bias", "R_f", "M_f",
                       "initial_candidates", "max_candidates_per_face", "max_iterations",
                       "time_limit_s", "seed", "profile", "step_rules"});
  if (auto v = node.optional_child("z_min")) planner.z_min = v->non_negative();
  if (auto v = node.optional_child("weights")) {
    v->require_array_size(3);
    planner.weights = {v->element(0).positive(), v->element(1).positive(),
                       v->element(2).positive()};
  }
  if (auto v = node.optional_child("step")) planner.step = v->positive();
  if (auto v = node.optional_child("p_regrasp")) planner.p_regrasp = v->in_range(0.0, 1.0);
  if (auto v = node.optional_child("goal_bias")) planner.goal_bias = v->in_range(0.0, 1.0);
  if (auto v = node.optional_child("R_f")) planner.R_f = v->in_range(0.0, 1.0);
  if (auto v = node.optional_child("M_f")) planner.M_f = static_cast<int>(v->integer(0, 1000000));
  if (auto v = node.optional_child("initial_candidates")) {
    const auto count = v->integer(1, 10000);
    const auto side = static_cast<std::int64_t>(std::lround(std::sqrt(count)));
    if (side * side != count) v->fail("a perfect square (1, 4, 9, 16, ...)");
    planner.initial_candidates = static_cast<int>(count);
  }
  if (auto v = node.optional_child("max_candidates_per_face")) {
    planner.max_candidates_per_face = static_cast<int>(v->integer(1, 1000000));
  }
  if (planner.max_candidates_per_face < planner.initial_candidates) {
    node.child(node.has("max_candidates_per_face") ? "max_candidates_per_face"
                                                   : "initial_candidates")
        .fail("max_candidates_per_face >= initial_candidates (" +
              std::to_string(planner.initial_candidates) +
              " <= " + std::to_string(planner.max_candidates_per_face) + " does not hold)");
  }
  if (auto v = node.optional_child("max_iterations")) {
    planner.max_iterations = v->integer(1, INT64_MAX);
  }
  if (auto v = node.optional_child("time_limit_s")) planner.time_limit_s = v->positive();
  if (auto v = node.optional_child("seed")) planner.seed = v->unsigned_integer();
  if (auto v = node.optional_child("profile")) planner.profile = v->one_of(kPlannerProfiles);
  if (auto v = node.optional_child("step_rules")) planner.rules = read_step_rules(*v);
  return planner;
}

// Start and goal must be free; a missing one takes the paper's pose, and the message says so.
Pose read_free_pose(const JsonNode& root, std::string_view key, const Pose& fallback,
                    const CollisionChecker& collision) {
  const auto node = root.optional_child(key);
  const Pose pose = node ? read_pose(*node) : fallback;
  std::string problem;
  if (!collision.object_inside_field(pose)) {
    problem = "a pose [x, y, theta] whose footprint lies inside the field";
  } else if (!collision.object_clear_of_obstacles(pose)) {
    problem = "a pose [x, y, theta] where the object overlaps no obstacle";
  } else {
    return pose;
  }
  if (node) node->fail(problem);
  std::ostringstream message;
  message << root.source() << ": key '" << key << "' (not given, so the paper's [" << pose.x << ", "
          << pose.y << ", " << pose.theta << "]): expected " << problem;
  throw InputError(message.str());
}

void require_usable_faces(const std::string& source, const Scene& scene, const Body& body) {
  for (int face = 0; face < body.face_count(); ++face) {
    if (!body.usable_box(face, scene.fingers).empty()) return;
  }
  throw InputError(source +
                   ": key 'fingers': no face of the object can carry a finger of this radius "
                   "and edge_margin (make the object larger or the radius/edge_margin smaller)");
}

// The planner places the fingers on distinct candidate locations from its first iteration on, so
// a hand with more fingers than the initial candidate set holds could never start.
void require_enough_candidates(const std::string& source, const Scene& scene, const Body& body) {
  const CandidateSet candidates(body, scene.fingers, scene.planner.initial_candidates);
  const std::size_t available = candidates.all().size();
  if (static_cast<std::size_t>(scene.fingers.count) <= available) return;
  throw InputError(source + ": key 'fingers.count': expected at most " + std::to_string(available) +
                   " fingers (the usable candidate locations with planner.initial_candidates = " +
                   std::to_string(scene.planner.initial_candidates) + "), got " +
                   std::to_string(scene.fingers.count));
}

}  // namespace

Scene parse_scene(const json& document, std::string_view source_view) {
  const std::string source(source_view);
  const JsonNode root(document, source, "");
  root.require_object({"name", "description", "object", "fingers", "friction", "gravity", "field",
                       "obstacles", "start", "goal", "planner"});
  if (auto v = root.optional_child("name")) v->string();
  if (auto v = root.optional_child("description")) v->string();
  Scene scene;
  if (auto v = root.optional_child("object")) scene.object = read_object(*v);
  if (auto v = root.optional_child("fingers")) scene.fingers = read_fingers(*v);
  if (auto v = root.optional_child("friction")) scene.friction = read_friction(*v);
  if (auto v = root.optional_child("gravity")) scene.gravity = v->positive();
  if (auto v = root.optional_child("field")) {
    v->require_object({"size"});
    const JsonNode size = v->child("size");
    size.require_array_size(2);
    scene.field = {size.element(0).positive(), size.element(1).positive()};
  }
  if (auto v = root.optional_child("obstacles")) {
    for (std::size_t i = 0; i < v->array_size(); ++i) {
      scene.obstacles.push_back(read_obstacle(v->element(i)));
    }
  }
  if (auto v = root.optional_child("planner")) scene.planner = read_planner(*v);

  const Body body(scene.object);
  require_usable_faces(source, scene, body);
  require_enough_candidates(source, scene, body);
  const CollisionChecker collision(scene, body);
  scene.start = read_free_pose(root, "start", scene.start, collision);
  scene.goal = read_free_pose(root, "goal", scene.goal, collision);
  return scene;
}

Scene load_scene(const std::filesystem::path& path) {
  return parse_scene(read_json_file(path), path.string());
}

json scene_to_json(const Scene& scene) {
  json object;
  if (scene.object.shape == ShapeKind::kBox) {
    object = {{"shape", "box"},
              {"size", {scene.object.size.x(), scene.object.size.y(), scene.object.size.z()}}};
  } else {
    json polygon = json::array();
    for (const auto& p : scene.object.polygon) polygon.push_back({p.x(), p.y()});
    object = {{"shape", "prism"}, {"polygon", polygon}, {"height", scene.object.height}};
  }
  object["mass"] = scene.object.mass;
  json obstacles = json::array();
  for (const auto& o : scene.obstacles) {
    obstacles.push_back({{"center", {o.center.x(), o.center.y()}},
                         {"size", {o.size.x(), o.size.y(), o.size.z()}},
                         {"yaw", o.yaw}});
  }
  const PlannerParams& p = scene.planner;
  return {
      {"object", object},
      {"fingers",
       {{"count", scene.fingers.count},
        {"radius", scene.fingers.radius},
        {"max_normal_force", scene.fingers.max_normal_force},
        {"edge_margin", scene.fingers.edge_margin}}},
      {"friction",
       {{"object_floor", scene.friction.object_floor},
        {"object_finger", scene.friction.object_finger},
        {"cone_edges", scene.friction.cone_edges}}},
      {"gravity", scene.gravity},
      {"field", {{"size", {scene.field.x(), scene.field.y()}}}},
      {"obstacles", obstacles},
      {"start", {scene.start.x, scene.start.y, scene.start.theta}},
      {"goal", {scene.goal.x, scene.goal.y, scene.goal.theta}},
      {"planner",
       {{"z_min", p.z_min},
        {"weights", {p.weights.x(), p.weights.y(), p.weights.z()}},
        {"step", p.step},
        {"p_regrasp", p.p_regrasp},
        {"goal_bias", p.goal_bias},
        {"R_f", p.R_f},
        {"M_f", p.M_f},
        {"initial_candidates", p.initial_candidates},
        {"max_candidates_per_face", p.max_candidates_per_face},
        {"max_iterations", p.max_iterations},
        {"time_limit_s", p.time_limit_s},
        {"seed", p.seed},
        {"profile", p.profile},
        {"step_rules",
         {{"pinch_ceilings", p.rules.pinch_ceilings},
          {"horizontal_finger_friction", p.rules.horizontal_finger_friction},
          {"determinate_forces", p.rules.determinate_forces},
          {"determinate_support", p.rules.determinate_support},
          {"direction_tolerance_deg", p.rules.direction_tolerance_deg},
          {"min_z", p.rules.min_z}}}}},
  };
}

}  // namespace graspless
