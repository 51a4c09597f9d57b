#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "graspless/model/atomic_file.hpp"
#include "graspless/model/plan.hpp"

namespace graspless {
namespace {

Plan sample_plan() {
  Plan plan;
  plan.reached = true;
  plan.seed = 42;
  plan.stats.regrasps = 1;
  plan.stats.samples = 7;
  const std::vector<PlannedFinger> pinch{{{0, 0, -2}, {ControlMode::kForce, 37.5}},
                                         {{1, 0, -2}, {ControlMode::kPosition, 0.0}}};
  plan.path.push_back({WaypointAction::kStart, plan.scene.start, pinch, std::nullopt});
  Pose next = plan.scene.start;
  next.y += 0.1;
  plan.path.push_back({WaypointAction::kMove, next, pinch, 12.4});
  plan.path.push_back({WaypointAction::kRegrasp, next, pinch, std::nullopt});
  return plan;
}

TEST(PlanFiles, RoundTrip) {
  const Plan plan = sample_plan();
  const nlohmann::json once = plan_to_json(plan);
  EXPECT_EQ(once["format"], "graspless-plan");
  EXPECT_EQ(once["version"], 3);
  EXPECT_FALSE(once.contains("physics_check"));
  EXPECT_EQ(once["digest"], plan_digest(plan));
  EXPECT_EQ(once["status"], "reached");
  EXPECT_TRUE(once["path"][0]["z"].is_null());
  EXPECT_TRUE(once["path"][1]["fingers"][1]["normal_force"].is_null());
  EXPECT_EQ(once["path"][1]["fingers"][0]["mode"], "force");
  const Plan again = parse_plan(once, "plan.json");
  EXPECT_EQ(plan_to_json(again), once);
  EXPECT_EQ(again.path[1].fingers, plan.path[1].fingers);
}

TEST(PlanFiles, ForceRangesMarginsAndStepOutcomesRoundTrip) {
  Plan plan = sample_plan();
  plan.path[1].force_margin = 2.5;
  plan.path[1].fingers[1].force_range = std::array<double, 2>{3.0, 7.5};
  plan.stats.step_outcomes[StepOutcome::kAccepted] = 40;
  plan.stats.step_outcomes[StepOutcome::kIndeterminate] = 3;
  const nlohmann::json once = plan_to_json(plan);
  EXPECT_EQ(once["path"][1]["force_margin"], 2.5);
  EXPECT_EQ(once["path"][1]["fingers"][1]["force_range"], nlohmann::json({3.0, 7.5}));
  EXPECT_EQ(once["stats"]["step_outcomes"]["indeterminate_forces"], 3);
  const Plan again = parse_plan(once, "plan.json");
  EXPECT_EQ(again.path[1].force_margin, 2.5);
  EXPECT_EQ(again.path[1].fingers[1].force_range, plan.path[1].fingers[1].force_range);
  EXPECT_EQ(again.stats.step_outcomes, plan.stats.step_outcomes);
  nlohmann::json reversed = once;
  reversed["path"][1]["fingers"][1]["force_range"] = {7.5, 3.0};
  EXPECT_THROW(parse_plan(reversed, "plan.json"), InputError);
  nlohmann::json unknown = once;
  unknown["stats"]["step_outcomes"]["sideways"] = 1;
  EXPECT_THROW(parse_plan(unknown, "plan.json"), InputError);
}

TEST(PlanFiles, PhysicsCheckRecordRoundTripsOutsideTheDigest) {
  Plan plan = sample_plan();
  const std::string digest = plan_digest(plan);
  plan.physics_check = PhysicsCheckRecord{
      true, 2, "sha256:ab", {"max_slip = 0.3 > 0.25 in segment 1 (move)"}, 17, 1.5};
  EXPECT_EQ(plan_digest(plan), digest);
  const nlohmann::json once = plan_to_json(plan);
  EXPECT_EQ(once["physics_check"]["replays"], 2);
  const Plan again = parse_plan(once, "plan.json");
  EXPECT_EQ(again.physics_check, plan.physics_check);
  nlohmann::json no_replays = once;
  no_replays["physics_check"]["replays"] = 0;
  EXPECT_THROW(parse_plan(no_replays, "plan.json"), InputError);
  nlohmann::json extra = once;
  extra["physics_check"]["lucky"] = true;
  EXPECT_THROW(parse_plan(extra, "plan.json"), InputError);
  // Version 2 files had no record; a version 2 file with one is not what it claims to be.
  nlohmann::json older = once;
  older["version"] = 2;
  EXPECT_THROW(parse_plan(older, "plan.json"), InputError);
  older.erase("physics_check");
  EXPECT_FALSE(parse_plan(older, "plan.json").physics_check.has_value());
}

TEST(PlanFiles, OtherFormatsAndVersionsAreRefused) {
  nlohmann::json document = plan_to_json(sample_plan());
  document["format"] = "something-else";
  EXPECT_THROW(parse_plan(document, "x.json"), InputError);
  document = plan_to_json(sample_plan());
  document["version"] = 4;
  EXPECT_THROW(parse_plan(document, "x.json"), InputError);
  document = plan_to_json(sample_plan());
  document["path"][1]["fingers"][0]["normal_force"] = nullptr;  // force finger needs a command
  EXPECT_THROW(parse_plan(document, "x.json"), InputError);
  document = plan_to_json(sample_plan());
  document["path"][1]["fingers"].erase(1);  // scene says two fingers
  EXPECT_THROW(parse_plan(document, "x.json"), InputError);
}

TEST(AtomicFiles, ReplaceWholeAndLeaveNoTemporary) {
  const auto directory = std::filesystem::path(::testing::TempDir()) / "atomic_test";
  std::filesystem::remove_all(directory);
  std::filesystem::create_directories(directory);
  const auto path = directory / "out.json";
  write_file_atomically(path, "first");
  write_file_atomically(path, "second");
  std::ifstream stream(path);
  std::string text((std::istreambuf_iterator<char>(stream)), {});
  EXPECT_EQ(text, "second");
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(directory), {}), 1);
  EXPECT_THROW(write_file_atomically(directory / "missing" / "x.json", "x"), std::runtime_error);
}

}  // namespace
}  // namespace graspless
