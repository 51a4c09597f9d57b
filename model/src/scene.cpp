#include "graspless/model/scene.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "graspless/model/body.hpp"
#include "graspless/model/candidates.hpp"
#include "graspless/model/collision.hpp"
#include "graspless/model/convex_polyhedron.hpp"
#include "graspless/model/json_reader.hpp"
#include "mesh_file.hpp"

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

Eigen::Vector3d read_vector3(const JsonNode& node) {
  const auto values = node.numbers(3);
  return {values[0], values[1], values[2]};
}

[[noreturn]] void refuse_keys_of_other_shapes(const JsonNode& node, std::string_view shape,
                                              std::string_view takes) {
  throw InputError(node.source() + ": key '" + node.key() + "': a " + std::string(shape) +
                   " takes " + std::string(takes) +
                   "; 'polygon' and 'height' belong to \"shape\": \"prism\", 'vertices' to "
                   "\"shape\": \"polyhedron\", 'size' to \"shape\": \"box\"");
}

// The hull's lowest face must lie at z = 0 (it is the footprint); names `key` when it does not.
void require_resting_face(const ConvexPolyhedron& hull, const std::string& key) {
  if (hull.resting_face()) return;
  throw InputError(key +
                   ": the lowest face of the points' hull must lie in z = 0 with outward "
                   "normal -z (it rests on the floor); the lowest point is at z = " +
                   std::to_string(hull.lowest_z()) +
                   (hull.lowest_z() == 0.0 ? " but the hull touches z = 0 only at a vertex or an "
                                             "edge"
                                           : ""));
}

// The hull of the points under `vertices` must rest on its own face in z = 0: for the object
// that face is the footprint, for an obstacle the face it stands on.
std::vector<Eigen::Vector3d> read_hull_points(const JsonNode& vertices) {
  const std::size_t count = vertices.array_size();
  if (count < 4) vertices.fail("an array of at least 4 [x, y, z] points spanning a volume");
  std::vector<Eigen::Vector3d> points;
  for (std::size_t i = 0; i < count; ++i) points.push_back(read_vector3(vertices.element(i)));
  const std::string key = vertices.source() + ": key '" + vertices.key() + "'";
  require_resting_face(ConvexPolyhedron::from_points(points, key), key);
  return points;
}

// A mesh file (the node's 'file', 'scale' and 'convex_hull') becomes the polyhedron of its
// corners, so that plans carry the shape itself and not a path to it. The mesh must be its own
// hull unless convex_hull asks for the hull.
std::vector<Eigen::Vector3d> read_mesh_hull(const JsonNode& node) {
  const JsonNode file = node.child("file");
  const std::filesystem::path relative = file.string();
  const std::filesystem::path path =
      relative.is_absolute() ? relative
                             : std::filesystem::path(node.source()).parent_path() / relative;
  const double scale = node.has("scale") ? node.child("scale").positive() : 1.0;
  const bool take_hull = node.has("convex_hull") && node.child("convex_hull").boolean();
  const std::string key = node.source() + ": key '" + file.key() + "', mesh";
  const TriangleMesh mesh = read_mesh_file(path, scale, key);
  const std::string where = key + " '" + path.string() + "'";
  const ConvexPolyhedron hull = ConvexPolyhedron::from_points(mesh.vertices, where);
  const double hull_volume = hull.solid().volume;
  const double mesh_volume = enclosed_volume(mesh);
  if (!take_hull && !(std::abs(mesh_volume - hull_volume) <= 1e-6 * hull_volume)) {
    throw InputError(where + ": the mesh is not convex (it encloses " +
                     std::to_string(mesh_volume) + " of its convex hull's " +
                     std::to_string(hull_volume) +
                     ", or it is not closed); set \"convex_hull\": true to use the hull");
  }
  require_resting_face(hull, where);
  return hull.vertices();
}

void read_polyhedron(const JsonNode& node, ObjectSpec& object) {
  if (node.has("size") || node.has("polygon") || node.has("height")) {
    refuse_keys_of_other_shapes(node, "polyhedron", "'vertices' [[x, y, z], ...] and 'mass'");
  }
  object.vertices = read_hull_points(node.child("vertices"));
}

void read_mesh(const JsonNode& node, ObjectSpec& object) {
  node.require_object({"shape", "file", "scale", "convex_hull", "mass"});
  if (auto mass = node.optional_child("mass")) object.mass = mass->positive();
  object.shape = ShapeKind::kPolyhedron;
  object.vertices = read_mesh_hull(node);
}

