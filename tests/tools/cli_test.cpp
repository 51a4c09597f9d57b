#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "command_runner.hpp"

namespace {

const std::string kBinary = GRASPLESS_BINARY;
const std::string kScenes = std::string(GRASPLESS_SOURCE_DIR) + "/assets/scenes/";

using graspless::testing::CommandResult;

CommandResult run(const std::string& arguments) {
  return graspless::testing::run_graspless(arguments);
}

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

struct Row {
  std::string fingers;
  std::string step;
  double z;  // -1 infeasible
};

// The reference table of docs/mechanics.md through the command line.
TEST(StabilityCommand, ReproducesTheReferenceTable) {
  const std::vector<Row> rows = {
      {"--finger 1,0,-3,position", "1 0 0", 0.0},
      {"--finger 1,-1.5,-3,position --finger 1,1.5,-3,position", "1 0 0", 0.751},
      {"--finger 1,-1.5,3,position --finger 1,1.5,3,position", "1 0 0", -1},
      {"--finger 0,0,-2,force --finger 1,0,-2,position", "0 1 0", 12.426},
      {"--finger 4,0,0,force --finger 1,0,-3,position", "1 0 0", 19.615},
      {"--finger 4,0,0,force --finger 1,0,-3,position", "0 1 0", -1},
      {"--finger 1,-1.5,-3,position --finger 3,1.5,-3,position", "1 0.5 0.02", 1.387},
  };
  for (const Row& row : rows) {
    const CommandResult result = run("stability " + kScenes + "plan_a.json --pose 0 0 0 --step " +
                                     row.step + " " + row.fingers + " --json");
    ASSERT_EQ(result.exit_code, 0) << result.output;
    const auto json = nlohmann::json::parse(result.output);
    if (row.z < 0) {
      EXPECT_FALSE(json["feasible"].get<bool>()) << row.fingers;
      EXPECT_EQ(json["z"].get<double>(), -1.0);
    } else {
      EXPECT_TRUE(json["feasible"].get<bool>()) << row.fingers;
      EXPECT_NEAR(json["z"].get<double>(), row.z, std::max(1e-3 * row.z, 1e-6)) << row.fingers;
    }
  }
}

TEST(StabilityCommand, RulesChooseMissingModes) {
  const CommandResult result =
      run("stability " + kScenes +
          "plan_a.json --pose 0 0 0 --step 1 0 0 --finger 4,0,0 --finger 1,0,-3 "
          "--json");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const auto json = nlohmann::json::parse(result.output);
  EXPECT_EQ(json["fingers"][0]["mode"], "force");
  EXPECT_EQ(json["fingers"][1]["mode"], "position");
  EXPECT_TRUE(json["fingers"][1]["normal_force"].is_null());
  EXPECT_NEAR(json["z"].get<double>(), 19.615, 0.02);
}

// Two low pushers leave the footprint well loaded on every side, and the command says how much.
TEST(StabilityCommand, ReportsTheSupport) {
  const std::string command = "stability " + kScenes +
                              "plan_a.json --pose 0 0 0 --step 1 0 0 "
                              "--finger 1,-1.5,-3,position --finger 1,1.5,-3,position";
  const CommandResult json_result = run(command + " --json");
  ASSERT_EQ(json_result.exit_code, 0) << json_result.output;
  const auto json = nlohmann::json::parse(json_result.output);
  ASSERT_TRUE(json["support"].is_number()) << json_result.output;
  EXPECT_GT(json["support"].get<double>(), 0.5);
  EXPECT_LE(json["force_margin"].get<double>(), json["support"].get<double>());
  const CommandResult text = run(command);
  ASSERT_EQ(text.exit_code, 0) << text.output;
  EXPECT_NE(text.output.find("support = "), std::string::npos) << text.output;
}

TEST(StabilityCommand, BadFingerArgumentsAreUsageErrors) {
  for (const char* finger : {"9,0,0", "1,0", "1,a,0", "5,0,0", "1,0,-4.5", "1,0,0,sideways"}) {
    const CommandResult result = run(
        "stability " + kScenes + "plan_a.json --pose 0 0 0 --step 1 0 0 " + "--finger " + finger);
    EXPECT_EQ(result.exit_code, 2) << finger << ": " << result.output;
    EXPECT_NE(result.output.find("--finger"), std::string::npos) << result.output;
  }
}

// The box of Plan A (5 x 5 x 10, fingers of radius 1, edge margin 0.5) face by face.
TEST(FacesCommand, ListsTheBoxFacesWithFramesAreasAndUsableRegions) {
  const CommandResult result = run("faces " + kScenes + "plan_a.json --json");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const auto faces = nlohmann::json::parse(result.output)["faces"];
  ASSERT_EQ(faces.size(), 6u);
  const std::vector<std::array<double, 3>> normals{{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                                   {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
  for (std::size_t i = 0; i < faces.size(); ++i) {
    const auto& face = faces[i];
    EXPECT_EQ(face["index"].get<std::size_t>(), i);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(face["normal"][k].get<double>(), normals[i][k], 1e-12) << "face " << i;
    }
    EXPECT_NEAR(face["area"].get<double>(), i < 4 ? 50.0 : 25.0, 1e-9) << "face " << i;
  }
  // A side face: u over its 5-wide outline less the margin; v from the fingertip's clearance of
  // the floor (centre 5 below the face centroid, radius 1) to the top less the margin.
  const auto& side = faces[0]["usable"];
  EXPECT_NEAR(side["u"][0].get<double>(), -2.0, 1e-12);
  EXPECT_NEAR(side["u"][1].get<double>(), 2.0, 1e-12);
  EXPECT_NEAR(side["v"][0].get<double>(), -4.0, 1e-12);
  EXPECT_NEAR(side["v"][1].get<double>(), 4.5, 1e-12);
  EXPECT_NEAR(faces[0]["t2"][2].get<double>(), 1.0, 1e-12);
  EXPECT_TRUE(faces[5]["usable"].is_null());
  EXPECT_NE(faces[5]["unusable_because"].get<std::string>().find("resting face"),
            std::string::npos);
  const CommandResult text = run("faces " + kScenes + "plan_a.json");
  ASSERT_EQ(text.exit_code, 0) << text.output;
  EXPECT_NE(text.output.find("face 5: normal (0, 0, -1)"), std::string::npos) << text.output;
  EXPECT_NE(text.output.find("not usable: the resting face"), std::string::npos) << text.output;
}

TEST(FacesCommand, NumbersAPrismsSidesThenTopAndBottom) {
  const CommandResult result = run("faces " + std::string(GRASPLESS_SOURCE_DIR) +
                                   "/assets/regression/scenes/prism_hexagon.json --json");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const auto faces = nlohmann::json::parse(result.output)["faces"];
  ASSERT_EQ(faces.size(), 8u);
  EXPECT_NEAR(faces[6]["normal"][2].get<double>(), 1.0, 1e-12);
  EXPECT_NEAR(faces[7]["normal"][2].get<double>(), -1.0, 1e-12);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(faces[i]["normal"][2].get<double>(), 0.0, 1e-12);
  const CommandResult missing = run("faces /nonexistent/scene.json");
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
  EXPECT_NE(missing.output.find("/nonexistent/scene.json"), std::string::npos) << missing.output;
}

TEST(SceneErrors, ExitTwoNamingFileAndKey) {
  const std::string path =
      write_temp("bad_scene.json", R"({"object": {"shape": "box", "size": [5, -5, 10]}})");
  const CommandResult result = run("plan " + path + " -o /tmp/never.json");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.output.find("bad_scene.json"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("object.size[1]"), std::string::npos) << result.output;
  const CommandResult missing = run("plan /nonexistent.json -o /tmp/never.json");
  EXPECT_EQ(missing.exit_code, 2);
  const CommandResult unknown =
      run("plan " + write_temp("unknown.json", R"({"speed": 3})") + " -o x.json");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.output.find("'speed'"), std::string::npos) << unknown.output;
}

TEST(UsageErrors, ExitTwoAndHelpExitsZero) {
  EXPECT_EQ(run("").exit_code, 2);
  EXPECT_EQ(run("frobnicate").exit_code, 2);
  EXPECT_EQ(run("plan").exit_code, 2);
  EXPECT_EQ(run("plan " + kScenes + "plan_a.json -o x.json --seed -3").exit_code, 2);
  // --max-replays belongs to --physics-check, and at least one replay is needed.
  EXPECT_EQ(run("plan " + kScenes + "plan_a.json -o x.json --max-replays 3").exit_code, 2);
  EXPECT_EQ(
      run("plan " + kScenes + "plan_a.json -o x.json --physics-check --max-replays 0").exit_code,
      2);
  EXPECT_EQ(run("verify " + kScenes + "plan_a.json --out x --max-replays 2").exit_code, 2);
  for (const char* command : {"", "stability ", "plan ", "check-plan ", "bench "}) {
    const CommandResult help = run(std::string(command) + "--help");
    EXPECT_EQ(help.exit_code, 0) << command;
    EXPECT_NE(help.output.find("Usage"), std::string::npos) << command;
  }
}

TEST(PlanCommand, ExitOneWhenTheBudgetEndsAndTheFileSaysWhy) {
  const std::string out = ::testing::TempDir() + "capped_plan.json";
  // The paper profile: the fast one may connect start and goal before its first iteration.
  const CommandResult result =
      run("plan " + kScenes + "plan_a.json -o " + out + " --max-iterations 1 --profile paper");
  EXPECT_EQ(result.exit_code, 1) << result.output;
  std::ifstream stream(out);
  const auto plan = nlohmann::json::parse(stream);
  EXPECT_EQ(plan["status"], "failed");
  EXPECT_EQ(plan["reason"], "max_iterations");
  EXPECT_EQ(plan["format"], "graspless-plan");
}

TEST(PlanCommand, PlansThenChecksAndRejectsACorruptedCopy) {
  const std::string out = ::testing::TempDir() + "cli_plan.json";
  const CommandResult planned = run("plan " + kScenes + "plan_a.json -o " + out + " --seed 5");
  ASSERT_EQ(planned.exit_code, 0) << planned.output;
  EXPECT_EQ(run("check-plan " + out).exit_code, 0);
  std::ifstream stream(out);
  auto plan = nlohmann::json::parse(stream);
  plan["path"][3]["pose"][0] = plan["path"][3]["pose"][0].get<double>() + 1.0;
  const std::string corrupted = write_temp("corrupted_plan.json", plan.dump());
  const CommandResult check = run("check-plan " + corrupted);
  EXPECT_EQ(check.exit_code, 1) << check.output;
  EXPECT_NE(check.output.find("waypoint 3"), std::string::npos) << check.output;
  const std::string other = write_temp("not_a_plan.json", R"({"format": "something"})");
  EXPECT_EQ(run("check-plan " + other).exit_code, 2);
}

// A scene whose start is its goal plans and replays in a second, so the whole of verify runs.
TEST(VerifyCommand, NoVideoWritesTheRestAndRemovesAnEarlierVideo) {
  const std::filesystem::path dir = ::testing::TempDir() + "verify_no_video";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "out");
  nlohmann::json scene = nlohmann::json::parse(std::ifstream(kScenes + "plan_a.json"));
  scene["goal"] = scene["start"];
  std::ofstream(dir / "scene.json") << scene.dump();
  std::ofstream(dir / "out" / "replay.mp4") << "an earlier run's video";
  const std::string verify = "verify " + (dir / "scene.json").string() + " --out " +
                             (dir / "out").string() + " --no-video";
  EXPECT_EQ(run(verify + " --video-speed 2").exit_code, 2);  // they exclude each other
  EXPECT_EQ(run(verify + " --video-antialias").exit_code, 2);
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "replay.mp4"));
  const CommandResult result = run(verify);
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("removed the earlier run's"), std::string::npos) << result.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "replay.mp4"));
  for (const char* name : {"plan.json", "trace.json", "validation.json", "report.html"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / "out" / name)) << name;
  }
  std::ifstream report(dir / "out" / "report.html");
  const std::string html((std::istreambuf_iterator<char>(report)),
                         std::istreambuf_iterator<char>());
  EXPECT_NE(html.find("No video was requested."), std::string::npos);
}

