#include "graspless/motion/trace.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <span>
#include <string_view>

#include "graspless/model/atomic_file.hpp"
#include "graspless/model/digest.hpp"
#include "graspless/model/json_reader.hpp"
#include "graspless/model/scene.hpp"
#include "graspless/model/version.hpp"
#include "json_parts.hpp"
#include "trace_samples.hpp"

namespace graspless::motion {

using nlohmann::json;

namespace {

constexpr const char* kFormat = "graspless-trace";
// Version 2 added "plan_digest", "unchecked" and "graspless_version". A version 1 trace cannot be
// tied to its plan, so it is refused with the command that regenerates it. Version 3 added each
// finger's "friction" vector; a version 2 trace reads with none.
constexpr int kVersion = 3;
constexpr int kOldestReadVersion = 2;

Pose6 pose_from(const JsonNode& node) {
  const std::vector<double> v = node.numbers(6);
  return {v[0], v[1], v[2], v[3], v[4], v[5]};
}

int int_from(const JsonNode& node) { return static_cast<int>(node.integer(INT_MIN, INT_MAX)); }

std::optional<double> number_or_null(const JsonNode& node) {
  if (node.raw().is_null()) return std::nullopt;
  return node.number();
}

std::optional<std::string> string_or_null(const JsonNode& node) {
  if (node.raw().is_null()) return std::nullopt;
  return node.string();
}

}  // namespace

json schedule_to_json(const ScheduleOptions& o) {
  return {{"speed", o.speed},
          {"ramp_time", o.ramp_time},
          {"corner_angle_deg", o.corner_angle_deg},
          {"approach_gap", o.approach_gap},
          {"lift_distance", o.lift_distance},
          {"unload_time", o.unload_time},
          {"lift_time", o.lift_time},
          {"travel_speed", o.travel_speed},
          {"min_travel_time", o.min_travel_time},
          {"approach_time", o.approach_time},
          {"press_time", o.press_time},
          {"hold_time", o.hold_time},
          {"final_hold_time", o.final_hold_time},
          {"guard_distance", o.guard_distance},
          {"guard_speed", o.guard_speed}};
}

ScheduleOptions schedule_from(const JsonNode& node) {
  node.require_object({"speed", "ramp_time", "corner_angle_deg", "approach_gap", "lift_distance",
                       "unload_time", "lift_time", "travel_speed", "min_travel_time",
                       "approach_time", "press_time", "hold_time", "final_hold_time",
                       "guard_distance", "guard_speed"});
  auto number = [&](std::string_view key) { return node.child(key).number(); };
  ScheduleOptions o;
  o.speed = number("speed");
  o.ramp_time = number("ramp_time");
  o.corner_angle_deg = number("corner_angle_deg");
  o.approach_gap = number("approach_gap");
  o.lift_distance = number("lift_distance");
  o.unload_time = number("unload_time");
  o.lift_time = number("lift_time");
  o.travel_speed = number("travel_speed");
  o.min_travel_time = number("min_travel_time");
  o.approach_time = number("approach_time");
  o.press_time = number("press_time");
  o.hold_time = number("hold_time");
  o.final_hold_time = number("final_hold_time");
  // Traces recorded before guarded approaches existed approached in one go.
  const auto guard = node.optional_child("guard_distance");
  o.guard_distance = guard ? guard->number() : 0.0;
  const auto guard_speed = node.optional_child("guard_speed");
  o.guard_speed = guard_speed ? guard_speed->number() : 0.0;
  return o;
}

json segment_to_json(const Segment& s) {
  return {{"index", s.index},
          {"kind", to_string(s.kind)},
          {"start_time", s.start_time},
          {"end_time", s.end_time},
          {"first_waypoint", s.first_waypoint},
          {"last_waypoint", s.last_waypoint}};
}

Segment segment_from(const JsonNode& node) {
  node.require_object(
      {"index", "kind", "start_time", "end_time", "first_waypoint", "last_waypoint"});
  Segment s;
  s.index = int_from(node.child("index"));
  s.kind =
      *segment_kind_from_string(node.child("kind").one_of({"settle", "move", "regrasp", "hold"}));
  s.start_time = node.child("start_time").number();
  s.end_time = node.child("end_time").number();
  s.first_waypoint = int_from(node.child("first_waypoint"));
  s.last_waypoint = int_from(node.child("last_waypoint"));
  return s;
}

std::optional<FingerPhase> phase_from_string(std::string_view text) {
  for (FingerPhase phase : {FingerPhase::kAbsent, FingerPhase::kLift, FingerPhase::kTravel,
                            FingerPhase::kApproach, FingerPhase::kEngaged}) {
    if (text == to_string(phase)) return phase;
  }
  return std::nullopt;
}

std::optional<ControlMode> mode_from(const JsonNode& node) {
  if (node.raw().is_null()) return std::nullopt;
  const std::string mode = node.one_of({"position", "force"});
  return mode == to_string(ControlMode::kForce) ? ControlMode::kForce : ControlMode::kPosition;
}

std::vector<Segment> segments_from(const JsonNode& node) {
  std::vector<Segment> segments;
  for (std::size_t i = 0; i < node.array_size(); ++i) {
    const JsonNode element = node.element(i);
    segments.push_back(segment_from(element));
    if (segments.back().index != static_cast<int>(i)) {
      element.child("index").fail(std::to_string(i));
    }
  }
  return segments;
}

namespace {

FingerSample finger_from(const JsonNode& node, int version) {
  static constexpr std::array<std::string_view, 10> kKeys{"phase",
                                                          "mode",
                                                          "center",
                                                          "in_contact",
                                                          "contact_fraction",
                                                          "normal_force",
                                                          "tangential_force",
                                                          "commanded_force",
                                                          "slip",
                                                          "friction"};
  // Version 2 has every key but the last.
  node.require_object(std::span(kKeys).first(version >= 3 ? kKeys.size() : kKeys.size() - 1));
  FingerSample s;
  s.phase = *phase_from_string(
      node.child("phase").one_of({"absent", "lift", "travel", "approach", "engaged"}));
  s.mode = mode_from(node.child("mode"));
  const std::vector<double> c = node.child("center").numbers(3);
  s.center = {c[0], c[1], c[2]};
  s.in_contact = node.child("in_contact").boolean();
  s.contact_fraction = node.child("contact_fraction").in_range(0.0, 1.0);
  s.normal_force = node.child("normal_force").number();
  s.tangential_force = node.child("tangential_force").number();
  s.commanded_force = number_or_null(node.child("commanded_force"));
  const std::vector<double> slip = node.child("slip").numbers(2);
  s.slip = {slip[0], slip[1]};
  if (version >= 3) {
    const std::vector<double> friction = node.child("friction").numbers(3);
    s.friction = {friction[0], friction[1], friction[2]};
  }
  return s;
}

TraceSample sample_from(const JsonNode& node, int finger_count, int version) {
  node.require_object({"time", "segment", "planned", "simulated", "fingers"});
  TraceSample s;
  s.time = node.child("time").number();
  s.segment = int_from(node.child("segment"));
  s.planned = pose_from(node.child("planned"));
  s.simulated = pose_from(node.child("simulated"));
  const JsonNode fingers = node.child("fingers");
  if (fingers.array_size() != static_cast<std::size_t>(finger_count)) {
    fingers.fail("one entry per finger slot (finger_count = " + std::to_string(finger_count) + ")");
  }
  for (std::size_t i = 0; i < fingers.array_size(); ++i) {
    s.fingers.push_back(finger_from(fingers.element(i), version));
  }
  return s;
}

BlowUp blow_up_from(const JsonNode& node) {
  node.require_object({"time", "segment", "reason"});
  return {node.child("time").number(), int_from(node.child("segment")),
          node.child("reason").string()};
}

json guarded_stops_to_json(const std::vector<GuardedStop>& stops) {
  json array = json::array();
  for (const GuardedStop& stop : stops) {
    array.push_back({{"time", stop.time},
                     {"finger", stop.finger},
                     {"segment", stop.segment},
                     {"remaining_gap", compact(stop.remaining_gap)},
                     {"offset", compact(stop.offset)},
                     {"contact", stop.contact}});
  }
  return array;
}

std::vector<GuardedStop> guarded_stops_from(const JsonNode& node) {
  std::vector<GuardedStop> stops;
  for (std::size_t i = 0; i < node.array_size(); ++i) {
    const JsonNode element = node.element(i);
    element.require_object({"time", "finger", "segment", "remaining_gap", "offset", "contact"});
    stops.push_back({element.child("time").number(), int_from(element.child("finger")),
                     int_from(element.child("segment")), element.child("remaining_gap").number(),
                     element.child("offset").number(), element.child("contact").boolean()});
  }
  return stops;
}

ReplayStats stats_from(const JsonNode& node) {
  node.require_object({"sim_time_s", "wall_time_s", "cpu_time_s", "ticks", "speed", "cpu_speed"});
  ReplayStats stats;
  stats.sim_time_s = node.child("sim_time_s").number();
  stats.wall_time_s = node.child("wall_time_s").number();
  if (auto cpu = node.optional_child("cpu_time_s")) stats.cpu_time_s = cpu->number();
  stats.ticks = node.child("ticks").integer(0, INT64_MAX);
  return stats;
}

// Samples in time order, each in a known segment.
std::vector<TraceSample> samples_from(const JsonNode& node, const Trace& trace, int version) {
  const auto segment_count = static_cast<int>(trace.segments.size());
  std::vector<TraceSample> samples;
  samples.reserve(node.array_size());
  for (std::size_t i = 0; i < node.array_size(); ++i) {
    const JsonNode element = node.element(i);
    TraceSample sample = sample_from(element, trace.finger_count, version);
    if (sample.segment < 0 || sample.segment >= segment_count) {
      element.child("segment").fail("an index into \"segments\" (0 to " +
                                    std::to_string(segment_count - 1) + ")");
    }
    if (!samples.empty() && !(sample.time > samples.back().time)) {
      element.child("time").fail("a time later than the previous sample's");
    }
    samples.push_back(std::move(sample));
  }
  return samples;
}

}  // namespace

double Pose6::tilt() const {
  // For ZYX angles the object's z axis has world z component cos(pitch) cos(roll).
  return std::acos(std::clamp(std::cos(pitch) * std::cos(roll), -1.0, 1.0));
}

namespace {

// Every key of the file, with the samples left empty: append_samples_text writes them.
json header_to_json(const Trace& trace) {
  json segments = json::array();
  for (const Segment& s : trace.segments) segments.push_back(segment_to_json(s));
  json blow_up = nullptr;
  if (trace.blow_up) {
    blow_up = {{"time", trace.blow_up->time},
               {"segment", trace.blow_up->segment},
               {"reason", trace.blow_up->reason}};
  }
  return {{"format", kFormat},
          {"version", kVersion},
          {"graspless_version", version_string()},
          {"plan_digest", trace.plan_digest},
          {"unchecked", trace.unchecked},
          {"pose_layout", {"x", "y", "z", "roll", "pitch", "yaw"}},
          {"time_step", trace.time_step},
          {"sample_rate", trace.sample_rate},
          {"solver_iterations", trace.solver_iterations},
          {"contact_tolerance", trace.contact_tolerance},
          {"schedule", schedule_to_json(trace.schedule)},
          {"finger_count", trace.finger_count},
          {"completed", trace.completed},
          {"stop_reason", trace.stop_reason.empty() ? json(nullptr) : json(trace.stop_reason)},
          {"blow_up", std::move(blow_up)},
          {"guarded_stops", guarded_stops_to_json(trace.guarded_stops)},
          {"stats",
           {{"sim_time_s", trace.stats.sim_time_s},
            {"wall_time_s", trace.stats.wall_time_s},
            {"cpu_time_s", trace.stats.cpu_time_s},
            {"ticks", trace.stats.ticks},
            {"speed", trace.stats.speed()},
            {"cpu_speed", trace.stats.cpu_speed()}}},
          {"segments", std::move(segments)},
          {"samples", json::array()}};
}

// The header's text with the samples in their array.
std::string with_samples(const json& header, const std::string& samples) {
  std::string text = header.dump();
  // Inside a string a quote is escaped, so this can only be the key itself.
  constexpr std::string_view kEmpty = "\"samples\":[]";
  const std::size_t at = text.find(kEmpty);
  assert(at != std::string::npos);
  text.insert(at + kEmpty.size() - 1, samples);
  return text;
}

}  // namespace

Trace parse_trace(const json& document, std::string_view source) {
  const JsonNode top(document, std::string(source), "");
  if (top.child("format").string() != kFormat) top.child("format").fail("\"graspless-trace\"");
  const JsonNode version = top.child("version");
  if (version.raw().is_number_integer() && version.raw().get<std::int64_t>() == 1) {
    throw InputError(std::string(source) +
                     ": key 'version': a version 1 trace records no plan digest, so it cannot "
                     "be matched with its plan; regenerate it with `graspless replay PLAN -o "
                     "TRACE` (expected version " +
                     std::to_string(kVersion) + ")");
  }
  const int file_version = static_cast<int>(version.integer(kOldestReadVersion, kVersion));
  top.require_object({"format", "version", "graspless_version", "plan_digest", "unchecked",
                      "pose_layout", "time_step", "sample_rate", "solver_iterations",
                      "contact_tolerance", "schedule", "finger_count", "completed", "stop_reason",
                      "blow_up", "guarded_stops", "stats", "segments", "samples"});
  Trace trace;
  trace.written_by = top.child("graspless_version").string();
  trace.plan_digest = top.child("plan_digest").string();
  trace.unchecked = top.child("unchecked").boolean();
  trace.time_step = top.child("time_step").positive();
  trace.sample_rate = top.child("sample_rate").positive();
  trace.solver_iterations = int_from(top.child("solver_iterations"));
  trace.contact_tolerance = top.child("contact_tolerance").number();
  trace.schedule = schedule_from(top.child("schedule"));
  trace.finger_count = static_cast<int>(top.child("finger_count").integer(0, INT_MAX));
  trace.completed = top.child("completed").boolean();
  trace.stop_reason = string_or_null(top.child("stop_reason")).value_or("");
  if (const JsonNode blow_up = top.child("blow_up"); !blow_up.raw().is_null()) {
    trace.blow_up = blow_up_from(blow_up);
  }
  if (const auto stops = top.optional_child("guarded_stops")) {
    trace.guarded_stops = guarded_stops_from(*stops);
  }
  trace.stats = stats_from(top.child("stats"));
  trace.segments = segments_from(top.child("segments"));
  trace.samples = samples_from(top.child("samples"), trace, file_version);
  return trace;
}

json trace_to_json(const Trace& trace) { return json::parse(serialize_trace(trace).text); }

std::string trace_digest(const Trace& trace) { return serialize_trace(trace).digest; }

SerializedTrace serialize_trace(const Trace& trace) {
  json header = header_to_json(trace);
  std::string samples;
  append_samples_text(trace.samples, samples);
  SerializedTrace serialized;
  serialized.text = with_samples(header, samples) + "\n";
  // The timings and the writer differ between runs of the same replay, so they are not digested.
  header.erase("stats");
  header.erase("graspless_version");
  serialized.digest = sha256_digest(with_samples(header, samples));
  return serialized;
}

void save_trace(const SerializedTrace& serialized, const std::filesystem::path& path) {
  write_file_atomically(path, serialized.text);
}

Trace load_trace(const std::filesystem::path& path) {
  return parse_trace(read_json_file(path), path.string());
}

void save_trace(const Trace& trace, const std::filesystem::path& path) {
  save_trace(serialize_trace(trace), path);
}

}  // namespace graspless::motion
