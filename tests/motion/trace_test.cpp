#include "graspless/motion/trace.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "graspless/model/scene.hpp"

namespace graspless::motion {
namespace {

Trace small_trace() {
  Trace trace;
  trace.finger_count = 2;
  trace.completed = true;
  trace.segments = {{0, SegmentKind::kSettle, 0.0, 1.0, 0, 0},
                    {1, SegmentKind::kMove, 1.0, 3.0, 1, 20}};
  for (int i = 0; i < 3; ++i) {
    TraceSample s;
    s.time = 0.01 * i;
    s.segment = i == 2 ? 1 : 0;
    s.planned = {1.0 + i, 2.0, 0.0, 0.0, 0.0, 0.25};
    s.simulated = {1.0 + i, 2.001, 1e-7, 0.001, -0.002, 0.2501};
    FingerSample position;
    position.phase = FingerPhase::kEngaged;
    position.mode = ControlMode::kPosition;
    position.center = {0.5, 1.5, 2.0};
    position.in_contact = true;
    position.contact_fraction = 1.0;
    position.normal_force = 2.45;
    position.tangential_force = 0.1;
    position.slip = {0.001, -0.002};
    position.friction = {0.06, -0.08, -0.0};
    FingerSample force = position;
    force.mode = ControlMode::kForce;
    force.commanded_force = 10.0;
    s.fingers = {position, force};
    trace.samples.push_back(s);
  }
  trace.blow_up = BlowUp{0.02, 1, "runaway object speed 30"};
  trace.stats.sim_time_s = 3.0;
  trace.stats.wall_time_s = 0.1;
  trace.stats.cpu_time_s = 0.05;
  trace.stats.ticks = 3000;
  trace.schedule.corner_angle_deg = 2.5;
  return trace;
}

std::filesystem::path temp_path(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("graspless_sim_test_" + name);
}

// validation.json names the trace by this digest, computed from the trace in memory (verify) or
// read back from its file (validate): both must agree, whatever the timings say.
TEST(Trace, DigestSurvivesTheFileAndIgnoresTimings) {
  Trace trace = small_trace();
  trace.plan_digest = "sha256:0123";
  trace.unchecked = true;
  const auto path = temp_path("digest_trace.json");
  save_trace(trace, path);
  const Trace loaded = load_trace(path);
  std::filesystem::remove(path);
  EXPECT_EQ(loaded.plan_digest, "sha256:0123");
  EXPECT_TRUE(loaded.unchecked);
  EXPECT_EQ(trace_digest(loaded), trace_digest(trace));
  Trace slower = trace;
  slower.stats.wall_time_s = 99.0;
  EXPECT_EQ(trace_digest(slower), trace_digest(trace));
  Trace pushed = trace;
  pushed.samples[1].fingers[0].normal_force += 0.5;
  EXPECT_NE(trace_digest(pushed), trace_digest(trace));
  Trace other_plan = trace;
  other_plan.plan_digest = "sha256:4567";
  EXPECT_NE(trace_digest(other_plan), trace_digest(trace));
}

TEST(Trace, RoundTripsThroughItsFile) {
  const Trace trace = small_trace();
  const auto path = temp_path("trace.json");
  save_trace(trace, path);
  const Trace loaded = load_trace(path);
  std::filesystem::remove(path);
  ASSERT_EQ(loaded.samples.size(), trace.samples.size());
  EXPECT_EQ(loaded.finger_count, 2);
  ASSERT_EQ(loaded.segments.size(), 2u);
  EXPECT_EQ(loaded.segments[1].kind, SegmentKind::kMove);
  EXPECT_EQ(loaded.segments[1].last_waypoint, 20);
  EXPECT_DOUBLE_EQ(loaded.samples[2].time, 0.02);
  EXPECT_NEAR(loaded.samples[1].simulated.pitch, -0.002, 1e-12);
  EXPECT_EQ(loaded.samples[1].fingers[0].mode, ControlMode::kPosition);
  EXPECT_FALSE(loaded.samples[1].fingers[0].commanded_force);
  EXPECT_EQ(loaded.samples[1].fingers[1].commanded_force, 10.0);
  EXPECT_NEAR(loaded.samples[1].fingers[1].slip.y(), -0.002, 1e-12);
  ASSERT_TRUE(loaded.blow_up);
  EXPECT_EQ(loaded.blow_up->reason, "runaway object speed 30");
  EXPECT_DOUBLE_EQ(loaded.stats.speed(), 30.0);
  EXPECT_DOUBLE_EQ(loaded.stats.cpu_time_s, 0.05);
  EXPECT_DOUBLE_EQ(loaded.stats.cpu_speed(), 60.0);
  EXPECT_EQ(loaded.schedule.speed, trace.schedule.speed);
  EXPECT_EQ(loaded.schedule.corner_angle_deg, trace.schedule.corner_angle_deg);
  EXPECT_EQ(loaded.samples[1].fingers[0].friction, Eigen::Vector3d(0.06, -0.08, 0.0));
  EXPECT_TRUE(std::signbit(loaded.samples[1].fingers[0].friction.z()));
}

// The file is written without a JSON document in between; what it holds must read back as the
// same numbers (nine significant digits) for the digest to survive the file.
TEST(Trace, FileNumbersReadBackExactly) {
  Trace trace = small_trace();
  TraceSample& sample = trace.samples[1];
  sample.simulated = {1.0 / 3.0, -2e-300, 123456789012.0, -0.0, 5e-324, 1e21};
  sample.fingers[0].normal_force = 0.1 + 0.2;
  const SerializedTrace serialized = serialize_trace(trace);
  EXPECT_EQ(serialized.digest, trace_digest(trace));
  const Trace loaded = parse_trace(nlohmann::json::parse(serialized.text), "written.json");
  const Pose6& p = loaded.samples[1].simulated;
  EXPECT_EQ(p.x, 0.333333333);
  EXPECT_EQ(p.y, -2e-300);
  EXPECT_EQ(p.z, 123456789000.0);
  EXPECT_TRUE(p.roll == 0.0 && std::signbit(p.roll));
  EXPECT_EQ(p.yaw, 1e21);
  EXPECT_EQ(loaded.samples[1].fingers[0].normal_force, 0.3);
  EXPECT_EQ(serialize_trace(loaded).text, serialized.text);
}

// The message must name the file, the key and what would be accepted.
void expect_input_error(const nlohmann::json& document, const std::string& key,
                        const std::string& accepted) {
  try {
    parse_trace(document, "broken.json");
    FAIL() << "accepted a trace with a bad " << key;
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("broken.json"), std::string::npos) << message;
    EXPECT_NE(message.find(key), std::string::npos) << message;
    EXPECT_NE(message.find(accepted), std::string::npos) << message;
  }
}

TEST(Trace, BadFilesNameFileKeyAndExpectation) {
  const nlohmann::json good = trace_to_json(small_trace());
  EXPECT_NO_THROW(parse_trace(good, "good.json"));

  nlohmann::json wrong_format = good;
  wrong_format["format"] = "graspless-plan";
  expect_input_error(wrong_format, "format", "graspless-trace");

  nlohmann::json missing = good;
  missing.erase("time_step");
  expect_input_error(missing, "time_step", "missing");

  nlohmann::json bad_force = good;
  bad_force["samples"][1]["fingers"][0]["normal_force"] = "strong";
  expect_input_error(bad_force, "samples[1].fingers[0].normal_force", "a number");

  nlohmann::json bad_mode = good;
  bad_mode["samples"][0]["fingers"][1]["mode"] = "grip";
  expect_input_error(bad_mode, "samples[0].fingers[1].mode", "\"position\"");

  nlohmann::json bad_segment = good;
  bad_segment["samples"][2]["segment"] = 7;
  expect_input_error(bad_segment, "samples[2].segment", "index into \"segments\"");

  nlohmann::json short_pose = good;
  short_pose["samples"][0]["simulated"] = {1, 2, 3};
  expect_input_error(short_pose, "samples[0].simulated", "an array of 6");

  nlohmann::json backwards = good;
  backwards["samples"][2]["time"] = 0.0;
  expect_input_error(backwards, "samples[2].time", "later than");

  nlohmann::json too_few_fingers = good;
  too_few_fingers["samples"][0]["fingers"].erase(1);
  expect_input_error(too_few_fingers, "samples[0].fingers", "finger_count = 2");
}

// Version 2 traces, written before the friction direction was recorded, still read.
TEST(Trace, ReadsVersionTwoWithoutFriction) {
  nlohmann::json old = trace_to_json(small_trace());
  old["version"] = 2;
  for (auto& sample : old["samples"]) {
    for (auto& finger : sample["fingers"]) finger.erase("friction");
  }
  const Trace loaded = parse_trace(old, "old.json");
  EXPECT_EQ(loaded.samples[0].fingers[0].friction, Eigen::Vector3d::Zero());
  EXPECT_DOUBLE_EQ(loaded.samples[0].fingers[0].tangential_force, 0.1);

  nlohmann::json current = trace_to_json(small_trace());
  current["samples"][0]["fingers"][0].erase("friction");
  expect_input_error(current, "samples[0].fingers[0].friction", "missing");
}

TEST(Trace, UnreadableFileIsAnInputError) {
  const auto path = temp_path("not_json.json");
  std::ofstream(path) << "{ not json";
  EXPECT_THROW(load_trace(path), InputError);
  std::filesystem::remove(path);
  EXPECT_THROW(load_trace(temp_path("does_not_exist.json")), InputError);
}

TEST(Pose6, TiltCombinesRollAndPitch) {
  EXPECT_NEAR((Pose6{0, 0, 0, 0.0, 0.0, 1.0}).tilt(), 0.0, 1e-12);
  EXPECT_NEAR((Pose6{0, 0, 0, 0.1, 0.0, 0.0}).tilt(), 0.1, 1e-12);
  EXPECT_NEAR((Pose6{0, 0, 0, 0.0, -0.2, 0.0}).tilt(), 0.2, 1e-12);
  EXPECT_GT((Pose6{0, 0, 0, 0.1, 0.1, 0.0}).tilt(), 0.1);
}

}  // namespace
}  // namespace graspless::motion