ObjectSpec read_object(const JsonNode& node) {
  ObjectSpec object;
  const nlohmann::json& raw = node.raw();
  if (raw.is_object() && raw.contains("shape") && raw["shape"] == "mesh") {
    read_mesh(node, object);
    return object;
  }
  node.require_object({"shape", "size", "polygon", "height", "vertices", "mass"});
  if (auto mass = node.optional_child("mass")) object.mass = mass->positive();
  const std::string shape = node.has("shape")
                                ? node.child("shape").one_of({"box", "prism", "polyhedron", "mesh"})
                                : std::string("box");
  object.shape = shape == "box"     ? ShapeKind::kBox
                 : shape == "prism" ? ShapeKind::kPrism
                                    : ShapeKind::kPolyhedron;
  if (object.shape == ShapeKind::kPolyhedron) {
    read_polyhedron(node, object);
    return object;
  }
  if (node.has("vertices")) {
    refuse_keys_of_other_shapes(node, shape, shape == "box" ? "'size'" : "'polygon' and 'height'");
  }
  if (object.shape == ShapeKind::kBox) {
    if (node.has("polygon") || node.has("height"))
      refuse_keys_of_other_shapes(node, "box", "'size' [sx, sy, sz]");
    if (auto size = node.optional_child("size")) object.size = read_positive_size3(*size);
    return object;
  }
  if (node.has("size")) refuse_keys_of_other_shapes(node, "prism", "'polygon' and 'height'");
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

// A box ('size') by default; "shape": "polyhedron" takes 'vertices' and "shape": "mesh" takes
// 'file', 'scale' and 'convex_hull', as the object does.
Obstacle read_obstacle(const JsonNode& node) {
  Obstacle obstacle;
  node.require_object(
      {"shape", "center", "size", "yaw", "vertices", "file", "scale", "convex_hull"});
  obstacle.center = read_vector2(node.child("center"));
  if (auto v = node.optional_child("yaw")) obstacle.yaw = v->number();
  const std::string shape = node.has("shape")
                                ? node.child("shape").one_of({"box", "polyhedron", "mesh"})
                                : std::string("box");
  const std::vector<std::string_view> keys_of_shape =
      shape == "box"          ? std::vector<std::string_view>{"size"}
      : shape == "polyhedron" ? std::vector<std::string_view>{"vertices"}
                              : std::vector<std::string_view>{"file", "scale", "convex_hull"};
  for (const std::string_view key : {"size", "vertices", "file", "scale", "convex_hull"}) {
    if (node.has(key) &&
        std::find(keys_of_shape.begin(), keys_of_shape.end(), key) == keys_of_shape.end()) {
      node.child(key).fail("no such key on an obstacle of shape \"" + shape +
                           "\" (a box takes 'size', a polyhedron 'vertices', a mesh 'file', "
                           "'scale' and 'convex_hull')");
    }
  }
  if (shape == "box") {
    obstacle.size = read_positive_size3(node.child("size"));
  } else if (shape == "polyhedron") {
    obstacle.vertices = read_hull_points(node.child("vertices"));
  } else {
    obstacle.vertices = read_mesh_hull(node);
  }
  return obstacle;
}

StepRules read_step_rules(const JsonNode& node) {
  StepRules rules;
  node.require_object({"pinch_ceilings", "horizontal_finger_friction", "pushers_carry_the_drag",
                       "drag_friction_fraction", "determinate_forces", "determinate_support",
                       "direction_tolerance_deg", "min_z"});
  if (auto v = node.optional_child("pinch_ceilings")) rules.pinch_ceilings = v->boolean();
  if (auto v = node.optional_child("horizontal_finger_friction")) {
    rules.horizontal_finger_friction = v->boolean();
  }
  if (auto v = node.optional_child("pushers_carry_the_drag")) {
    rules.pushers_carry_the_drag = v->boolean();
  }
  if (auto v = node.optional_child("drag_friction_fraction")) {
    rules.drag_friction_fraction = v->in_range(0.0, 1.0);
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

double ObjectSpec::object_height() const {
  switch (shape) {
    case ShapeKind::kBox:
      return size.z();
    case ShapeKind::kPrism:
      return height;
    case ShapeKind::kPolyhedron:
      break;
  }
  double highest = 0.0;
  for (const Eigen::Vector3d& v : vertices) highest = std::max(highest, v.z());
  return highest;
}

Scene load_scene(const std::filesystem::path& path) {
  return parse_scene(read_json_file(path), path.string());
}

namespace {

json points_to_json(const std::vector<Eigen::Vector3d>& points) {
  json array = json::array();
  for (const auto& p : points) array.push_back({p.x(), p.y(), p.z()});
  return array;
}

}  // namespace

json scene_to_json(const Scene& scene) {
  json object;
  if (scene.object.shape == ShapeKind::kBox) {
    object = {{"shape", "box"},
              {"size", {scene.object.size.x(), scene.object.size.y(), scene.object.size.z()}}};
  } else if (scene.object.shape == ShapeKind::kPolyhedron) {
    object = {{"shape", "polyhedron"}, {"vertices", points_to_json(scene.object.vertices)}};
  } else {
    json polygon = json::array();
    for (const auto& p : scene.object.polygon) polygon.push_back({p.x(), p.y()});
    object = {{"shape", "prism"}, {"polygon", polygon}, {"height", scene.object.height}};
  }
  object["mass"] = scene.object.mass;
  json obstacles = json::array();
  for (const auto& o : scene.obstacles) {
    json obstacle = {{"center", {o.center.x(), o.center.y()}}, {"yaw", o.yaw}};
    if (o.is_polyhedron()) {
      obstacle["shape"] = "polyhedron";
      obstacle["vertices"] = points_to_json(o.vertices);
    } else {
      obstacle["size"] = {o.size.x(), o.size.y(), o.size.z()};
    }
    obstacles.push_back(std::move(obstacle));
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
          {"pushers_carry_the_drag", p.rules.pushers_carry_the_drag},
          {"drag_friction_fraction", p.rules.drag_friction_fraction},
          {"determinate_forces", p.rules.determinate_forces},
          {"determinate_support", p.rules.determinate_support},
          {"direction_tolerance_deg", p.rules.direction_tolerance_deg},
          {"min_z", p.rules.min_z}}}}},
  };
}

}  // namespace graspless
