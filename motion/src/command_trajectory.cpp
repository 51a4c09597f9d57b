#include "graspless/motion/command_trajectory.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <utility>

#include "graspless/model/json_reader.hpp"
#include "graspless/model/scene.hpp"
#include "graspless/model/version.hpp"
#include "json_parts.hpp"

namespace graspless::motion {

using nlohmann::json;

namespace {

constexpr const char* kFormat = "graspless-commands";
constexpr int kVersion = 1;

bool force_controlled(const FingerTarget& target) { return target.force_controlled(); }

// What the finger in `slot` is doing at sample `index`: the event it belongs to.
std::string event_kind(const CommandTrajectory& trajectory, std::size_t index, int slot) {
  const CommandSample& sample = trajectory.samples()[index];
  const FingerTarget& target = sample.fingers[static_cast<std::size_t>(slot)];
  if (target.phase == FingerPhase::kApproach) {
    // Position fingers creep the last guard distance and stop at first contact.
    return !force_controlled(target) && target.gap <= trajectory.guard_distance() + 1e-12
               ? "guarded_approach"
               : "approach";
  }
  // Absent, lifting and travelling fingers do what their phase says.
  if (target.phase != FingerPhase::kEngaged) return to_string(target.phase);
  const auto& segments = trajectory.segments();
  const auto segment = static_cast<std::size_t>(
      std::clamp<int>(sample.segment, 0, std::max(0, static_cast<int>(segments.size()) - 1)));
  if (!segments.empty() && segments[segment].kind == SegmentKind::kMove) return "move";
  if (!force_controlled(target)) return "hold";
  const double command = target.finger->control.normal_force;
  if (std::fabs(target.normal_force - command) <= 1e-9 * std::max(1.0, command)) return "hold";
  const double before =
      index > 0
          ? trajectory.samples()[index - 1].fingers[static_cast<std::size_t>(slot)].normal_force
          : 0.0;
  return target.normal_force >= before ? "press" : "unload";
}

json vector_json(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

Eigen::Vector3d vector_from(const JsonNode& node) {
  const std::vector<double> v = node.numbers(3);
  return {v[0], v[1], v[2]};
}

// The direction a pressing finger pushes in (world), into its face at the planned pose.
std::optional<Eigen::Vector3d> force_direction(const Body& body, const Pose& planned,
                                               const FingerTarget& target) {
  if (!target.finger || !force_controlled(target) || target.phase != FingerPhase::kEngaged) {
    return std::nullopt;
  }
  return -(pose_transform(planned).linear() * body.face(target.finger->location.face).normal);
}

json finger_json(const Body& body, const Pose& planned, const FingerTarget& target) {
  json finger = {{"phase", to_string(target.phase)},
                 {"mode", nullptr},
                 {"face", nullptr},
                 {"u", nullptr},
                 {"v", nullptr},
                 {"command", nullptr},
                 {"center", vector_json(target.center)},
                 {"velocity", vector_json(target.velocity)},
                 {"gap", target.gap},
                 {"normal_force", target.normal_force},
                 {"force_direction", nullptr}};
  if (target.finger) {
    finger["mode"] = to_string(target.finger->control.mode);
    finger["face"] = target.finger->location.face;
    finger["u"] = target.finger->location.u;
    finger["v"] = target.finger->location.v;
    finger["command"] = target.finger->control.normal_force;
  }
  if (const auto direction = force_direction(body, planned, target)) {
    finger["force_direction"] = vector_json(*direction);
  }
  return finger;
}

FingerTarget finger_from(const JsonNode& node) {
  node.require_object({"phase", "mode", "face", "u", "v", "command", "center", "velocity", "gap",
                       "normal_force", "force_direction"});
  FingerTarget target;
  target.phase = *phase_from_string(
      node.child("phase").one_of({"absent", "lift", "travel", "approach", "engaged"}));
  if (const std::optional<ControlMode> mode = mode_from(node.child("mode"))) {
    PlannedFinger finger;
    finger.control.mode = *mode;
    finger.control.normal_force = node.child("command").non_negative();
    finger.location.face = static_cast<int>(node.child("face").integer(0, INT_MAX));
    finger.location.u = node.child("u").number();
    finger.location.v = node.child("v").number();
    target.finger = finger;
  }
  target.center = vector_from(node.child("center"));
  target.velocity = vector_from(node.child("velocity"));
  target.gap = node.child("gap").number();
  target.normal_force = node.child("normal_force").non_negative();
  return target;
}

CommandSample sample_from(const JsonNode& node, int slots, int segments) {
  node.require_object({"time", "segment", "object", "fingers"});
  CommandSample sample;
  sample.time = node.child("time").number();
  sample.segment = static_cast<int>(node.child("segment").integer(0, std::max(0, segments - 1)));
  const std::vector<double> object = node.child("object").numbers(3);
  sample.planned = {object[0], object[1], object[2]};
  const JsonNode fingers = node.child("fingers");
  fingers.require_array_size(static_cast<std::size_t>(slots));
  for (int s = 0; s < slots; ++s) {
    sample.fingers.push_back(finger_from(fingers.element(static_cast<std::size_t>(s))));
  }
  return sample;
}

json event_json(const CommandEvent& event) {
  json entry = {
      {"finger", event.finger}, {"event", event.kind}, {"start", event.start}, {"end", event.end}};
  if (!event.stop_condition.empty()) entry["stop_condition"] = event.stop_condition;
  return entry;
}

std::string csv_number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", value);
  return text;
}

}  // namespace

CommandTrajectory::CommandTrajectory(double rate_hz, std::string plan_digest,
                                     ScheduleOptions options, double guard_distance,
                                     std::vector<Segment> segments, int slot_count, double duration,
                                     std::vector<CommandSample> samples)
    : rate_hz_(rate_hz),
      plan_digest_(std::move(plan_digest)),
      options_(options),
      guard_distance_(guard_distance),
      segments_(std::move(segments)),
      slot_count_(slot_count),
      duration_(duration),
      samples_(std::move(samples)) {}

CommandTrajectory CommandTrajectory::sample(const Schedule& schedule, double rate_hz,
                                            std::string plan_digest) {
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz)) {
    throw std::invalid_argument("command rate must be positive and finite, got " +
                                std::to_string(rate_hz));
  }
  // k * step, not k / rate: a replay stepping at this rate computes its times the same way, so
  // it meets these samples exactly. The last sample is at or just past the end.
  const double step = 1.0 / rate_hz;
  const auto last = static_cast<std::int64_t>(std::ceil(schedule.duration() * rate_hz - 1e-9));
  std::vector<CommandSample> samples;
  samples.reserve(static_cast<std::size_t>(last + 1));
  for (std::int64_t k = 0; k <= last; ++k) {
    const double t = static_cast<double>(k) * step;
    CommandSample sample{t, schedule.segment_at(t), schedule.planned_pose(t), {}};
    for (int s = 0; s < schedule.slot_count(); ++s) {
      FingerTarget target = schedule.finger_target(s, t);
      // A prediction, not a command: a robot is never told it.
      if (target.finger) target.finger->force_range.reset();
      sample.fingers.push_back(std::move(target));
    }
    samples.push_back(std::move(sample));
  }
  return CommandTrajectory(rate_hz, std::move(plan_digest), schedule.options(),
                           schedule.guard_distance(), schedule.segments(), schedule.slot_count(),
                           schedule.duration(), std::move(samples));
}