TEST(ExportCommand, WritesTheCommandsAsCsvOrJsonAndRefusesWhatARobotMustNotGet) {
  const std::filesystem::path dir = ::testing::TempDir() + "export_command";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string plan = (dir / "plan.json").string();
  ASSERT_EQ(run("plan " + kScenes + "plan_a.json -o " + plan + " --seed 1").exit_code, 0);
  const CommandResult csv = run("export " + plan + " --rate 20 -o " + (dir / "c.csv").string());
  ASSERT_EQ(csv.exit_code, 0) << csv.output;
  EXPECT_NE(csv.output.find("at 20 Hz"), std::string::npos) << csv.output;
  std::ifstream rows(dir / "c.csv");
  std::string header;
  std::getline(rows, header);
  EXPECT_EQ(header.rfind("time,segment,object_x,object_y,object_theta,finger,event,phase,mode", 0),
            0U);
  const CommandResult json = run("export " + plan + " --rate 20 -o " + (dir / "c.json").string());
  ASSERT_EQ(json.exit_code, 0) << json.output;
  const auto file = nlohmann::json::parse(std::ifstream(dir / "c.json"));
  EXPECT_EQ(file["format"], "graspless-commands");
  EXPECT_EQ(file["rate_hz"], 20.0);
  EXPECT_FALSE(file["events"].empty());
  // Neither another extension nor a rate outside (0, 100000] nor a failed plan.
  EXPECT_EQ(run("export " + plan + " --rate 20 -o " + (dir / "c.txt").string()).exit_code, 2);
  EXPECT_EQ(run("export " + plan + " --rate 0 -o " + (dir / "d.csv").string()).exit_code, 2);
  const std::string failed = (dir / "failed.json").string();
  ASSERT_EQ(
      run("plan " + kScenes + "plan_a.json -o " + failed + " --max-iterations 1 --profile paper")
          .exit_code,
      1);
  const CommandResult refused =
      run("export " + failed + " --rate 20 -o " + (dir / "e.csv").string());
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.output.find("status"), std::string::npos) << refused.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "e.csv"));
}

