// Bad scene and plan files, category by category: each must be refused with an
// InputError whose message names the file, the key and what would be accepted.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "graspless/model/plan.hpp"
#include "graspless/model/scene.hpp"

namespace graspless {
namespace {

using nlohmann::json;

struct BadText {
  std::string text;                  // the whole file
  std::vector<std::string> message;  // each must appear in the error
};

std::ostream& operator<<(std::ostream& stream, const BadText& bad) { return stream << bad.text; }

std::string refusal(const std::string& text, bool as_plan) {
  try {
    const json document = parse_json_text(text, "bad.json");
    if (as_plan) {
      parse_plan(document, "bad.json");
    } else {
      parse_scene(document, "bad.json");
    }
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

void expect_refused(const BadText& bad, bool as_plan) {
  const std::string message = refusal(bad.text, as_plan);
  ASSERT_FALSE(message.empty()) << "accepted: " << bad.text;
  EXPECT_NE(message.find("bad.json"), std::string::npos) << message;
  for (const std::string& part : bad.message) {
    EXPECT_NE(message.find(part), std::string::npos) << "'" << part << "' not in: " << message;
  }
}

class MalformedSceneText : public ::testing::TestWithParam<BadText> {};

TEST_P(MalformedSceneText, IsRefusedNamingWhereItBroke) { expect_refused(GetParam(), false); }

// The JSON reader itself refuses these, before any key is checked; the message still says where.
INSTANTIATE_TEST_SUITE_P(
    Json, MalformedSceneText,
    ::testing::Values(
        BadText{R"({"gravity": 1e999})", {"key 'gravity'", "finite number", "1e999"}},
        BadText{R"({"object": {"mass": -1e999}})", {"key 'object.mass'", "finite number"}},
        BadText{R"({"object": {"size": [5, 1e999, 10]}})", {"key 'object.size[1]'", "finite"}},
        BadText{R"({"obstacles": [{"center": [1, 2]}, {"center": [1e400, 2]}]})",
                {"key 'obstacles[1].center[0]'", "finite"}},
        BadText{R"({"fingers": {"radius": 1e999}})", {"key 'fingers.radius'", "finite"}},
        BadText{R"({"friction": {"object_finger": 1e999}})",
                {"key 'friction.object_finger'", "finite"}},
        BadText{R"({"fingers": {"max_normal_force": 2e308}})",
                {"key 'fingers.max_normal_force'", "finite"}},
        BadText{R"({"object": {"size": [5, 5)", {"not valid JSON", "object.size"}},
        BadText{R"({"start": [10, 10, 0],)", {"not valid JSON"}},
        BadText{"", {"not valid JSON", "(top level)"}},
        BadText{R"({"gravity": 9.8} trailing)", {"not valid JSON"}},
        BadText{R"({"gravity": NaN})", {"not valid JSON", "gravity"}},
        BadText{R"({"gravity": Infinity})", {"not valid JSON", "gravity"}},
        BadText{"{\"name\": \"\xff\"}", {"not valid JSON", "name"}}));

class BadSceneValue : public ::testing::TestWithParam<BadText> {};

TEST_P(BadSceneValue, IsRefusedNamingKeyAndAccepted) { expect_refused(GetParam(), false); }

INSTANTIATE_TEST_SUITE_P(
    Types, BadSceneValue,
    ::testing::Values(BadText{R"([1, 2])", {"(top level)", "an object"}},
                      BadText{R"({"object": []})", {"key 'object'", "an object"}},
                      BadText{R"({"object": {"mass": "heavy"}})", {"object.mass", "a number"}},
                      BadText{R"({"object": {"mass": true}})", {"object.mass", "a number"}},
                      BadText{R"({"fingers": {"count": "two"}})", {"fingers.count", "integer"}},
                      BadText{R"({"field": {"size": [100, null]}})", {"field.size[1]", "number"}},
                      BadText{R"({"start": "origin"})", {"key 'start'", "array of 3"}},
                      BadText{R"({"obstacles": {"center": [1, 2]}})", {"obstacles", "an array"}},
                      BadText{R"({"planner": {"max_iterations": 1.5}})",
                              {"planner.max_iterations", "integer"}},
                      BadText{R"({"planner": {"seed": 18446744073709551616}})",
                              {"planner.seed", "non-negative integer"}},
                      BadText{R"({"name": 7})", {"key 'name'", "a string"}}));

INSTANTIATE_TEST_SUITE_P(
    NonPositive, BadSceneValue,
    ::testing::Values(
        BadText{R"({"object": {"size": [0, 5, 10]}})", {"object.size[0]", "positive"}},
        BadText{R"({"object": {"mass": -1}})", {"object.mass", "positive"}},
        BadText{R"({"fingers": {"radius": 0}})", {"fingers.radius", "positive"}},
        BadText{R"({"fingers": {"max_normal_force": -5}})",
                {"fingers.max_normal_force", "positive"}},
        BadText{R"({"fingers": {"edge_margin": -0.1}})", {"fingers.edge_margin", ">= 0"}},
        BadText{R"({"friction": {"object_finger": 0}})", {"friction.object_finger", "positive"}},
        BadText{R"({"friction": {"object_floor": -0.5}})", {"friction.object_floor", "positive"}},
        BadText{R"({"gravity": 0})", {"gravity", "positive"}},
        BadText{R"({"field": {"size": [-100, 100]}})", {"field.size[0]", "positive"}},
        BadText{R"({"object": {"shape": "prism", "polygon": [[-1,-1],[1,-1],[1,1],[-1,1]],
                   "height": 0}})",
                {"object.height", "positive"}},
        BadText{R"({"planner": {"step": 0}})", {"planner.step", "positive"}},
        BadText{R"({"planner": {"weights": [1, 0, 1]}})", {"planner.weights[1]", "positive"}},
        BadText{R"({"planner": {"max_iterations": 0}})", {"planner.max_iterations", "integer"}},
        BadText{R"({"planner": {"goal_bias": -0.1}})", {"planner.goal_bias", "[0, 1]"}},
        BadText{R"({"planner": {"R_f": 2}})", {"planner.R_f", "[0, 1]"}},
        BadText{R"({"fingers": {"count": 9}})", {"fingers.count", "[1, 8]"}}));

INSTANTIATE_TEST_SUITE_P(
    Polygons, BadSceneValue,
    ::testing::Values(
        // Clockwise order of a valid square.
        BadText{R"({"object": {"shape": "prism", "polygon": [[-2,-2],[-2,2],[2,2],[2,-2]],
                   "height": 4}})",
                {"object.polygon", "counter-clockwise"}},
        // A dart: counter-clockwise overall, one reflex vertex.
        BadText{R"({"object": {"shape": "prism",
                   "polygon": [[-3,-3],[0,-1],[3,-3],[0,4]], "height": 4}})",
                {"object.polygon", "convex", "vertex 1"}},
        // Three collinear vertices.
        BadText{R"({"object": {"shape": "prism",
                   "polygon": [[-2,-2],[0,-2],[2,-2],[2,2],[-2,2]], "height": 4}})",
                {"object.polygon", "convex"}},
        // All on one line: no area.
        BadText{R"({"object": {"shape": "prism", "polygon": [[-1,0],[0,0],[1,0]], "height": 4}})",
                {"object.polygon", "positive area"}},
        BadText{R"({"object": {"shape": "prism", "polygon": [[-1,-1],[1,-1]], "height": 4}})",
                {"object.polygon", "at least 3"}},
        BadText{R"({"object": {"shape": "prism", "polygon": [[-1,-1,0],[1,-1,0],[0,1,0]],
                   "height": 4}})",
                {"object.polygon[0]", "array of 2"}},
        BadText{R"({"object": {"shape": "prism", "height": 4}})", {"object.polygon", "missing"}},
        // Finite coordinates whose centroid overflows to NaN, which no comparison rejects.
        BadText{R"({"object": {"shape": "prism",
                   "polygon": [[1e150, 0], [0, 1e150], [-1e150, 0], [0, -1e150]], "height": 1}})",
                {"object.polygon", "centroid"}}));