const CommandSample& CommandTrajectory::nearest(double t) const {
  const auto index = std::clamp<std::int64_t>(std::llround(t * rate_hz_), 0,
                                              static_cast<std::int64_t>(samples_.size()) - 1);
  return samples_[static_cast<std::size_t>(index)];
}

int CommandTrajectory::segment_at(double t) const { return nearest(t).segment; }
Pose CommandTrajectory::planned_pose(double t) const { return nearest(t).planned; }
FingerTarget CommandTrajectory::finger_target(int slot, double t) const {
  return nearest(t).fingers.at(static_cast<std::size_t>(slot));
}

std::vector<CommandEvent> CommandTrajectory::events() const {
  std::vector<CommandEvent> events;
  for (int slot = 0; slot < slot_count_; ++slot) {
    for (std::size_t i = 0; i < samples_.size(); ++i) {
      const std::string kind = event_kind(*this, i, slot);
      if (!events.empty() && events.back().finger == slot && events.back().kind == kind) {
        events.back().end = samples_[i].time;
        continue;
      }
      if (!events.empty() && events.back().finger == slot) events.back().end = samples_[i].time;
      events.push_back({slot, kind, samples_[i].time, samples_[i].time, ""});
    }
  }
  return events;
}

std::string guarded_stop_condition(double guard_speed, double guard_tolerance) {
  char text[256];
  std::snprintf(text, sizeof text,
                "creep along the face normal at %g length units per second and stop at first "
                "contact (a contact point, or a gap below %g), then follow the planned path "
                "shifted by where the finger stopped",
                guard_speed, guard_tolerance);
  return text;
}

