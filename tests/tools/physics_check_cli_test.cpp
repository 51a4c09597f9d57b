#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "command_runner.hpp"

namespace {

using graspless::testing::CommandResult;
using graspless::testing::run_graspless;

const std::string kScenes = std::string(GRASPLESS_SOURCE_DIR) + "/assets/scenes/";

nlohmann::json read_json(const std::string& path) {
  std::ifstream stream(path);
  return nlohmann::json::parse(stream);
}

// The record names a replay anyone can repeat: replaying the plan file gives a trace with the
// recorded digest, and that trace validates.
TEST(PhysicsCheckCommand, ThePlanRecordsAReplayThatCanBeRepeated) {
  const std::string dir = ::testing::TempDir();
  const std::string plan = dir + "checked_plan.json";
  const CommandResult planned = run_graspless("plan " + kScenes + "plan_a.json --seed 1 -o " +
                                              plan + " --physics-check --max-replays 3");
  ASSERT_EQ(planned.exit_code, 0) << planned.output;
  EXPECT_NE(planned.output.find("physics check: passed on replay"), std::string::npos)
      << planned.output;
  const nlohmann::json record = read_json(plan)["physics_check"];
  ASSERT_TRUE(record.is_object());
  EXPECT_TRUE(record["passed"].get<bool>());
  EXPECT_EQ(record["failures"].size() + 1, record["replays"].get<std::size_t>());
  ASSERT_EQ(run_graspless("check-plan " + plan).exit_code, 0);
  const std::string trace = dir + "checked_trace.json";
  const std::string validation = dir + "checked_validation.json";
  ASSERT_EQ(run_graspless("replay " + plan + " -o " + trace).exit_code, 0);
  const CommandResult validated =
      run_graspless("validate " + plan + " " + trace + " -o " + validation);
  EXPECT_EQ(validated.exit_code, 0) << validated.output;
  EXPECT_EQ(read_json(validation)["trace_digest"], record["trace_digest"]);
}

TEST(PhysicsCheckCommand, VerifyKeepsThePassingReplaysFiles) {
  const std::string out = ::testing::TempDir() + "checked_verify";
  const CommandResult verified =
      run_graspless("verify " + kScenes + "plan_a.json --seed 1 --physics-check --out " + out);
  ASSERT_EQ(verified.exit_code, 0) << verified.output;
  const nlohmann::json plan = read_json(out + "/plan.json");
  const nlohmann::json validation = read_json(out + "/validation.json");
  EXPECT_TRUE(validation["passed"].get<bool>());
  EXPECT_EQ(validation["plan_digest"], plan["digest"]);
  EXPECT_EQ(validation["trace_digest"], plan["physics_check"]["trace_digest"]);
}

}  // namespace
