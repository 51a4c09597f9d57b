#include "graspless/sim/trace.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>

#include "graspless/model/atomic_file.hpp"
#include "graspless/model/scene.hpp"
#include "graspless/sim/json_fields.hpp"

namespace graspless::sim {

using nlohmann::json;

namespace {

constexpr const char* kFormat = "graspless-trace";
constexpr int kVersion = 1;

// Nine significant digits keep the file a third of its full-precision size and are far below
// what the physics resolves.
double compact(double value) {
  if (value == 0.0 || !std::isfinite(value)) return value;
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.9g", value);
  return std::strtod(buffer, nullptr);
}

json compact_array(std::initializer_list<double> values) {
  json array = json::array();
  for (double v : values) array.push_back(compact(v));
  return array;
}

json pose_to_json(const Pose6& p) { return compact_array({p.x, p.y, p.z, p.roll, p.pitch, p.yaw}); }

Pose6 pose_from(const JsonFields& fields, std::string_view key) {
  const std::vector<double> v = fields.numbers(key, 6);
  return {v[0], v[1], v[2], v[3], v[4], v[5]};
}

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
          {"final_hold_time", o.final_hold_time}};
}

ScheduleOptions schedule_from(const JsonFields& f) {
  ScheduleOptions o;
  o.speed = f.number("speed");
  o.ramp_time = f.number("ramp_time");
  o.corner_angle_deg = f.number("corner_angle_deg");
  o.approach_gap = f.number("approach_gap");
  o.lift_distance = f.number("lift_distance");
  o.unload_time = f.number("unload_time");
  o.lift_time = f.number("lift_time");
  o.travel_speed = f.number("travel_speed");
  o.min_travel_time = f.number("min_travel_time");
  o.approach_time = f.number("approach_time");
  o.press_time = f.number("press_time");
  o.hold_time = f.number("hold_time");
  o.final_hold_time = f.number("final_hold_time");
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

Segment segment_from(const JsonFields& f) {
  Segment s;
  s.index = f.integer("index");
  const std::string kind = f.string("kind");
  const auto parsed = segment_kind_from_string(kind);
  if (!parsed) f.fail("kind", "one of \"settle\", \"move\", \"regrasp\", \"hold\"");
  s.kind = *parsed;
  s.start_time = f.number("start_time");
  s.end_time = f.number("end_time");
  s.first_waypoint = f.integer("first_waypoint");
  s.last_waypoint = f.integer("last_waypoint");
  return s;
}

std::optional<FingerPhase> phase_from_string(std::string_view text) {
  for (FingerPhase phase : {FingerPhase::kAbsent, FingerPhase::kLift, FingerPhase::kTravel,
                            FingerPhase::kApproach, FingerPhase::kEngaged}) {
    if (text == to_string(phase)) return phase;
  }
  return std::nullopt;
}

json finger_to_json(const FingerSample& f) {
  json j = {
      {"phase", to_string(f.phase)},
      {"mode", f.mode ? json(to_string(*f.mode)) : json(nullptr)},
      {"center", compact_array({f.center.x(), f.center.y(), f.center.z()})},
      {"in_contact", f.in_contact},
      {"contact_fraction", compact(f.contact_fraction)},
      {"normal_force", compact(f.normal_force)},
      {"tangential_force", compact(f.tangential_force)},
      {"commanded_force", f.commanded_force ? json(compact(*f.commanded_force)) : json(nullptr)},
      {"slip", compact_array({f.slip.x(), f.slip.y()})}};
  return j;
}

FingerSample finger_from(const JsonFields& f) {
  FingerSample s;
  const auto phase = phase_from_string(f.string("phase"));
  if (!phase) f.fail("phase", "one of \"absent\", \"lift\", \"travel\", \"approach\", \"engaged\"");
  s.phase = *phase;
  if (const auto mode = f.string_or_null("mode")) {
    if (*mode == to_string(ControlMode::kPosition)) {
      s.mode = ControlMode::kPosition;
    } else if (*mode == to_string(ControlMode::kForce)) {
      s.mode = ControlMode::kForce;
    } else {
      f.fail("mode", "\"position\", \"force\" or null");
    }
  }
  const std::vector<double> c = f.numbers("center", 3);
  s.center = {c[0], c[1], c[2]};
  s.in_contact = f.boolean("in_contact");
  s.contact_fraction = f.number("contact_fraction");
  if (s.contact_fraction < 0.0 || s.contact_fraction > 1.0) {
    f.fail("contact_fraction", "a number in [0, 1]");
  }
  s.normal_force = f.number("normal_force");
  s.tangential_force = f.number("tangential_force");
  s.commanded_force = f.number_or_null("commanded_force");
  const std::vector<double> slip = f.numbers("slip", 2);
  s.slip = {slip[0], slip[1]};
  return s;
}

json sample_to_json(const TraceSample& s) {
  json fingers = json::array();
  for (const FingerSample& f : s.fingers) fingers.push_back(finger_to_json(f));
  return {{"time", s.time},
          {"segment", s.segment},
          {"planned", pose_to_json(s.planned)},
          {"simulated", pose_to_json(s.simulated)},
          {"fingers", std::move(fingers)}};
}

TraceSample sample_from(const JsonFields& f, int finger_count) {
  TraceSample s;
  s.time = f.number("time");
  s.segment = f.integer("segment");
  s.planned = pose_from(f, "planned");
  s.simulated = pose_from(f, "simulated");
  const std::vector<JsonFields> fingers = f.objects("fingers");
  if (static_cast<int>(fingers.size()) != finger_count) {
    f.fail("fingers",
           "one entry per finger slot (finger_count = " + std::to_string(finger_count) + ")");
  }
  for (const JsonFields& finger : fingers) s.fingers.push_back(finger_from(finger));
  return s;
}

}  // namespace

