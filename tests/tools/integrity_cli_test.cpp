// No false green and no damaged file: replay refuses what check-plan rejects, validate refuses a
// trace of another plan or a malformed one and fails an incomplete or impossible one, every output
// path is checked before the work starts, and the edge cases stay bounded.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "command_runner.hpp"
#include "text_files.hpp"

namespace {

namespace fs = std::filesystem;
using graspless::testing::CommandResult;
using graspless::testing::run_graspless;
using nlohmann::json;

using graspless::testing::read_text;
using graspless::testing::write_file;

json read_json(const fs::path& path) { return json::parse(read_text(path)); }

// Standard output alone (standard error to /dev/null).
CommandResult run_stdout_only(const std::string& arguments) {
  const std::string command = std::string(GRASPLESS_BINARY) + " " + arguments + " 2>/dev/null";
  FILE* pipe = popen(command.c_str(), "r");
  EXPECT_NE(pipe, nullptr);
  std::string output;
  std::array<char, 4096> buffer{};
  std::size_t read = 0;
  while ((read = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0)
    output.append(buffer.data(), read);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

using graspless::testing::contains;

class IntegrityCli : public ::testing::Test {
 public:
  static void SetUpTestSuite() {
    dir_ =
        fs::path(::testing::TempDir()) / ("graspless_integrity_cli_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    write_file(dir_ / "tiny.json", R"({"start": [10, 10, 0], "goal": [11, 10, 0]})");
    for (const char* seed : {"1", "4"}) {
      const std::string plan = path(std::string("plan") + seed + ".json");
      const CommandResult planned =
          run_graspless("plan " + path("tiny.json") + " --seed " + seed + " -o " + plan);
      ASSERT_EQ(planned.exit_code, 0) << planned.output;
      const CommandResult replayed =
          run_graspless("replay " + plan + " -o " + path(std::string("trace") + seed + ".json"));
      ASSERT_EQ(replayed.exit_code, 0) << replayed.output;
    }
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  static std::string path(const std::string& name) { return (dir_ / name).string(); }

 protected:
  static fs::path dir_;
};

fs::path IntegrityCli::dir_;

// ---- replay refuses what check-plan rejects ----

struct Spoiled {
  const char* name;
  std::function<void(json&)> edit;
};

std::vector<Spoiled> spoiled_plans() {
  return {
      {"jump",
       [](json& p) { p["path"][2]["pose"][0] = p["path"][2]["pose"][0].get<double>() + 50.0; }},
      {"falsified_z", [](json& p) { p["path"][1]["z"] = 99.0; }},
      {"regrasp_moves_the_box",
       [](json& p) {
         json regrasp = p["path"][0];
         regrasp["action"] = "regrasp";
         regrasp["pose"][0] = regrasp["pose"][0].get<double>() + 0.5;
         p["path"].insert(p["path"].begin() + 1, regrasp);
       }},
      {"two_fingers_at_one_spot",
       [](json& p) {
         for (json& w : p["path"]) w["fingers"][1] = w["fingers"][0];
       }},
      {"command_of_a_million_newtons",
       [](json& p) {
         for (json& w : p["path"]) {
           for (json& f : w["fingers"]) {
             f["mode"] = "force";
             f["normal_force"] = 1e6;
           }
         }
       }},
  };
}

TEST_F(IntegrityCli, ReplayRefusesEveryPlanCheckPlanRejectsWithItsReason) {
  const json plan = read_json(dir_ / "plan1.json");
  for (const Spoiled& spoiled : spoiled_plans()) {
    SCOPED_TRACE(spoiled.name);
    json edited = plan;
    spoiled.edit(edited);
    const std::string file = path(std::string(spoiled.name) + ".json");
    write_file(file, edited.dump());
    const CommandResult checked = run_graspless("check-plan " + file);
    ASSERT_EQ(checked.exit_code, 1) << checked.output;
    EXPECT_TRUE(contains(checked.output, "edited after")) << checked.output;
    const auto reason_at = checked.output.find("invalid: ");
    ASSERT_NE(reason_at, std::string::npos) << checked.output;
    std::string reason = checked.output.substr(reason_at + 9);
    reason = reason.substr(0, reason.find('\n'));
    const CommandResult replayed = run_graspless("replay " + file + " -o " + path("never.json"));
    EXPECT_EQ(replayed.exit_code, 2) << replayed.output;
    EXPECT_TRUE(contains(replayed.output, "check-plan rejects")) << replayed.output;
    EXPECT_TRUE(contains(replayed.output, reason)) << reason << "\n" << replayed.output;
    EXPECT_FALSE(fs::exists(dir_ / "never.json"));
  }
}

TEST_F(IntegrityCli, UncheckedReplayIsRecordedAndNeverValidates) {
  json plan = read_json(dir_ / "plan1.json");
  plan["path"][1]["z"] = 99.0;
  write_file(dir_ / "unchecked_plan.json", plan.dump());
  const CommandResult replayed = run_graspless("replay " + path("unchecked_plan.json") +
                                               " --unchecked -o " + path("unchecked_trace.json"));
  ASSERT_EQ(replayed.exit_code, 0) << replayed.output;
  EXPECT_TRUE(read_json(dir_ / "unchecked_trace.json")["unchecked"].get<bool>());
  EXPECT_FALSE(read_json(dir_ / "trace1.json")["unchecked"].get<bool>());
  const CommandResult validated =
      run_graspless("validate " + path("unchecked_plan.json") + " " + path("unchecked_trace.json") +
                    " -o " + path("unchecked_validation.json"));
  EXPECT_EQ(validated.exit_code, 1) << validated.output;
  EXPECT_TRUE(contains(validated.output, "plan_unchecked")) << validated.output;
}

TEST_F(IntegrityCli, ACommandOutOfRangeIsAnErrorEvenUnchecked) {
  json plan = read_json(dir_ / "plan1.json");
  for (json& w : plan["path"]) {
    w["fingers"][0]["mode"] = "force";
    w["fingers"][0]["normal_force"] = 1e6;
  }
  write_file(dir_ / "million.json", plan.dump());
  const CommandResult replayed =
      run_graspless("replay " + path("million.json") + " --unchecked -o " + path("never.json"));
  EXPECT_EQ(replayed.exit_code, 2) << replayed.output;
  EXPECT_TRUE(contains(replayed.output, "million.json")) << replayed.output;
  EXPECT_TRUE(contains(replayed.output, "normal_force")) << replayed.output;
  EXPECT_TRUE(contains(replayed.output, "max_normal_force")) << replayed.output;
  EXPECT_FALSE(fs::exists(dir_ / "never.json"));
}

// A one-gram box pushed sideways with 50 N and nothing holding it back: the replay stops with a
// runaway object.
TEST_F(IntegrityCli, AReplayThatStopsEarlyExitsOneAndSaysWhy) {
  json plan = read_json(dir_ / "plan1.json");
  plan["scene"]["object"]["mass"] = 1e-3;
  for (json& w : plan["path"]) {
    w["fingers"][0] = {
        {"face", 1}, {"u", 0.0}, {"v", -3.0}, {"mode", "force"}, {"normal_force", 50.0}};
    w["fingers"][1] = {
        {"face", 4}, {"u", 0.0}, {"v", 0.0}, {"mode", "force"}, {"normal_force", 0.0}};
  }
  write_file(dir_ / "runaway.json", plan.dump());
  const CommandResult replayed = run_graspless("replay " + path("runaway.json") +
                                               " --unchecked -o " + path("runaway_trace.json"));
  EXPECT_EQ(replayed.exit_code, 1) << replayed.output;
  EXPECT_TRUE(contains(replayed.output, "stopped early")) << replayed.output;
  EXPECT_TRUE(contains(replayed.output, "blow-up")) << replayed.output;
  EXPECT_FALSE(read_json(dir_ / "runaway_trace.json")["completed"].get<bool>());
}

// ---- digests and validate ----

TEST_F(IntegrityCli, PlansRecordTheirDigestAndTheSameSeedGivesTheSameDigest) {
  const json plan = read_json(dir_ / "plan1.json");
  EXPECT_EQ(plan["version"], 3);
  EXPECT_EQ(plan["digest"].get<std::string>().rfind("sha256:", 0), 0u);
  EXPECT_EQ(plan["graspless_version"].get<std::string>().rfind("0.", 0), 0u);
  const CommandResult again =
      run_graspless("plan " + path("tiny.json") + " --seed 1 -o " + path("plan1_again.json"));
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_EQ(read_json(dir_ / "plan1_again.json")["digest"], plan["digest"]);
  EXPECT_NE(read_json(dir_ / "plan4.json")["digest"], plan["digest"]);
  EXPECT_EQ(read_json(dir_ / "trace1.json")["plan_digest"], plan["digest"]);
}

TEST_F(IntegrityCli, ValidateRefusesATraceOfAnotherPlanNamingBothDigests) {
  const CommandResult result = run_graspless("validate " + path("plan1.json") + " " +
                                             path("trace4.json") + " -o " + path("never.json"));
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_TRUE(contains(result.output, read_json(dir_ / "plan1.json")["digest"].get<std::string>()))
      << result.output;
  EXPECT_TRUE(contains(result.output, read_json(dir_ / "plan4.json")["digest"].get<std::string>()))
      << result.output;
  EXPECT_FALSE(fs::exists(dir_ / "never.json"));
}

TEST_F(IntegrityCli, ValidationRecordsBothDigests) {
  const CommandResult result = run_graspless("validate " + path("plan1.json") + " " +
                                             path("trace1.json") + " -o " + path("v1.json"));
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const json validation = read_json(dir_ / "v1.json");
  EXPECT_EQ(validation["format"], "graspless-validation");
  EXPECT_EQ(validation["plan_digest"], read_json(dir_ / "plan1.json")["digest"]);
  EXPECT_EQ(validation["trace_digest"].get<std::string>().rfind("sha256:", 0), 0u);
}

TEST_F(IntegrityCli, TamperedTracesFailOrAreRefusedNeverPass) {
  const json trace = read_json(dir_ / "trace1.json");
  struct Tamper {
    const char* name;
    std::function<void(json&)> edit;
    int exit_code;
    const char* expected;
  };
  const std::vector<Tamper> tampers = {
      {"negative_forces",
       [](json& t) {
         for (json& s : t["samples"]) s["fingers"][0]["normal_force"] = -3.0;
       },
       1, "max_negative_force"},
      {"swapped_modes",
       [](json& t) {
         for (json& s : t["samples"]) {
           for (json& f : s["fingers"]) {
             if (f["mode"].is_null()) continue;
             f["mode"] = f["mode"] == "force" ? "position" : "force";
           }
         }
       },
       1, "mode_mismatches"},
      {"cut_to_0.09_s",
       [](json& t) {
         json kept = json::array();
         for (json& s : t["samples"]) {
           if (s["time"].get<double>() <= 0.09 + 1e-9) kept.push_back(s);
         }
         t["samples"] = kept;
       },
       1, "trace_uncovered_s"},
      {"mislabelled_segment",
       [](json& t) { t["samples"][20]["segment"] = t["segments"].size() - 1; }, 2, "malformed"},
      {"other_finger_count",
       [](json& t) {
         t["finger_count"] = 3;
         for (json& s : t["samples"]) s["fingers"].push_back(s["fingers"][0]);
       },
       2, "finger"},
  };
  for (const Tamper& tamper : tampers) {
    SCOPED_TRACE(tamper.name);
    json edited = trace;
    tamper.edit(edited);
    const std::string file = path(std::string("tampered_") + tamper.name + ".json");
    write_file(file, edited.dump());
    const CommandResult result =
        run_graspless("validate " + path("plan1.json") + " " + file + " -o " + path("tv.json"));
    EXPECT_EQ(result.exit_code, tamper.exit_code) << result.output;
    EXPECT_TRUE(contains(result.output, tamper.expected)) << result.output;
  }
}

TEST_F(IntegrityCli, TracesOfTheOldVersionAreRefusedWithHowToRegenerate) {
  json trace = read_json(dir_ / "trace1.json");
  trace["version"] = 1;
  trace.erase("plan_digest");
  write_file(dir_ / "old_trace.json", trace.dump());
  const CommandResult result = run_graspless("validate " + path("plan1.json") + " " +
                                             path("old_trace.json") + " -o " + path("never.json"));
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_TRUE(contains(result.output, "graspless replay")) << result.output;
}

// ---- outputs ----

TEST_F(IntegrityCli, DevicesDirectoriesAndSymlinksToThemAreRefusedAndLeftAlone) {
  fs::create_directories(dir_ / "a_directory");
  fs::create_symlink(dir_ / "a_directory", dir_ / "link_to_directory");
  fs::create_symlink("/dev/null", dir_ / "link_to_null");
  for (const std::string& target :
       {std::string("/dev/null"), std::string("/dev/full"), std::string("/dev/stdout"),
        path("a_directory"), path("link_to_directory"), path("link_to_null")}) {
    SCOPED_TRACE(target);
    const CommandResult result = run_graspless("plan " + path("tiny.json") + " -o " + target);
    EXPECT_EQ(result.exit_code, 2) << result.output;
    EXPECT_TRUE(contains(result.output, "--output")) << result.output;
    EXPECT_TRUE(contains(result.output, "'" + target + "'")) << result.output;
  }
  struct stat status {};
  ASSERT_EQ(::stat("/dev/null", &status), 0);
  EXPECT_TRUE(S_ISCHR(status.st_mode));
  ASSERT_EQ(::stat("/dev/full", &status), 0);
  EXPECT_TRUE(S_ISCHR(status.st_mode));
  EXPECT_TRUE(fs::is_symlink("/dev/stdout"));
  EXPECT_TRUE(fs::is_symlink(dir_ / "link_to_null"));
  EXPECT_TRUE(fs::is_directory(dir_ / "a_directory"));
}

TEST_F(IntegrityCli, AnOutputThatIsAnInputIsRefused) {
  const std::string before = read_text(dir_ / "plan1.json");
  fs::create_hard_link(dir_ / "plan1.json", dir_ / "plan1_hard_link.json");
  for (const std::string& output :
       {path("plan1.json"), (dir_ / "." / "plan1.json").string(), path("plan1_hard_link.json")}) {
    SCOPED_TRACE(output);
    const CommandResult result = run_graspless("replay " + path("plan1.json") + " -o " + output);
    EXPECT_EQ(result.exit_code, 2) << result.output;
    EXPECT_TRUE(contains(result.output, "is the input")) << result.output;
  }
  const CommandResult validated = run_graspless("validate " + path("plan1.json") + " " +
                                                path("trace1.json") + " -o " + path("trace1.json"));
  EXPECT_EQ(validated.exit_code, 2) << validated.output;
  EXPECT_EQ(read_text(dir_ / "plan1.json"), before);
  EXPECT_EQ(read_json(dir_ / "trace1.json")["format"], "graspless-trace");
}

TEST_F(IntegrityCli, DashWritesJsonToStandardOutput) {
  const fs::path cwd = fs::current_path();
  fs::current_path(dir_);
  const CommandResult result = run_stdout_only("plan " + path("tiny.json") + " -o -");
  fs::current_path(cwd);
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const json plan = json::parse(result.output);
  EXPECT_EQ(plan["format"], "graspless-plan");
  EXPECT_FALSE(fs::exists(dir_ / "-"));
  const CommandResult validated =
      run_stdout_only("validate " + path("plan1.json") + " " + path("trace1.json") + " -o -");
  ASSERT_EQ(validated.exit_code, 0);
  EXPECT_TRUE(json::parse(validated.output)["passed"].get<bool>());
}

TEST_F(IntegrityCli, ASymlinkToARegularFileIsKeptAndItsTargetWritten) {
  write_file(dir_ / "target.json", "old");
  fs::create_symlink(dir_ / "target.json", dir_ / "link.json");
  const CommandResult result =
      run_graspless("plan " + path("tiny.json") + " -o " + path("link.json"));
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_TRUE(fs::is_symlink(dir_ / "link.json"));
  EXPECT_EQ(read_json(dir_ / "target.json")["format"], "graspless-plan");
}

// Found before planning: the walled-in goal would keep the planner busy for its whole budget.
// Every command that works long before it writes: plan, verify (into a folder inside the locked
// one) and bench.
TEST_F(IntegrityCli, AnUnwritableDirectoryIsFoundBeforeAnyWork) {
  const fs::path locked = dir_ / "read_only";
  fs::create_directories(locked);
  write_file(dir_ / "walled.json", R"({"goal": [50, 50, 0], "obstacles": [
      {"center": [50, 57], "size": [20, 2, 10]}, {"center": [50, 43], "size": [20, 2, 10]},
      {"center": [57, 50], "size": [2, 20, 10]}, {"center": [43, 50], "size": [2, 20, 10]}]})");
  const std::string scene = path("walled.json");
  for (const std::string& arguments :
       {"plan " + scene + " --time-limit 60 -o " + (locked / "plan.json").string(),
        "verify " + scene + " --time-limit 60 --out " + (locked / "verify").string(),
        "bench " + scene + " --trials 20 --time-limit 60 --json " +
            (locked / "bench.json").string()}) {
    SCOPED_TRACE(arguments);
    std::string command;
    if (::geteuid() == 0) {
      // Root writes into any directory whatever its mode; only a read-only mount stops it.
      command = "unshare -m sh -c 'mount -t tmpfs -o ro,size=64k none " + locked.string() + " && " +
                GRASPLESS_BINARY + " " + arguments + "' 2>&1";
    } else {
      fs::permissions(locked, fs::perms::owner_read | fs::perms::owner_exec);
      command = std::string(GRASPLESS_BINARY) + " " + arguments + " 2>&1";
    }
    const auto start = std::chrono::steady_clock::now();
    const auto [exit_code, output] = graspless::testing::run_shell(command);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    fs::permissions(locked, fs::perms::owner_all);
    if (::geteuid() == 0 && contains(output, "unshare:")) {
      GTEST_SKIP() << "no mount namespace: " << output;
    }
    EXPECT_EQ(exit_code, 2) << output;
    EXPECT_TRUE(contains(output, "cannot")) << output;
    EXPECT_LT(seconds, 20.0) << "the check came after the work";
  }
}

TEST_F(IntegrityCli, AnOutputFolderHoldingADirectoryWhereAFileGoesIsRefused) {
  fs::create_directories(dir_ / "busy_out" / "trace.json");
  const CommandResult result =
      run_graspless("verify " + path("tiny.json") + " --out " + path("busy_out"));
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_TRUE(contains(result.output, "trace.json")) << result.output;
  EXPECT_FALSE(fs::exists(dir_ / "busy_out" / "plan.json"));
}

// ---- strict parsing, version ----

TEST_F(IntegrityCli, DuplicateKeysAreRefused) {
  write_file(dir_ / "duplicate.json",
             R"({"start": [10, 10, 0], "goal": [11, 10, 0], "goal": [12, 10, 0]})");
  const CommandResult result =
      run_graspless("plan " + path("duplicate.json") + " -o " + path("never.json"));
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_TRUE(contains(result.output, "duplicate.json")) << result.output;
  EXPECT_TRUE(contains(result.output, "'goal'")) << result.output;
}

TEST_F(IntegrityCli, VersionNamesTheGitRevision) {
  const CommandResult result = run_graspless("--version");
  EXPECT_EQ(result.exit_code, 0) << result.output;
  EXPECT_TRUE(contains(result.output, "graspless 0.")) << result.output;
  EXPECT_TRUE(contains(result.output, "git revision")) << result.output;
}

// ---- bounded edge cases ----

TEST_F(IntegrityCli, StartEqualToGoalIsAPlanWithoutMoves) {
  write_file(dir_ / "there.json", R"({"start": [30, 30, 0.5], "goal": [30, 30, 0.5]})");
  const CommandResult result =
      run_graspless("plan " + path("there.json") + " -o " + path("there_plan.json"));
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const json plan = read_json(dir_ / "there_plan.json");
  ASSERT_EQ(plan["path"].size(), 1u);
  EXPECT_EQ(plan["path"][0]["action"], "start");
  EXPECT_LE(plan["stats"]["iterations"].get<int>(), 0);
  EXPECT_EQ(run_graspless("check-plan " + path("there_plan.json")).exit_code, 0);
}

// The video options mean nothing without a video.
TEST_F(IntegrityCli, VideoOptionsNeedAVideo) {
  for (const char* option : {" --video-speed 2", " --video-antialias"}) {
    SCOPED_TRACE(option);
    const CommandResult result =
        run_graspless("render " + path("plan1.json") + " --out " + path("render_none") + option);
    EXPECT_EQ(result.exit_code, 2) << result.output;
    EXPECT_TRUE(contains(result.output, "--video")) << result.output;
    EXPECT_FALSE(fs::exists(dir_ / "render_none"));
  }
}

TEST_F(IntegrityCli, VideoLengthIsBoundedBeforeAnyFrame) {
  for (const char* speed : {"1e-9", "0.001"}) {
    SCOPED_TRACE(speed);
    const auto start = std::chrono::steady_clock::now();
    const CommandResult result =
        run_graspless("render " + path("plan1.json") + " --out " + path("render_never") +
                      " --video " + path("never.mp4") + " --video-speed " + speed);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_EQ(result.exit_code, 2) << result.output;
    EXPECT_TRUE(contains(result.output, "--video-speed")) << result.output;
    EXPECT_LT(seconds, 10.0);
    EXPECT_FALSE(fs::exists(dir_ / "never.mp4"));
  }
}

// ---- walled in: the candidate set stays bounded ----

// Walled in tightly at the start, every extension fails and the failure rate keeps asking for
// more candidate locations; they stop at the scene's cap and the plan file says so.
TEST_F(IntegrityCli, CandidatesStopAtTheScenesCapAndThePlanSaysSo) {
  write_file(dir_ / "walled_start.json", R"({"start": [10, 10, 0], "goal": [50, 50, 0],
      "planner": {"max_candidates_per_face": 16}, "obstacles": [
      {"center": [10, 14.8], "size": [12, 1, 10]}, {"center": [10, 5.2], "size": [12, 1, 10]},
      {"center": [14.8, 10], "size": [1, 12, 10]}, {"center": [5.2, 10], "size": [1, 12, 10]}]})");
  const CommandResult result = run_graspless("plan " + path("walled_start.json") +
                                             " --max-iterations 400 -o " + path("capped.json"));
  EXPECT_EQ(result.exit_code, 1) << result.output;
  const json stats = read_json(dir_ / "capped.json")["stats"];
  EXPECT_TRUE(stats["candidate_cap_reached"].get<bool>()) << stats.dump(1);
  EXPECT_DOUBLE_EQ(stats["candidates_per_face"].get<double>(), 16.0);
}

}  // namespace
