// Bad input on every path into the command line: scene, plan and trace files and the
// arguments themselves. Each must end with exit code 2 and a message that names the file or the
// option, the key and what would be accepted.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "command_runner.hpp"

namespace {

namespace fs = std::filesystem;
using graspless::testing::CommandResult;
using graspless::testing::run_graspless;
using nlohmann::json;

struct Case {
  std::string name;
  std::string arguments;              // {dir} is replaced by the test's directory
  std::vector<std::string> expected;  // each must appear in the output
};

std::ostream& operator<<(std::ostream& stream, const Case& c) { return stream << c.name; }

std::string replace_all(std::string text, const std::string& from, const std::string& to) {
  for (auto at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size())) {
    text.replace(at, from.size(), to);
  }
  return text;
}

void write_file(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

json read_json(const fs::path& path) {
  std::ifstream stream(path);
  return json::parse(stream);
}

// One directory for the whole suite: a tiny problem planned and replayed once (well under a
// second), and every broken file derived from those.
class BadInputCli : public ::testing::TestWithParam<Case> {
 public:
  static void SetUpTestSuite() {
    // One directory per process: ctest runs each case as its own process, several at a time.
    dir_ =
        fs::path(::testing::TempDir()) / ("graspless_bad_input_cli_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    write_file(dir_ / "tiny.json", R"({"start": [10, 10, 0], "goal": [11, 10, 0]})");
    const CommandResult planned =
        run_graspless("plan " + path("tiny.json") + " -o " + path("plan.json"));
    ASSERT_EQ(planned.exit_code, 0) << planned.output;
    const CommandResult replayed =
        run_graspless("replay " + path("plan.json") + " -o " + path("trace.json"));
    ASSERT_EQ(replayed.exit_code, 0) << replayed.output;
    write_scenes();
    write_plans();
    write_traces();
  }

  static void TearDownTestSuite() { fs::remove_all(dir_); }

  static std::string path(const std::string& name) { return (dir_ / name).string(); }

 protected:
  static void write_scenes() {
    write_file(dir_ / "truncated_scene.json", R"({"object": {"size": [5, 5)");
    write_file(dir_ / "overflow_scene.json", R"({"friction": {"object_floor": 1e999}})");
    write_file(dir_ / "typed_scene.json", R"({"fingers": {"radius": "large"}})");
    write_file(dir_ / "zero_mass_scene.json", R"({"object": {"mass": 0}})");
    write_file(dir_ / "negative_force_scene.json", R"({"fingers": {"max_normal_force": -1}})");
    write_file(dir_ / "clockwise_scene.json",
               R"({"object": {"shape": "prism", "polygon": [[-2,-2],[-2,2],[2,2],[2,-2]],
                   "height": 4}})");
    write_file(dir_ / "dart_scene.json",
               R"({"object": {"shape": "prism", "polygon": [[-3,-3],[0,-1],[3,-3],[0,4]],
                   "height": 4}})");
    write_file(dir_ / "start_outside_scene.json", R"({"start": [1, 50, 0]})");
    write_file(dir_ / "goal_colliding_scene.json",
               R"({"obstacles": [{"center": [50, 52], "size": [6, 2, 3]}]})");
    write_file(dir_ / "many_fingers_scene.json",
               R"({"fingers": {"count": 7}, "planner": {"initial_candidates": 1}})");
    write_file(dir_ / "unknown_key_scene.json", R"({"planner": {"speedup": 2}})");
  }

  static void write_plans() {
    const json plan = read_json(dir_ / "plan.json");
    json other_format = plan;
    other_format["format"] = "graspless-validation";
    write_file(dir_ / "other_format_plan.json", other_format.dump());
    json newer = plan;
    newer["version"] = 4;
    write_file(dir_ / "newer_plan.json", newer.dump());
    json unknown = plan;
    unknown["notes"] = "edited";
    write_file(dir_ / "unknown_key_plan.json", unknown.dump());
    json outside = plan;
    outside["path"][3]["pose"][1] = -4.0;
    write_file(dir_ / "outside_plan.json", outside.dump());
    json bad_scene = plan;
    bad_scene["scene"]["friction"]["object_finger"] = -0.7;
    write_file(dir_ / "bad_scene_plan.json", bad_scene.dump());
    json failed = plan;
    failed["status"] = "failed";
    failed["reason"] = "time_limit";
    failed["path"] = json::array();
    write_file(dir_ / "failed_plan.json", failed.dump());
    const std::string text = plan.dump();
    write_file(dir_ / "truncated_plan.json", text.substr(0, text.size() / 2));
  }

  static void write_traces() {
    const json trace = read_json(dir_ / "trace.json");
    const std::string text = trace.dump();
    write_file(dir_ / "truncated_trace.json", text.substr(0, text.size() - 10));
    json newer = trace;
    newer["version"] = 4;
    write_file(dir_ / "newer_trace.json", newer.dump());
    json unknown = trace;
    unknown["samples"][2]["temperature"] = 20;
    write_file(dir_ / "unknown_key_trace.json", unknown.dump());
    json typed = trace;
    typed["samples"][1]["fingers"][0]["in_contact"] = "yes";
    write_file(dir_ / "typed_trace.json", typed.dump());
    json negative = trace;
    negative["time_step"] = -0.001;
    write_file(dir_ / "negative_step_trace.json", negative.dump());
    json other_plan = trace;
    other_plan["finger_count"] = 3;
    for (auto& sample : other_plan["samples"]) sample["fingers"].push_back(sample["fingers"][0]);
    write_file(dir_ / "other_plan_trace.json", other_plan.dump());
    std::string overflow = trace.dump();
    const std::string key = "\"time_step\":";
    const auto at = overflow.find(key);
    overflow.replace(at + key.size(), overflow.find(',', at) - at - key.size(), "1e999");
    write_file(dir_ / "overflow_trace.json", overflow);
  }

  static fs::path dir_;
};

