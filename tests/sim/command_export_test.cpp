// An exported command trajectory is what a robot controller executes. Replayed at the replay's
// tick rate, it must give the very trace the plan's own replay gives: the export then carries
// everything the replay acts on, and nothing the replay does comes from elsewhere.
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "graspless/motion/command_trajectory.hpp"
#include "graspless/sim/replay.hpp"
#include "test_plans.hpp"

namespace graspless::sim {
namespace {

// Pushes the box along +x with two side fingers, regrasps to a side finger and a pressing top
// finger, pushes on, and regrasps back to two side fingers for a last push: lifts, travels,
// approaches (guarded for the side fingers), a press, moves, the top finger's unload and holds.
Plan push_regrasp_press_plan() {
  const Scene scene = test::reference_box_scene();
  Plan plan = test::straight_plan(scene, {30.0, 30.0, 0.0}, {1.0, 0.0, 0.0},
                                  {{1, -1.5, -3.0}, {1, 1.5, -3.0}});
  test::append_regrasp_and_move(plan, {{1, 0.0, -3.0}, {4, 0.0, 0.0}}, {1.0, 0.0, 0.0});
  test::append_regrasp_and_move(plan, {{1, -1.5, -3.0}, {1, 1.5, -3.0}}, {0.5, 0.0, 0.0});
  plan.scene.goal = plan.path.back().pose;
  return plan;
}

motion::CommandTrajectory exported_and_read_back(const Plan& plan, const ReplayOptions& options) {
  const motion::Schedule schedule(plan, options.schedule);
  const motion::CommandTrajectory trajectory =
      motion::CommandTrajectory::sample(schedule, 1.0 / options.time_step, plan_digest(plan));
  const nlohmann::json file =
      motion::commands_to_json(trajectory, Body(plan.scene.object), options.guard_tolerance);
  return motion::parse_commands(nlohmann::json::parse(file.dump()), "exported.json");
}

TEST(CommandExport, ReplayingTheExportedCommandsGivesThePlansTrace) {
  const Plan plan = push_regrasp_press_plan();
  const ReplayOptions options;
  const motion::CommandTrajectory commands = exported_and_read_back(plan, options);
  const motion::Trace direct = replay_plan(plan, options);
  const motion::Trace from_commands = replay_commands(plan, commands, options);
  ASSERT_TRUE(direct.completed) << direct.stop_reason;
  ASSERT_EQ(from_commands.samples.size(), direct.samples.size());
  for (std::size_t i = 0; i < direct.samples.size(); ++i) {
    const motion::TraceSample& a = direct.samples[i];
    const motion::TraceSample& b = from_commands.samples[i];
    ASSERT_EQ(a.time, b.time);
    ASSERT_EQ(a.segment, b.segment);
    ASSERT_EQ(a.simulated.x, b.simulated.x) << "t = " << a.time;
    ASSERT_EQ(a.simulated.yaw, b.simulated.yaw) << "t = " << a.time;
    for (std::size_t f = 0; f < a.fingers.size(); ++f) {
      ASSERT_EQ(a.fingers[f].center, b.fingers[f].center) << "t = " << a.time << " finger " << f;
      ASSERT_EQ(a.fingers[f].normal_force, b.fingers[f].normal_force) << "t = " << a.time;
    }
  }
  EXPECT_EQ(motion::trace_digest(from_commands), motion::trace_digest(direct));
  EXPECT_FALSE(direct.guarded_stops.empty());
  EXPECT_EQ(from_commands.guarded_stops.size(), direct.guarded_stops.size());
}

TEST(CommandExport, EventsNameEveryPhaseAndTheGuardedApproachsStop) {
  const Plan plan = push_regrasp_press_plan();
  const ReplayOptions options;
  const motion::CommandTrajectory commands = exported_and_read_back(plan, options);
  std::set<std::string> kinds;
  for (const motion::CommandEvent& event : commands.events()) {
    kinds.insert(event.kind);
    EXPECT_LE(event.start, event.end);
  }
  for (const char* kind :
       {"lift", "travel", "approach", "guarded_approach", "press", "move", "unload", "hold"}) {
    EXPECT_TRUE(kinds.count(kind)) << kind;
  }
  const nlohmann::json file =
      motion::commands_to_json(commands, Body(plan.scene.object), options.guard_tolerance);
  int guarded = 0;
  for (const nlohmann::json& event : file["events"]) {
    if (event["event"] != "guarded_approach") continue;
    ++guarded;
    EXPECT_NE(event["stop_condition"].get<std::string>().find("first contact"), std::string::npos);
  }
  EXPECT_GE(guarded, 1);
  // A pressing finger pushes into its face: the top face, straight down.
  bool pressing = false;
  for (const nlohmann::json& sample : file["samples"]) {
    for (const nlohmann::json& finger : sample["fingers"]) {
      if (finger["force_direction"].is_null()) continue;
      pressing = true;
      EXPECT_NEAR(finger["force_direction"][2].get<double>(), -1.0, 1e-12);
    }
  }
  EXPECT_TRUE(pressing);
}

TEST(CommandExport, CsvHasOneRowPerSampleAndFinger) {
  const Plan plan = push_regrasp_press_plan();
  const motion::Schedule schedule(plan, {});
  const motion::CommandTrajectory commands =
      motion::CommandTrajectory::sample(schedule, 50.0, plan_digest(plan));
  const std::string csv = motion::commands_to_csv(commands, Body(plan.scene.object));
  const auto rows = static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n'));
  EXPECT_EQ(rows, 1 + commands.samples().size() * 2);
  EXPECT_EQ(csv.substr(0, csv.find('\n')).find("time,segment,object_x"), 0U);
  EXPECT_GE(commands.samples().back().time, schedule.duration());
  EXPECT_LT(commands.samples().back().time, schedule.duration() + 1.0 / 50.0);
}

TEST(CommandExport, AReplayRefusesAnotherPlansOrAnotherRatesCommands) {
  const Plan plan = push_regrasp_press_plan();
  const motion::Schedule schedule(plan, {});
  const motion::CommandTrajectory slow =
      motion::CommandTrajectory::sample(schedule, 100.0, plan_digest(plan));
  try {
    replay_commands(plan, slow);
    FAIL() << "a 100 Hz trajectory replayed at 1000 Hz";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("rate_hz"), std::string::npos) << error.what();
  }
  Plan other = plan;
  other.path.back().pose.x += 0.5;
  try {
    replay_commands(other, slow);
    FAIL() << "another plan's commands replayed";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("plan_digest"), std::string::npos) << error.what();
  }
  EXPECT_THROW(motion::CommandTrajectory::sample(schedule, 0.0, ""), std::invalid_argument);
}

}  // namespace
}  // namespace graspless::sim