// Timings differ between runs; everything else must not.
nlohmann::json without_timings(nlohmann::json run) {
  for (nlohmann::json& trial : run["trials"]) {
    for (const char* key : {"cpu_time_s", "check_cpu_s", "simplify_cpu_s", "step_check_s"}) {
      trial.erase(key);
    }
  }
  nlohmann::json kept = nlohmann::json::object();
  for (const auto& [key, value] : run["summary"].items()) {
    const bool timing = key.find("cpu") != std::string::npos || key == "step_check_us" ||
                        key.find("ratio") != std::string::npos ||
                        key.find("share") != std::string::npos;
    if (!timing) kept[key] = value;
  }
  run["summary"] = kept;
  return run;
}

TEST(BenchMerge, ShardsMergeIntoTheWholeBenchAndMisfitsAreRefused) {
  const std::filesystem::path dir = ::testing::TempDir() + "bench_merge";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string scene = kScenes + "plan_a.json";
  const auto json = [&](const char* name) { return (dir / name).string(); };
  const std::string bench = "bench " + scene + " --max-iterations 2000 ";
  ASSERT_EQ(run(bench + "--trials 5 --json " + json("whole.json")).exit_code, 0);
  ASSERT_EQ(run(bench + "--trial-range 0:2 --json " + json("a.json")).exit_code, 0);
  ASSERT_EQ(run(bench + "--trial-range 2:5 --json " + json("b.json")).exit_code, 0);
  const CommandResult merged = run("bench-merge " + scene + " " + json("b.json") + " " +
                                   json("a.json") + " --json " + json("merged.json"));
  ASSERT_EQ(merged.exit_code, 0) << merged.output;
  const auto read = [](const std::string& path) {
    return nlohmann::json::parse(std::ifstream(path));
  };
  EXPECT_EQ(without_timings(read(json("merged.json"))), without_timings(read(json("whole.json"))));
  // Overlapping shards, another seed, another scene and a gap are refused.
  ASSERT_EQ(run(bench + "--trial-range 1:3 --json " + json("overlap.json")).exit_code, 0);
  EXPECT_EQ(
      run("bench-merge " + scene + " " + json("a.json") + " " + json("overlap.json")).exit_code, 2);
  ASSERT_EQ(run(bench + "--trial-range 2:5 --seed 9 --json " + json("seed9.json")).exit_code, 0);
  const CommandResult other_seed =
      run("bench-merge " + scene + " " + json("a.json") + " " + json("seed9.json"));
  EXPECT_EQ(other_seed.exit_code, 2);
  EXPECT_NE(other_seed.output.find("another bench"), std::string::npos) << other_seed.output;
  EXPECT_EQ(run("bench-merge " + kScenes + "plan_b.json " + json("a.json")).exit_code, 2);
  ASSERT_EQ(run(bench + "--trial-range 3:5 --json " + json("late.json")).exit_code, 0);
  const CommandResult gap =
      run("bench-merge " + scene + " " + json("a.json") + " " + json("late.json"));
  EXPECT_EQ(gap.exit_code, 2);
  EXPECT_NE(gap.output.find("gap"), std::string::npos) << gap.output;
  EXPECT_EQ(run(bench + "--trial-range 4:2").exit_code, 2);
}

}  // namespace