fs::path BadInputCli::dir_;

TEST_P(BadInputCli, ExitsTwoNamingWhatIsWrong) {
  const Case& c = GetParam();
  const std::string arguments = replace_all(c.arguments, "{dir}", dir_.string());
  const CommandResult result = run_graspless(arguments);
  EXPECT_EQ(result.exit_code, 2) << arguments << "\n" << result.output;
  for (const std::string& part : c.expected) {
    EXPECT_NE(result.output.find(replace_all(part, "{dir}", dir_.string())), std::string::npos)
        << "'" << part << "' missing for: " << arguments << "\n"
        << result.output;
  }
  EXPECT_FALSE(fs::exists(dir_ / "never.json")) << arguments;
}

INSTANTIATE_TEST_SUITE_P(
    SceneFiles, BadInputCli,
    ::testing::Values(
        Case{"Truncated",
             "plan {dir}/truncated_scene.json -o {dir}/never.json",
             {"{dir}/truncated_scene.json", "not valid JSON", "object.size"}},
        Case{"Overflow",
             "plan {dir}/overflow_scene.json -o {dir}/never.json",
             {"overflow_scene.json", "friction.object_floor", "finite number", "1e999"}},
        Case{"WrongType",
             "plan {dir}/typed_scene.json -o {dir}/never.json",
             {"typed_scene.json", "fingers.radius", "a number", "\"large\""}},
        Case{"ZeroMass",
             "plan {dir}/zero_mass_scene.json -o {dir}/never.json",
             {"zero_mass_scene.json", "object.mass", "positive"}},
        Case{"NegativeForce",
             "verify {dir}/negative_force_scene.json --out {dir}/never",
             {"negative_force_scene.json", "fingers.max_normal_force", "positive"}},
        Case{"Clockwise",
             "plan {dir}/clockwise_scene.json -o {dir}/never.json",
             {"clockwise_scene.json", "object.polygon", "counter-clockwise"}},
        Case{"NotConvex",
             "bench {dir}/dart_scene.json --trials 1",
             {"dart_scene.json", "object.polygon", "convex"}},
        Case{"StartOutside",
             "plan {dir}/start_outside_scene.json -o {dir}/never.json",
             {"start_outside_scene.json", "'start'", "inside the field"}},
        Case{"GoalColliding",
             "plan {dir}/goal_colliding_scene.json -o {dir}/never.json",
             {"goal_colliding_scene.json", "'goal'", "overlaps no obstacle"}},
        Case{"TooManyFingers",
             "plan {dir}/many_fingers_scene.json -o {dir}/never.json",
             {"many_fingers_scene.json", "fingers.count", "at most 5", "got 7"}},
        Case{"UnknownKey",
             "plan {dir}/unknown_key_scene.json -o {dir}/never.json",
             {"unknown_key_scene.json", "planner.speedup", "accepted keys"}},
        Case{"Missing",
             "plan {dir}/absent.json -o {dir}/never.json",
             {"absent.json", "cannot open"}},
        Case{"Directory", "plan {dir} -o {dir}/never.json", {"{dir}", "not valid JSON"}},
        Case{"StabilityScene",
             "stability {dir}/clockwise_scene.json --pose 0 0 0 --step 1 0 0 --finger 1,0,0",
             {"clockwise_scene.json", "object.polygon"}}));

