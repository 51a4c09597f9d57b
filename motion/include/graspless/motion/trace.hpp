#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "graspless/model/control.hpp"
#include "graspless/model/pose.hpp"
#include "graspless/motion/schedule.hpp"

namespace graspless::motion {

// A full 3-D pose: position of the object frame's origin and ZYX Euler angles (yaw about z, then
// pitch about y, then roll about x).
struct Pose6 {
  double x = 0.0, y = 0.0, z = 0.0;
  double roll = 0.0, pitch = 0.0, yaw = 0.0;

  static Pose6 planar(const Pose& pose) { return {pose.x, pose.y, 0.0, 0.0, 0.0, pose.theta}; }
  // Angle between the object's z axis and the world's.
  double tilt() const;
};

// One finger slot at one sample. Forces are averages over the ticks since the previous sample;
// the rest is the state at the sample time.
struct FingerSample {
  FingerPhase phase = FingerPhase::kAbsent;
  std::optional<ControlMode> mode;  // of the finger the slot is working for
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  bool in_contact = false;
  double contact_fraction = 0.0;  // share of the ticks in contact
  double normal_force = 0.0;
  double tangential_force = 0.0;  // mean magnitude of the friction force
  // Mean friction force the finger exerts on the object, world frame (zero in traces written
  // before it was recorded).
  Eigen::Vector3d friction = Eigen::Vector3d::Zero();
  std::optional<double> commanded_force;  // force-controlled fingers only
  // Drift of the contact point on the face, in face coordinates (du, dv), since the finger first
  // touched in this segment.
  Eigen::Vector2d slip = Eigen::Vector2d::Zero();
};

struct TraceSample {
  double time = 0.0;
  int segment = 0;
  Pose6 planned;
  Pose6 simulated;
  std::vector<FingerSample> fingers;
};

struct BlowUp {
  double time = 0.0;
  int segment = 0;
  std::string reason;
};

// Where a position-controlled finger's guarded approach stopped. `remaining_gap` is how far short
// of the planned face it stopped, along the planned normal (how deep an open-loop approach would
// have pushed in; negative when the object stood back); `offset` is the whole distance from the
// planned contact. A sudden blow-up right after a stop with a large remaining gap is an execution
// error, not a model error.
struct GuardedStop {
  double time = 0.0;
  int finger = 0;
  int segment = 0;
  double remaining_gap = 0.0;
  double offset = 0.0;
  bool contact = true;  // false when the approach ran out of time before touching
};

struct ReplayStats {
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;
  double cpu_time_s = 0.0;  // of the replaying thread: what the replay costs, whatever the load
  std::int64_t ticks = 0;
  // Simulated seconds per wall-clock second, and per CPU second.
  double speed() const { return wall_time_s > 0.0 ? sim_time_s / wall_time_s : 0.0; }
  double cpu_speed() const { return cpu_time_s > 0.0 ? sim_time_s / cpu_time_s : 0.0; }
};

// The recorded replay of one plan.
struct Trace {
  double time_step = 1e-3;
  double sample_rate = 100.0;
  int solver_iterations = 100;
  double contact_tolerance = 0.01;
  ScheduleOptions schedule;  // timing, so the validator can rebuild the planned motion
  int finger_count = 0;
  std::vector<Segment> segments;
  std::vector<TraceSample> samples;
  std::optional<BlowUp> blow_up;
  std::vector<GuardedStop> guarded_stops;
  // False when the replay stopped early (a blow-up or the wall-clock limit).
  bool completed = false;
  std::string stop_reason;  // why it stopped early
  ReplayStats stats;
  // The digest of the plan replayed (plan_digest()), which ties the trace to that plan.
  std::string plan_digest;
  // True when the plan was replayed without passing the plan check first (an experiment).
  bool unchecked = false;
  std::string written_by;  // as read from a file: the graspless that wrote it
};

// The SHA-256 of the trace's content ("sha256:<hex>"), without its timings and writer, so the
// same replay gives the same digest on every run.
std::string trace_digest(const Trace& trace);

nlohmann::json trace_to_json(const Trace& trace);
// Throws InputError naming `source`, the key and what would be accepted.
Trace parse_trace(const nlohmann::json& json, std::string_view source);
Trace load_trace(const std::filesystem::path& path);
// Written atomically.
void save_trace(const Trace& trace, const std::filesystem::path& path);

// A trace serialised once: the file's text and its digest come from one JSON document, so a
// fresh replay that is validated and saved is converted once (that is a tenth of a replay).
struct SerializedTrace {
  std::string text;    // what save_trace writes
  std::string digest;  // trace_digest() of the trace
};
SerializedTrace serialize_trace(const Trace& trace);
void save_trace(const SerializedTrace& serialized, const std::filesystem::path& path);

}  // namespace graspless::motion
