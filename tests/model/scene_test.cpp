#include "graspless/model/scene.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace graspless {
namespace {

using nlohmann::json;

const std::string kAssets = std::string(GRASPLESS_SOURCE_DIR) + "/assets/scenes/";

TEST(Scenes, ShippedScenesLoad) {
  for (const char* name :
       {"plan_a.json", "plan_b.json", "plan_a_lying.json", "plan_b_lying.json"}) {
    EXPECT_NO_THROW(load_scene(kAssets + name)) << name;
  }
  const Scene b = load_scene(kAssets + "plan_b.json");
  ASSERT_EQ(b.obstacles.size(), 1u);
  EXPECT_EQ(b.obstacles[0].size, Eigen::Vector3d(40, 5, 10));
  EXPECT_EQ(load_scene(kAssets + "plan_a_lying.json").object.size, Eigen::Vector3d(10, 5, 5));
}

TEST(Scenes, MissingKeysTakeThePapersValues) {
  const Scene scene = parse_scene(json::object(), "empty.json");
  EXPECT_EQ(scene.object.size, Eigen::Vector3d(5, 5, 10));
  EXPECT_DOUBLE_EQ(scene.planner.z_min, 0.5);
  EXPECT_DOUBLE_EQ(scene.planner.weights.z(), (50 / kPi) * (50 / kPi));
  EXPECT_DOUBLE_EQ(scene.planner.step, 0.1);
  EXPECT_DOUBLE_EQ(scene.friction.object_finger, 0.7);
  EXPECT_EQ(scene.friction.cone_edges, 8);
  EXPECT_DOUBLE_EQ(scene.fingers.max_normal_force, 50);
}

TEST(Scenes, RoundTripThroughJson) {
  const Scene scene = load_scene(kAssets + "plan_b.json");
  const json once = scene_to_json(scene);
  EXPECT_EQ(scene_to_json(parse_scene(once, "again")), once);
}

TEST(Scenes, StepRulesAreOnByDefaultAndEachCanBeSwitchedOff) {
  const StepRules defaults = parse_scene(json::object(), "empty.json").planner.rules;
  EXPECT_TRUE(defaults.pinch_ceilings);
  EXPECT_TRUE(defaults.horizontal_finger_friction);
  EXPECT_TRUE(defaults.pushers_carry_the_drag);
  EXPECT_DOUBLE_EQ(defaults.drag_friction_fraction, 0.8);
  EXPECT_TRUE(defaults.determinate_forces);
  EXPECT_TRUE(defaults.determinate_support);
  EXPECT_DOUBLE_EQ(defaults.direction_tolerance_deg, 10.0);
  EXPECT_DOUBLE_EQ(defaults.min_z, 1.0);
  const json off = {{"planner",
                     {{"step_rules",
                       {{"pinch_ceilings", false},
                        {"horizontal_finger_friction", false},
                        {"pushers_carry_the_drag", false},
                        {"drag_friction_fraction", 1.0},
                        {"determinate_forces", false},
                        {"determinate_support", false},
                        {"direction_tolerance_deg", 0.0},
                        {"min_z", 0.0}}}}}};
  const Scene scene = parse_scene(off, "off.json");
  EXPECT_FALSE(scene.planner.rules.pinch_ceilings);
  EXPECT_FALSE(scene.planner.rules.horizontal_finger_friction);
  EXPECT_FALSE(scene.planner.rules.pushers_carry_the_drag);
  EXPECT_DOUBLE_EQ(scene.planner.rules.drag_friction_fraction, 1.0);
  EXPECT_FALSE(scene.planner.rules.determinate_forces);
  EXPECT_FALSE(scene.planner.rules.determinate_support);
  EXPECT_DOUBLE_EQ(scene.planner.rules.direction_tolerance_deg, 0.0);
  EXPECT_DOUBLE_EQ(scene.planner.rules.min_z, 0.0);
  EXPECT_EQ(scene_to_json(scene)["planner"]["step_rules"], off["planner"]["step_rules"]);
}

// Each bad scene must be refused with a message naming the file and the key.
struct BadScene {
  std::string patch;  // JSON merged into a valid scene
  std::string key;    // expected in the message
};

class BadScenes : public ::testing::TestWithParam<BadScene> {};

TEST_P(BadScenes, AreRefusedNamingTheKey) {
  json document = json::object();
  document.merge_patch(json::parse(GetParam().patch));
  try {
    parse_scene(document, "bad.json");
    FAIL() << "accepted " << GetParam().patch;
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("bad.json"), std::string::npos) << message;
    EXPECT_NE(message.find(GetParam().key), std::string::npos) << message;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Input, BadScenes,
    ::testing::Values(
        BadScene{R"({"colour": 1})", "colour"},
        BadScene{R"({"object": {"size": [5, -5, 10]}})", "object.size[1]"},
        BadScene{R"({"object": {"size": [5, 5]}})", "object.size"},
        BadScene{R"({"object": {"size": "big"}})", "object.size"},
        BadScene{R"({"object": {"mass": 0}})", "object.mass"},
        BadScene{R"({"object": {"shape": "sphere"}})", "object.shape"},
        BadScene{R"({"object": {"shape": "prism", "polygon": [[0,0],[1,0]], "height": 1}})",
                 "object.polygon"},
        BadScene{R"({"object": {"shape": "prism", "polygon": [[-1,-1],[-1,1],[1,1],[1,-1]],
                 "height": 5}})",
                 "object.polygon"},
        BadScene{R"({"object": {"shape": "prism", "polygon": [[-3,-3],[3,-3],[0,0],[3,3],[-3,3]],
                 "height": 5}})",
                 "object.polygon"},
        BadScene{R"({"object": {"shape": "prism", "polygon": [[0,0],[4,0],[4,4],[0,4]],
                 "height": 5}})",
                 "object.polygon"},
        BadScene{R"({"fingers": {"radius": -1}})", "fingers.radius"},
        BadScene{R"({"fingers": {"count": 0}})", "fingers.count"},
        BadScene{R"({"fingers": {"count": 2.5}})", "fingers.count"},
        BadScene{R"({"fingers": {"edge_margin": 3}})", "fingers"},
        BadScene{R"({"friction": {"object_floor": 0}})", "friction.object_floor"},
        BadScene{R"({"friction": {"cone_edges": 2}})", "friction.cone_edges"},
        BadScene{R"({"gravity": "down"})", "gravity"},
        BadScene{R"({"field": {"size": [100, 0]}})", "field.size[1]"},
        BadScene{R"({"start": [200, 10, 0]})", "start"},
        BadScene{R"({"start": [1, 10, 0]})", "start"}, BadScene{R"({"goal": [10, 10]})", "goal"},
        BadScene{R"({"obstacles": [{"center": [50, 50], "size": [10, 10, 10]}]})", "goal"},
        BadScene{R"({"obstacles": [{"center": [50, 50], "size": [10, 0, 10]}]})",
                 "obstacles[0].size[1]"},
        BadScene{R"({"obstacles": [{"centre": [50, 50]}]})", "obstacles[0].centre"},
        // Polyhedral obstacles: too few points, hovering, keys of another shape.
        BadScene{R"({"obstacles": [{"shape": "polyhedron", "center": [80, 80],
                 "vertices": [[0,0,0],[1,0,0],[0,1,0]]}]})",
                 "obstacles[0].vertices"},
        BadScene{R"({"obstacles": [{"shape": "polyhedron", "center": [80, 80],
                 "vertices": [[0,0,1],[1,0,1],[0,1,1],[0,0,2]]}]})",
                 "obstacles[0].vertices"},
        BadScene{R"({"obstacles": [{"shape": "polyhedron", "center": [80, 80], "size": [1, 1, 1],
                 "vertices": [[0,0,0],[1,0,0],[0,1,0],[0,0,1]]}]})",
                 "obstacles[0].size"},
        BadScene{R"({"obstacles": [{"center": [80, 80], "vertices": [[0,0,0],[1,0,0],[0,1,0],
                 [0,0,1]]}]})",
                 "obstacles[0].vertices"},
        BadScene{R"({"obstacles": [{"shape": "cone", "center": [80, 80]}]})", "obstacles[0].shape"},
        BadScene{R"({"obstacles": [{"shape": "mesh", "center": [80, 80],
                 "file": "no-such-mesh.obj"}]})",
                 "obstacles[0].file"},
        BadScene{R"({"obstacles": [{"shape": "polyhedron", "center": [50, 50],
                 "vertices": [[-5,-5,0],[5,-5,0],[5,5,0],[-5,5,0],[0,0,3]]}]})",
                 "goal"},
        BadScene{R"({"planner": {"p_regrasp": 1.5}})", "planner.p_regrasp"},
        BadScene{R"({"planner": {"initial_candidates": 5}})", "planner.initial_candidates"},
        BadScene{R"({"planner": {"profile": "magic"}})", "planner.profile"},
        BadScene{R"({"planner": {"seed": -1}})", "planner.seed"},
        BadScene{R"({"planner": {"time_limit_s": 0}})", "planner.time_limit_s"},
        BadScene{R"({"planner": {"step_rules": {"determinate_support": 1}}})",
                 "planner.step_rules.determinate_support"},
        BadScene{R"({"planner": {"step_rules": {"direction_tolerance_deg": 50}}})",
                 "planner.step_rules.direction_tolerance_deg"},
        BadScene{R"({"planner": {"step_rules": {"min_z": -1}}})", "planner.step_rules.min_z"},
        BadScene{R"({"planner": {"step_rules": {"tipping": false}}})",
                 "planner.step_rules.tipping"},
        BadScene{R"({"planner": {"step_rules": {"pushers_carry_the_drag": 0}}})",
                 "planner.step_rules.pushers_carry_the_drag"},
        BadScene{R"({"planner": {"step_rules": {"drag_friction_fraction": 1.2}}})",
                 "planner.step_rules.drag_friction_fraction"},
        // Polyhedra: too few points, a plane, a hull that does not rest in z = 0, one resting on
        // a vertex, keys of another shape, a point that is not a point.
        BadScene{R"({"object": {"shape": "polyhedron", "vertices": [[0,0,0],[1,0,0],[0,1,0]]}})",
                 "object.vertices"},
        BadScene{R"({"object": {"shape": "polyhedron",
                 "vertices": [[0,0,0],[4,0,0],[4,4,0],[0,4,0],[2,2,0]]}})",
                 "object.vertices"},
        BadScene{R"({"object": {"shape": "polyhedron",
                 "vertices": [[0,0,1],[4,0,1],[4,4,1],[0,4,1],[2,2,5]]}})",
                 "z = 0"},
        BadScene{R"({"object": {"shape": "polyhedron",
                 "vertices": [[0,0,0],[4,0,3],[0,4,3],[-4,0,3],[0,-4,3]]}})",
                 "at a vertex or an edge"},
        BadScene{R"({"object": {"shape": "polyhedron", "size": [1, 1, 1],
                 "vertices": [[0,0,0],[4,0,0],[0,4,0],[0,0,4]]}})",
                 "object"},
        BadScene{
            R"({"object": {"shape": "polyhedron", "vertices": [[0,0,0],[4,0,0],[0,4,0],[0,0]]}})",
            "object.vertices[3]"},
        BadScene{R"({"object": {"shape": "box", "vertices": [[0,0,0],[4,0,0],[0,4,0],[0,0,4]]}})",
                 "object"}));