INSTANTIATE_TEST_SUITE_P(
    PlanFiles, BadInputCli,
    ::testing::Values(
        Case{"OtherFormat",
             "check-plan {dir}/other_format_plan.json",
             {"other_format_plan.json", "key 'format'", "\"graspless-plan\""}},
        Case{"NewerVersion",
             "check-plan {dir}/newer_plan.json",
             {"newer_plan.json", "key 'version'", "[1, 3]", "got 4"}},
        Case{"UnknownKey",
             "replay {dir}/unknown_key_plan.json -o {dir}/never.json",
             {"unknown_key_plan.json", "unknown key 'notes'"}},
        Case{"PoseOutsideTheField",
             "check-plan {dir}/outside_plan.json",
             {"outside_plan.json", "path[3].pose", "inside the scene's field"}},
        Case{"BadSceneInside",
             "render {dir}/bad_scene_plan.json --out {dir}/never",
             {"bad_scene_plan.json", "friction.object_finger", "positive"}},
        Case{"Truncated",
             "check-plan {dir}/truncated_plan.json",
             {"truncated_plan.json", "not valid JSON"}},
        Case{"ASceneIsNotAPlan", "check-plan {dir}/tiny.json", {"tiny.json", "'format'"}},
        Case{"AFailedPlanCannotBeReplayed",
             "replay {dir}/failed_plan.json -o {dir}/never.json",
             {"failed_plan.json", "key 'status'", "reached its goal"}},
        Case{"ValidateChecksThePlanToo",
             "validate {dir}/newer_plan.json {dir}/trace.json -o {dir}/never.json",
             {"newer_plan.json", "key 'version'"}}));

INSTANTIATE_TEST_SUITE_P(
    TraceFiles, BadInputCli,
    ::testing::Values(
        Case{"Truncated",
             "validate {dir}/plan.json {dir}/truncated_trace.json -o {dir}/never.json",
             {"truncated_trace.json", "not valid JSON"}},
        Case{"APlanIsNotATrace",
             "validate {dir}/plan.json {dir}/plan.json -o {dir}/never.json",
             {"plan.json", "key 'format'", "\"graspless-trace\""}},
        Case{"NewerVersion",
             "validate {dir}/plan.json {dir}/newer_trace.json -o {dir}/never.json",
             {"newer_trace.json", "key 'version'", "[2, 3]"}},
        Case{"UnknownKey",
             "validate {dir}/plan.json {dir}/unknown_key_trace.json -o {dir}/never.json",
             {"unknown_key_trace.json", "unknown key 'samples[2].temperature'"}},
        Case{"WrongType",
             "validate {dir}/plan.json {dir}/typed_trace.json -o {dir}/never.json",
             {"typed_trace.json", "samples[1].fingers[0].in_contact", "true or false"}},
        Case{"NegativeTimeStep",
             "validate {dir}/plan.json {dir}/negative_step_trace.json -o {dir}/never.json",
             {"negative_step_trace.json", "time_step", "positive"}},
        Case{"Overflow",
             "validate {dir}/plan.json {dir}/overflow_trace.json -o {dir}/never.json",
             {"overflow_trace.json", "key 'time_step'", "finite number"}},
        Case{"OfAnotherPlan",
             "validate {dir}/plan.json {dir}/other_plan_trace.json -o {dir}/never.json",
             {"finger_count", "finger slots"}},
        Case{"Missing",
             "validate {dir}/plan.json {dir}/absent.json -o {dir}/never.json",
             {"absent.json", "cannot open"}},
        Case{"RenderTrace",
             "render {dir}/plan.json --trace {dir}/newer_trace.json --out {dir}/never",
             {"newer_trace.json", "key 'version'"}}));