INSTANTIATE_TEST_SUITE_P(
    Placement, BadSceneValue,
    ::testing::Values(
        BadText{R"({"start": [-5, 10, 0]})", {"key 'start'", "inside the field"}},
        BadText{R"({"start": [98, 50, 0]})", {"key 'start'", "inside the field"}},
        BadText{R"({"goal": [50, 150, 0]})", {"key 'goal'", "inside the field"}},
        BadText{R"({"goal": [50, 2, 0.7]})", {"key 'goal'", "inside the field"}},
        BadText{R"({"obstacles": [{"center": [10, 12], "size": [4, 4, 4]}]})",
                {"key 'start'", "overlaps no obstacle"}},
        BadText{R"({"goal": [70, 70, 0], "obstacles": [{"center": [72, 70], "size": [2, 2, 2]}]})",
                {"key 'goal'", "overlaps no obstacle"}},
        // A missing start is the paper's (10, 10, 0); a small field leaves it outside.
        BadText{R"({"field": {"size": [8, 8]}})", {"key 'start'", "not given", "inside"}}));

INSTANTIATE_TEST_SUITE_P(
    Fingers, BadSceneValue,
    ::testing::Values(
        // One candidate on each of the five usable faces cannot host six fingers.
        BadText{R"({"fingers": {"count": 6}, "planner": {"initial_candidates": 1}})",
                {"fingers.count", "at most 5", "initial_candidates = 1", "got 6"}},
        // A thin plate: only its top carries a finger of radius 1 with this margin.
        BadText{R"({"object": {"size": [5, 5, 1.2]}, "fingers": {"count": 2},
                   "planner": {"initial_candidates": 1}})",
                {"fingers.count", "at most 1"}},
        BadText{R"({"fingers": {"edge_margin": 2.6}})", {"key 'fingers'", "no face"}}));

