#pragma once

#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "graspless/model/body.hpp"
#include "graspless/model/plan.hpp"
#include "graspless/motion/command_source.hpp"
#include "graspless/motion/schedule.hpp"
#include "graspless/motion/trace.hpp"

// The timed commands a robot controller executes for a plan: every finger's target position,
// velocity, phase, mode and commanded normal force, sampled at a fixed rate from the schedule the
// replay follows, with the events (lift, travel, approach, guarded approach, press, move, unload,
// hold) taken from it.
namespace graspless::motion {

struct CommandSample {
  double time = 0.0;
  int segment = 0;
  Pose planned;                       // the object pose the commands were computed at
  std::vector<FingerTarget> fingers;  // per slot; the finger's force range is left out
};

// One stretch of time in which a finger does one thing.
struct CommandEvent {
  int finger = 0;
  std::string kind;  // absent, lift, travel, approach, guarded_approach, press, move, unload, hold
  double start = 0.0;
  double end = 0.0;
  // Guarded approaches only: what ends them on a robot as in the replay.
  std::string stop_condition;
};

class CommandTrajectory final : public CommandSource {
 public:
  // Samples `schedule` at t = k / rate_hz for k = 0, 1, ... up to its duration (which is the last
  // sample, on the grid or not). Throws std::invalid_argument for a rate that is not positive and
  // finite.
  static CommandTrajectory sample(const Schedule& schedule, double rate_hz,
                                  std::string plan_digest);

  double rate_hz() const { return rate_hz_; }
  const std::string& plan_digest() const { return plan_digest_; }
  const std::vector<CommandSample>& samples() const { return samples_; }
  // Derived from the samples: each finger's runs of one kind, in time order.
  std::vector<CommandEvent> events() const;

  const std::vector<Segment>& segments() const override { return segments_; }
  double duration() const override { return duration_; }
  int slot_count() const override { return slot_count_; }
  const ScheduleOptions& options() const override { return options_; }
  double guard_distance() const override { return guard_distance_; }
  // These read the sample nearest t: a replay stepping at the sampling rate gets exactly the
  // commands the schedule gave.
  int segment_at(double t) const override;
  Pose planned_pose(double t) const override;
  FingerTarget finger_target(int slot, double t) const override;

  // For parse_commands.
  CommandTrajectory(double rate_hz, std::string plan_digest, ScheduleOptions options,
                    double guard_distance, std::vector<Segment> segments, int slot_count,
                    double duration, std::vector<CommandSample> samples);

 private:
  const CommandSample& nearest(double t) const;

  double rate_hz_ = 0.0;
  std::string plan_digest_;
  ScheduleOptions options_;
  double guard_distance_ = 0.0;
  std::vector<Segment> segments_;
  int slot_count_ = 0;
  double duration_ = 0.0;
  std::vector<CommandSample> samples_;
};

// The stop condition of a guarded approach, as events and files state it.
std::string guarded_stop_condition(double guard_speed, double guard_tolerance);

// The JSON file: header, segments, events and samples, numbers at full precision (so that reading
// it back gives the same commands bit for bit). `body` gives each pressing finger's force
// direction; `guarded_stops`, when a replay's trace is given, lists where its guarded approaches
// stopped.
nlohmann::json commands_to_json(const CommandTrajectory& trajectory, const Body& body,
                                double guard_tolerance,
                                const std::vector<GuardedStop>& guarded_stops = {});
// One row per sample and finger; the columns are those of the JSON samples.
std::string commands_to_csv(const CommandTrajectory& trajectory, const Body& body);
// Reads the JSON file back. Throws InputError naming the source and the key.
CommandTrajectory parse_commands(const nlohmann::json& json, std::string_view source);
CommandTrajectory load_commands(const std::filesystem::path& path);

}  // namespace graspless::motion