TEST(Scenes, NonFiniteNumbersAreRefused) {
  // 1e999 overflows the parser's double.
  const std::string path = ::testing::TempDir() + "inf.json";
  FILE* file = std::fopen(path.c_str(), "w");
  std::fputs("{\"gravity\": 1e999}", file);
  std::fclose(file);
  EXPECT_THROW(load_scene(path), InputError);
  EXPECT_THROW(parse_scene(json{{"gravity", std::numeric_limits<double>::infinity()}}, "inf"),
               InputError);
}

TEST(Scenes, UnreadableAndMalformedFiles) {
  EXPECT_THROW(load_scene("/nonexistent/scene.json"), InputError);
  const std::string path = ::testing::TempDir() + "truncated.json";
  FILE* file = std::fopen(path.c_str(), "w");
  std::fputs("{\"object\": {\"size\": [5, 5", file);
  std::fclose(file);
  try {
    load_scene(path);
    FAIL();
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find(path), std::string::npos);
  }
}

TEST(Scenes, ConvexPrismIsAccepted) {
  const json document = json::parse(
      R"({"object": {"shape": "prism", "polygon": [[-3,-3],[3,-3],[3,3],[-3,3]], "height": 4}})");
  const Scene scene = parse_scene(document, "prism.json");
  EXPECT_EQ(scene.object.shape, ShapeKind::kPrism);
  EXPECT_EQ(scene.object.polygon.size(), 4u);
}

// A wedge: the hull of its six corners, resting on its 6 x 4 base, 3 high at x = -3, 0 at x = 3.
TEST(Scenes, PolyhedronIsReadAndWrittenBack) {
  const json document = json::parse(R"({"object": {"shape": "polyhedron", "mass": 2,
      "vertices": [[-3,-2,0],[3,-2,0],[3,2,0],[-3,2,0],[-3,-2,3],[-3,2,3]]}})");
  const Scene scene = parse_scene(document, "wedge.json");
  EXPECT_EQ(scene.object.shape, ShapeKind::kPolyhedron);
  EXPECT_EQ(scene.object.vertices.size(), 6u);
  EXPECT_DOUBLE_EQ(scene.object.object_height(), 3.0);
  const json written = scene_to_json(scene);
  EXPECT_EQ(written["object"]["shape"], "polyhedron");
  EXPECT_EQ(written["object"]["vertices"], document["object"]["vertices"]);
  EXPECT_EQ(parse_scene(written, "again.json").object.vertices, scene.object.vertices);
}

}  // namespace
}  // namespace graspless
