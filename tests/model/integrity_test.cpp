// Digests, version 1 plans, strict JSON, the candidate cap key and the worker pool.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <thread>

#include "graspless/model/digest.hpp"
#include "graspless/model/plan.hpp"
#include "graspless/model/scene.hpp"
#include "graspless/model/version.hpp"
#include "graspless/model/worker_pool.hpp"

namespace graspless {
namespace {

Plan small_plan() {
  Plan plan;
  plan.reached = true;
  plan.seed = 4;
  const std::vector<PlannedFinger> pinch{{{0, 0, -2}, {ControlMode::kForce, 37.5}},
                                         {{1, 0, -2}, {ControlMode::kPosition, 0.0}}};
  plan.path.push_back({WaypointAction::kStart, plan.scene.start, pinch, std::nullopt});
  Pose next = plan.scene.start;
  next.x += 0.1;
  plan.path.push_back({WaypointAction::kMove, next, pinch, 12.4});
  return plan;
}

TEST(Digest, Sha256KnownAnswers) {
  // FIPS 180-2 examples.
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(sha256_digest("abc").substr(0, 7), "sha256:");
}

TEST(Digest, CoversSceneAndPathButNotStatistics) {
  const Plan plan = small_plan();
  const std::string digest = plan_digest(plan);
  Plan timed = plan;
  timed.stats.cpu_time_s = 12.5;
  timed.stats.iterations = 99;
  EXPECT_EQ(plan_digest(timed), digest);
  Plan moved = plan;
  moved.path[1].pose.x += 1e-12;
  EXPECT_NE(plan_digest(moved), digest);
  Plan pressed = plan;
  pressed.path[0].fingers[0].control.normal_force = 37.6;
  EXPECT_NE(plan_digest(pressed), digest);
  Plan other_z = plan;
  other_z.path[1].z = 12.5;
  EXPECT_NE(plan_digest(other_z), digest);
  Plan other_scene = plan;
  other_scene.scene.gravity = 9.81;
  EXPECT_NE(plan_digest(other_scene), digest);
}

TEST(Digest, SurvivesTheFileAndIsRecorded) {
  const Plan plan = small_plan();
  const nlohmann::json file = plan_to_json(plan);
  EXPECT_EQ(file["digest"], plan_digest(plan));
  EXPECT_EQ(file["graspless_version"], version_string());
  const Plan read = parse_plan(nlohmann::json::parse(file.dump(1)), "plan.json");
  EXPECT_EQ(plan_digest(read), plan_digest(plan));
  EXPECT_EQ(read.recorded_digest, plan_digest(plan));
}

TEST(PlanVersions, VersionOneFilesAreStillRead) {
  nlohmann::json file = plan_to_json(small_plan());
  file["version"] = 1;
  file.erase("digest");
  file.erase("graspless_version");
  file["stats"].erase("candidate_cap_reached");
  file["scene"]["planner"].erase("max_candidates_per_face");
  const Plan read = parse_plan(file, "old.json");
  EXPECT_TRUE(read.recorded_digest.empty());
  EXPECT_EQ(plan_digest(read), plan_digest(small_plan()));
  // A version 1 file cannot carry the keys version 2 added.
  file["digest"] = plan_digest(small_plan());
  EXPECT_THROW(parse_plan(file, "old.json"), InputError);
}

TEST(StrictJson, DuplicateKeysAreRefusedNamingTheKey) {
  try {
    parse_json_text(R"({"fingers": {"radius": 1, "count": 2, "radius": 3}})", "dup.json");
    FAIL() << "a duplicate key was accepted";
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("dup.json"), std::string::npos) << message;
    EXPECT_NE(message.find("fingers.radius"), std::string::npos) << message;
    EXPECT_NE(message.find("twice"), std::string::npos) << message;
  }
  // The same key in two different objects is fine.
  EXPECT_NO_THROW(
      parse_json_text(R"({"a": {"x": 1}, "b": {"x": 2}, "c": [{"x": 1}, {"x": 2}]})", "ok.json"));
}

TEST(CandidateCap, IsAPlannerKeyAndAtLeastTheInitialCount) {
  const Scene scene = parse_scene(
      nlohmann::json::parse(R"({"planner": {"max_candidates_per_face": 16}})"), "cap.json");
  EXPECT_EQ(scene.planner.max_candidates_per_face, 16);
  EXPECT_EQ(scene_to_json(scene)["planner"]["max_candidates_per_face"], 16);
  EXPECT_EQ(parse_scene(nlohmann::json::object(), "default.json").planner.max_candidates_per_face,
            2500);
  try {
    parse_scene(nlohmann::json::parse(
                    R"({"planner": {"initial_candidates": 9, "max_candidates_per_face": 4}})"),
                "small.json");
    FAIL();
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("planner.max_candidates_per_face"), std::string::npos)
        << error.what();
  }
}

TEST(WorkerPool, RunsEveryIndexOnce) {
  std::vector<std::atomic<int>> runs(200);
  run_in_parallel(200, 4, [&](int i) {
    ++runs[static_cast<std::size_t>(i)];
    return true;
  });
  for (const auto& count : runs) EXPECT_EQ(count.load(), 1);
}

TEST(WorkerPool, AWorkersExceptionReachesTheCallerAndStopsNewWork) {
  std::atomic<int> started{0};
  try {
    run_in_parallel(1000, 3, [&](int i) {
      ++started;
      if (i == 5) throw std::runtime_error("trial 5 broke");
      // Work that takes a while, so the other workers cannot finish everything before the
      // failure stops them however the threads are scheduled.
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      return true;
    });
    FAIL() << "the exception was lost";
  } catch (const std::runtime_error& error) {
    EXPECT_STREQ(error.what(), "trial 5 broke");
  }
  EXPECT_LT(started.load(), 1000);
}

TEST(WorkerPool, CancelStopsHandingOutWork) {
  std::atomic<bool> cancel{false};
  std::atomic<int> started{0};
  run_in_parallel(
      1000, 2,
      [&](int i) {
        ++started;
        if (i == 10) cancel.store(true);
        return true;
      },
      &cancel);
  EXPECT_LT(started.load(), 20);
}

}  // namespace
}  // namespace graspless