INSTANTIATE_TEST_SUITE_P(
    UnknownKeys, BadSceneValue,
    ::testing::Values(
        BadText{R"({"objects": {}})", {"unknown key 'objects'", "accepted keys", "object"}},
        BadText{R"({"object": {"colour": "red"}})", {"unknown key 'object.colour'", "mass"}},
        BadText{R"({"fingers": {"radius": 1, "stiffness": 3}})",
                {"unknown key 'fingers.stiffness'", "edge_margin"}},
        BadText{R"({"friction": {"object_obstacle": 0.3}})",
                {"unknown key 'friction.object_obstacle'", "cone_edges"}},
        BadText{R"({"field": {"size": [100, 100], "walls": true}})",
                {"unknown key 'field.walls'", "size"}},
        BadText{R"({"obstacles": [{"center": [80, 80], "size": [1, 1, 1], "height": 3}]})",
                {"unknown key 'obstacles[0].height'", "yaw"}},
        BadText{R"({"planner": {"time_limit": 5}})",
                {"unknown key 'planner.time_limit'", "time_limit_s"}},
        BadText{R"({"object": {"shape": "box", "polygon": [[0, 0]]}})",
                {"object", "'polygon' and 'height' belong to"}}));

// A plan written by the planner, then broken one way at a time.
json sample_plan() {
  Plan plan;
  plan.reached = true;
  plan.seed = 7;
  const std::vector<PlannedFinger> pinch{{{0, 0, -2}, {ControlMode::kForce, 30.0}},
                                         {{1, 0, -2}, {ControlMode::kPosition, 0.0}}};
  plan.path.push_back({WaypointAction::kStart, plan.scene.start, pinch, std::nullopt});
  Pose next = plan.scene.start;
  next.y += 0.1;
  plan.path.push_back({WaypointAction::kMove, next, pinch, 10.0});
  return plan_to_json(plan);
}

struct BadPlan {
  std::string what;
  json::json_pointer key;
  json value;
  std::vector<std::string> message;
};

std::ostream& operator<<(std::ostream& stream, const BadPlan& bad) { return stream << bad.what; }

class BadPlans : public ::testing::TestWithParam<BadPlan> {};

TEST_P(BadPlans, AreRefusedNamingKeyAndAccepted) {
  json document = sample_plan();
  ASSERT_NO_THROW(parse_plan(document, "good.json"));
  document[GetParam().key] = GetParam().value;
  expect_refused({document.dump(), GetParam().message}, true);
}