json commands_to_json(const CommandTrajectory& trajectory, const Body& body, double guard_tolerance,
                      const std::vector<GuardedStop>& guarded_stops) {
  json segments = json::array();
  for (const Segment& segment : trajectory.segments()) segments.push_back(segment_to_json(segment));
  json events = json::array();
  const std::string stop =
      guarded_stop_condition(trajectory.options().guard_speed, guard_tolerance);
  for (CommandEvent event : trajectory.events()) {
    if (event.kind == "guarded_approach") event.stop_condition = stop;
    events.push_back(event_json(event));
  }
  json samples = json::array();
  for (const CommandSample& sample : trajectory.samples()) {
    json fingers = json::array();
    for (const FingerTarget& target : sample.fingers) {
      fingers.push_back(finger_json(body, sample.planned, target));
    }
    samples.push_back({{"time", sample.time},
                       {"segment", sample.segment},
                       {"object", {sample.planned.x, sample.planned.y, sample.planned.theta}},
                       {"fingers", std::move(fingers)}});
  }
  json stops = json::array();
  for (const GuardedStop& s : guarded_stops) {
    stops.push_back({{"time", s.time},
                     {"finger", s.finger},
                     {"segment", s.segment},
                     {"remaining_gap", s.remaining_gap},
                     {"offset", s.offset},
                     {"contact", s.contact}});
  }
  return {{"format", kFormat},
          {"version", kVersion},
          {"graspless_version", version_string()},
          {"plan_digest", trajectory.plan_digest()},
          {"rate_hz", trajectory.rate_hz()},
          {"duration", trajectory.duration()},
          {"finger_count", trajectory.slot_count()},
          {"guard_distance", trajectory.guard_distance()},
          {"schedule", schedule_to_json(trajectory.options())},
          {"segments", std::move(segments)},
          {"events", std::move(events)},
          {"replayed_guarded_stops", std::move(stops)},
          {"samples", std::move(samples)}};
}

std::string commands_to_csv(const CommandTrajectory& trajectory, const Body& body) {
  std::string csv =
      "time,segment,object_x,object_y,object_theta,finger,event,phase,mode,face,u,v,x,y,z,vx,vy,"
      "vz,gap,normal_force,command,force_dir_x,force_dir_y,force_dir_z\n";
  const auto& samples = trajectory.samples();
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const CommandSample& sample = samples[i];
    for (int slot = 0; slot < trajectory.slot_count(); ++slot) {
      const FingerTarget& target = sample.fingers[static_cast<std::size_t>(slot)];
      std::vector<std::string> fields = {
          csv_number(sample.time),          std::to_string(sample.segment),
          csv_number(sample.planned.x),     csv_number(sample.planned.y),
          csv_number(sample.planned.theta), std::to_string(slot),
          event_kind(trajectory, i, slot),  to_string(target.phase)};
      if (target.finger) {
        fields.insert(
            fields.end(),
            {to_string(target.finger->control.mode), std::to_string(target.finger->location.face),
             csv_number(target.finger->location.u), csv_number(target.finger->location.v)});
      } else {
        fields.insert(fields.end(), 4, "");
      }
      for (const Eigen::Vector3d& v : {target.center, target.velocity}) {
        fields.insert(fields.end(), {csv_number(v.x()), csv_number(v.y()), csv_number(v.z())});
      }
      fields.insert(fields.end(), {csv_number(target.gap), csv_number(target.normal_force),
                                   target.finger ? csv_number(target.finger->control.normal_force)
                                                 : std::string()});
      if (const auto direction = force_direction(body, sample.planned, target)) {
        fields.insert(fields.end(), {csv_number(direction->x()), csv_number(direction->y()),
                                     csv_number(direction->z())});
      } else {
        fields.insert(fields.end(), 3, "");
      }
      for (std::size_t f = 0; f < fields.size(); ++f) {
        if (f > 0) csv.push_back(',');
        csv.append(fields[f]);
      }
      csv.push_back('\n');
    }
  }
  return csv;
}

CommandTrajectory parse_commands(const json& document, std::string_view source) {
  const JsonNode root(document, std::string(source), "");
  root.require_object({"format", "version", "graspless_version", "plan_digest", "rate_hz",
                       "duration", "finger_count", "guard_distance", "schedule", "segments",
                       "events", "replayed_guarded_stops", "samples"});
  root.child("format").one_of({kFormat});
  root.child("version").integer(kVersion, kVersion);
  const double rate = root.child("rate_hz").positive();
  const int slots = static_cast<int>(root.child("finger_count").integer(0, 64));
  std::vector<Segment> segments = segments_from(root.child("segments"));
  const JsonNode samples_node = root.child("samples");
  std::vector<CommandSample> samples;
  for (std::size_t i = 0; i < samples_node.array_size(); ++i) {
    samples.push_back(
        sample_from(samples_node.element(i), slots, static_cast<int>(segments.size())));
    const double expected = static_cast<double>(i) / rate;
    if (std::fabs(samples.back().time - expected) > 1e-6 / rate) {
      samples_node.element(i).child("time").fail("the sample time " + std::to_string(expected) +
                                                 " of a trajectory at " + std::to_string(rate) +
                                                 " Hz");
    }
  }
  if (samples.empty()) samples_node.fail("at least one sample");
  return CommandTrajectory(rate, root.child("plan_digest").string(),
                           schedule_from(root.child("schedule")),
                           root.child("guard_distance").non_negative(), std::move(segments), slots,
                           root.child("duration").non_negative(), std::move(samples));
}

CommandTrajectory load_commands(const std::filesystem::path& path) {
  return parse_commands(read_json_file(path), path.string());
}

}  // namespace graspless::motion