double Pose6::tilt() const {
  // For ZYX angles the object's z axis has world z component cos(pitch) cos(roll).
  return std::acos(std::clamp(std::cos(pitch) * std::cos(roll), -1.0, 1.0));
}

json trace_to_json(const Trace& trace) {
  json segments = json::array();
  for (const Segment& s : trace.segments) segments.push_back(segment_to_json(s));
  json samples = json::array();
  for (const TraceSample& s : trace.samples) samples.push_back(sample_to_json(s));
  json blow_up = nullptr;
  if (trace.blow_up) {
    blow_up = {{"time", trace.blow_up->time},
               {"segment", trace.blow_up->segment},
               {"reason", trace.blow_up->reason}};
  }
  return {{"format", kFormat},
          {"version", kVersion},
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
          {"stats",
           {{"sim_time_s", trace.stats.sim_time_s},
            {"wall_time_s", trace.stats.wall_time_s},
            {"ticks", trace.stats.ticks},
            {"speed", trace.stats.speed()}}},
          {"segments", std::move(segments)},
          {"samples", std::move(samples)}};
}

Trace parse_trace(const json& document, std::string_view source) {
  const JsonFields top(document, std::string(source));
  if (top.string("format") != kFormat) top.fail("format", "\"graspless-trace\"");
  if (top.integer("version") != kVersion) top.fail("version", "1");
  Trace trace;
  trace.time_step = top.number("time_step");
  if (!(trace.time_step > 0.0)) top.fail("time_step", "a positive number");
  trace.sample_rate = top.number("sample_rate");
  if (!(trace.sample_rate > 0.0)) top.fail("sample_rate", "a positive number");
  trace.solver_iterations = top.integer("solver_iterations");
  trace.contact_tolerance = top.number("contact_tolerance");
  trace.schedule = schedule_from(top.object("schedule"));
  trace.finger_count = top.integer("finger_count");
  if (trace.finger_count < 0) top.fail("finger_count", "a non-negative integer");
  trace.completed = top.boolean("completed");
  trace.stop_reason = top.string_or_null("stop_reason").value_or("");
  if (!top.raw("blow_up").is_null()) {
    const JsonFields b = top.object("blow_up");
    trace.blow_up = BlowUp{b.number("time"), b.integer("segment"), b.string("reason")};
  }
  const JsonFields stats = top.object("stats");
  trace.stats.sim_time_s = stats.number("sim_time_s");
  trace.stats.wall_time_s = stats.number("wall_time_s");
  trace.stats.ticks = static_cast<std::int64_t>(stats.number("ticks"));

  for (const JsonFields& s : top.objects("segments")) trace.segments.push_back(segment_from(s));
  for (std::size_t i = 0; i < trace.segments.size(); ++i) {
    if (trace.segments[i].index != static_cast<int>(i)) {
      top.fail("segments[" + std::to_string(i) + "].index", std::to_string(i));
    }
  }
  const auto segment_count = static_cast<int>(trace.segments.size());
  const std::vector<JsonFields> samples = top.objects("samples");
  trace.samples.reserve(samples.size());
  for (const JsonFields& s : samples) {
    TraceSample sample = sample_from(s, trace.finger_count);
    if (sample.segment < 0 || sample.segment >= segment_count) {
      s.fail("segment",
             "an index into \"segments\" (0 to " + std::to_string(segment_count - 1) + ")");
    }
    if (!trace.samples.empty() && !(sample.time > trace.samples.back().time)) {
      s.fail("time", "a time later than the previous sample's");
    }
    trace.samples.push_back(std::move(sample));
  }
  return trace;
}

Trace load_trace(const std::filesystem::path& path) {
  return parse_trace(read_json_file(path), path.string());
}

void save_trace(const Trace& trace, const std::filesystem::path& path) {
  write_file_atomically(path, trace_to_json(trace).dump() + "\n");
}

}  // namespace graspless::sim