INSTANTIATE_TEST_SUITE_P(
    Arguments, BadInputCli,
    ::testing::Values(
        Case{"NoSubcommand", "", {"subcommand"}},
        Case{"UnknownSubcommand", "fly", {"unknown subcommand 'fly'", "plan", "verify"}},
        Case{"MisspelledSubcommand", "plann {dir}/tiny.json", {"'plann'", "did you mean 'plan'?"}},
        Case{"UnknownOption", "plan {dir}/tiny.json -o {dir}/never.json --speed 3", {"--speed"}},
        Case{"MissingOutput", "plan {dir}/tiny.json", {"--output", "required"}},
        Case{"ExtraPositional", "check-plan {dir}/plan.json {dir}/plan.json", {"plan.json"}},
        Case{"NegativeSeed", "plan {dir}/tiny.json -o {dir}/never.json --seed -1", {"--seed"}},
        Case{"ZeroTimeLimit",
             "plan {dir}/tiny.json -o {dir}/never.json --time-limit 0",
             {"--time-limit", "not in range"}},
        Case{"InfiniteTimeLimit",
             "plan {dir}/tiny.json -o {dir}/never.json --time-limit 1e999",
             {"--time-limit", "not in range"}},
        Case{"NanTimeLimit",
             "plan {dir}/tiny.json -o {dir}/never.json --time-limit nan",
             {"--time-limit", "not in range"}},
        Case{"NanBenchTimeLimit",
             "bench {dir}/tiny.json --trials 1 --time-limit nan",
             {"--time-limit", "not in range"}},
        Case{"NanVerifyTimeLimit",
             "verify {dir}/tiny.json --out {dir}/never --time-limit nan",
             {"--time-limit", "not in range"}},
        Case{"ZeroIterations",
             "plan {dir}/tiny.json -o {dir}/never.json --max-iterations 0",
             {"--max-iterations", "not in range"}},
        Case{"FractionalIterations",
             "plan {dir}/tiny.json -o {dir}/never.json --max-iterations 2.5",
             {"--max-iterations"}},
        Case{"UnknownProfile",
             "plan {dir}/tiny.json -o {dir}/never.json --profile turbo",
             {"--profile", "turbo", "fast"}},
        Case{"OutputUnderAFile",
             "plan {dir}/tiny.json -o {dir}/tiny.json/never.json",
             {"--output", "cannot create the directory"}},
        Case{"VerifyOutIsAFile",
             "verify {dir}/tiny.json --out {dir}/plan.json",
             {"--out", "cannot create the directory"}},
        Case{"ZeroTrials", "bench {dir}/tiny.json --trials 0", {"--trials", "1 to 1000000"}},
        Case{"ZeroJobs", "bench {dir}/tiny.json --jobs 0", {"--jobs", "1 to 1024"}},
        Case{"TooManyJobs", "bench {dir}/tiny.json --jobs 5000", {"--jobs", "1 to 1024"}},
        Case{"BenchJsonUnderAFile",
             "bench {dir}/tiny.json --trials 1 --json {dir}/tiny.json/x",
             {"--json", "cannot create the directory"}},
        Case{"PoseOfTwoNumbers",
             "stability {dir}/tiny.json --pose 0 0 --step 1 0 0 --finger 1,0,0",
             {"--pose"}},
        Case{"PoseNotANumber",
             "stability {dir}/tiny.json --pose 0 nan 0 --step 1 0 0 --finger 1,0,0",
             {"--pose", "finite"}},
        Case{"StepOverflow",
             "stability {dir}/tiny.json --pose 0 0 0 --step 1e999 0 0 --finger 1,0,0",
             {"--step", "finite"}},
        Case{"FingerTrailingComma",
             "stability {dir}/tiny.json --pose 0 0 0 --step 1 0 0 --finger 1,0,-3,",
             {"--finger '1,0,-3,'", "FACE,U,V[,MODE]"}},
        Case{"FingerOverflow",
             "stability {dir}/tiny.json --pose 0 0 0 --step 1 0 0 --finger 1,1e999,-3",
             {"--finger '1,1e999,-3'", "finite numbers"}},
        Case{"FingerOnTheBottom",
             "stability {dir}/tiny.json --pose 0 0 0 --step 1 0 0 --finger 5,0,0",
             {"--finger '5,0,0'", "bottom face"}},
        Case{"FingerOffTheFace",
             "stability {dir}/tiny.json --pose 0 0 0 --step 1 0 0 --finger 1,2.4,0",
             {"--finger '1,2.4,0'", "edge_margin"}},
        Case{"FingerWithoutLocation",
             "stability {dir}/tiny.json --pose 0 0 0 --step 1 0 0",
             {"--finger", "required"}},
        Case{"RenderSize", "render {dir}/plan.json --out {dir}/never --size 0x0", {"--size"}}));

}  // namespace