INSTANTIATE_TEST_SUITE_P(
    Plan, BadPlans,
    ::testing::Values(
        BadPlan{"other format",
                json::json_pointer("/format"),
                "graspless-trace",
                {"key 'format'", "\"graspless-plan\"", "not a graspless plan"}},
        BadPlan{"format of the wrong type",
                json::json_pointer("/format"),
                1,
                {"key 'format'", "graspless-plan"}},
        BadPlan{"newer version",
                json::json_pointer("/version"),
                4,
                {"key 'version'", "an integer in [1, 3]", "got 4"}},
        BadPlan{
            "version as text", json::json_pointer("/version"), "2", {"key 'version'", "[1, 3]"}},
        BadPlan{"unknown key",
                json::json_pointer("/comment"),
                "hand-edited",
                {"unknown key 'comment'", "path"}},
        BadPlan{"unknown stats key",
                json::json_pointer("/stats/wall_time_s"),
                1.0,
                {"unknown key 'stats.wall_time_s'", "cpu_time_s"}},
        BadPlan{"unknown finger key",
                json::json_pointer("/path/1/fingers/0/speed"),
                1.0,
                {"unknown key 'path[1].fingers[0].speed'", "normal_force"}},
        BadPlan{"unknown status",
                json::json_pointer("/status"),
                "done",
                {"key 'status'", "\"reached\""}},
        BadPlan{"failed without a reason",
                json::json_pointer("/status"),
                "failed",
                {"key 'reason' is missing"}},
        BadPlan{"negative seed", json::json_pointer("/seed"), -1, {"key 'seed'", "non-negative"}},
        BadPlan{"negative CPU time",
                json::json_pointer("/stats/cpu_time_s"),
                -0.5,
                {"stats.cpu_time_s", ">= 0"}},
        BadPlan{"unknown action",
                json::json_pointer("/path/1/action"),
                "jump",
                {"path[1].action", "\"regrasp\""}},
        BadPlan{"pose outside the field",
                json::json_pointer("/path/1/pose/0"),
                250.0,
                {"path[1].pose", "inside the scene's field", "[0, 100]"}},
        BadPlan{"pose of two numbers",
                json::json_pointer("/path/1/pose"),
                json::array({1, 2}),
                {"path[1].pose", "array of 3"}},
        BadPlan{"bottom face does not exist",
                json::json_pointer("/path/0/fingers/0/face"),
                6,
                {"path[0].fingers[0].face", "[0, 5]"}},
        BadPlan{"location far off its face",
                json::json_pointer("/path/0/fingers/1/v"),
                1e300,
                {"path[0].fingers[1].v", "a number in [-5, 5]"}},
        BadPlan{"negative commanded force",
                json::json_pointer("/path/1/fingers/0/normal_force"),
                -3.0,
                {"path[1].fingers[0].normal_force", ">= 0"}},
        BadPlan{"position finger with a force",
                json::json_pointer("/path/1/fingers/1/normal_force"),
                5.0,
                {"path[1].fingers[1].normal_force", "null for a position-controlled finger"}},
        BadPlan{"z as text", json::json_pointer("/path/1/z"), "high", {"path[1].z", "a number"}},
        BadPlan{
            "three fingers for a two-finger scene",
            json::json_pointer("/path/1/fingers/2"),
            json{{"face", 2}, {"u", 0}, {"v", 0}, {"mode", "position"}, {"normal_force", nullptr}},
            {"path[1].fingers", "2 fingers"}},
        BadPlan{"bad scene inside",
                json::json_pointer("/scene/object/mass"),
                0,
                {"key 'scene'", "object.mass", "positive"}}));

TEST(BadPlanText, OverflowingNumberNamesTheKey) {
  std::string text = sample_plan().dump();
  const std::string z = "\"z\":10.0";
  const auto at = text.find(z);
  ASSERT_NE(at, std::string::npos) << text;
  text.replace(at, z.size(), "\"z\":1e999");
  expect_refused({text, {"key 'path[1].z'", "finite number", "1e999"}}, true);
}

TEST(BadPlanText, TruncatedFileIsRefused) {
  const std::string text = sample_plan().dump();
  for (std::size_t length : {std::size_t{0}, std::size_t{1}, text.size() / 3, text.size() - 1}) {
    expect_refused({text.substr(0, length), {"not valid JSON"}}, true);
  }
}

}  // namespace
}  // namespace graspless
