#include "graspless/validate/diagnosis.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>

#include "graspless/model/pose.hpp"

namespace graspless::validate {
namespace {

using motion::FingerSample;
using motion::SegmentKind;
using motion::TraceSample;

constexpr double kNearMiss = 1.2;         // value within 20 % of its threshold
constexpr double kRangeTolerance = 0.05;  // of the finger limit
constexpr double kImpactWindowS = 1.0;    // after a move starts
constexpr double kImpactFactor = 1.5;     // measured over predicted highest

const Check& first_failure(std::span<const Check> checks) {
  const Check* first = nullptr;
  for (const Check& c : checks) {
    if (c.passed) continue;
    const double t = c.first_time.value_or(c.time);
    if (!first || t < first->first_time.value_or(first->time)) first = &c;
  }
  assert(first != nullptr);
  return *first;
}

// The sample at or just after `time`.
const TraceSample& sample_at(const motion::Trace& trace, double time) {
  const auto it = std::lower_bound(trace.samples.begin(), trace.samples.end(), time - 1e-9,
                                   [](const TraceSample& s, double t) { return s.time < t; });
  return it == trace.samples.end() ? trace.samples.back() : *it;
}

double pose_gap(const Pose& a, const Pose& b) {
  return std::hypot(a.x - b.x, a.y - b.y) + std::abs(wrap_angle(a.theta - b.theta));
}

// The move waypoint whose step (from the waypoint before it) holds the planned pose at a time:
// the one the pose lies between, by the triangle inequality.
int waypoint_at(const Plan& plan, const motion::Segment& segment, const Pose& planned) {
  if (segment.kind != SegmentKind::kMove) return -1;
  int best = -1;
  double best_detour = std::numeric_limits<double>::infinity();
  for (int w = std::max(segment.first_waypoint, 1); w <= segment.last_waypoint; ++w) {
    const Pose& from = plan.path[static_cast<std::size_t>(w - 1)].pose;
    const Pose& to = plan.path[static_cast<std::size_t>(w)].pose;
    const double detour = pose_gap(from, planned) + pose_gap(planned, to) - pose_gap(from, to);
    if (detour < best_detour) {
      best_detour = detour;
      best = w;
    }
  }
  return best;
}

// The segment a failure belongs to: where it first went over, except for the final-pose checks,
// which are measured at the end but accumulate over the last move.
const motion::Segment& failure_segment(const motion::Schedule& schedule, const Check& check,
                                       int sampled_segment) {
  const auto& segments = schedule.segments();
  if (check.name.rfind("final_", 0) == 0) {
    for (auto it = segments.rbegin(); it != segments.rend(); ++it) {
      if (it->kind == SegmentKind::kMove) return *it;
    }
  }
  return segments[static_cast<std::size_t>(sampled_segment)];
}

std::optional<std::array<double, 2>> predicted_range(const Plan& plan, int waypoint, int slot) {
  if (waypoint < 0) return std::nullopt;
  const auto& fingers = plan.path[static_cast<std::size_t>(waypoint)].fingers;
  if (slot >= static_cast<int>(fingers.size())) return std::nullopt;
  return fingers[static_cast<std::size_t>(slot)].force_range;
}

// How far a measured force lies outside its predicted range (0 inside).
double outside(double force, const std::array<double, 2>& range) {
  return std::max({0.0, range[0] - force, force - range[1]});
}

// Whether the planned motion between two samples runs at least half the cruise speed. While a
// move speeds up from rest or slows to it, static floor friction leaves the finger forces free,
// so they are not compared with the sliding prediction.
bool cruising(const Plan& plan, const motion::Trace& trace, const TraceSample& a,
              const TraceSample& b) {
  const Eigen::Vector3d& w = plan.scene.planner.weights;
  const double dx = b.planned.x - a.planned.x;
  const double dy = b.planned.y - a.planned.y;
  const double dtheta = wrap_angle(b.planned.yaw - a.planned.yaw);
  const double d = std::sqrt(w.x() * dx * dx + w.y() * dy * dy + w.z() * dtheta * dtheta);
  return d >= 0.5 * trace.schedule.speed * (b.time - a.time);
}

// The first sample of `segment` up to `until` where an engaged finger's force leaves its
// predicted range by more than the tolerance.
struct Departure {
  double time = 0.0;
  int slot = -1;
  double measured = 0.0;
  std::array<double, 2> range{};
};

std::optional<Departure> first_departure(const Plan& plan, const motion::Trace& trace,
                                         const motion::Schedule& schedule,
                                         const motion::Segment& segment, double until) {
  const double tolerance = kRangeTolerance * plan.scene.fingers.max_normal_force;
  const TraceSample* previous = nullptr;
  for (const TraceSample& s : trace.samples) {
    const TraceSample* before = previous;
    previous = &s;
    if (s.segment != segment.index || s.time <= segment.start_time || !before) continue;
    if (s.time > until + 1e-9) break;
    if (!cruising(plan, trace, *before, s)) continue;
    const int waypoint = waypoint_at(plan, segment, schedule.planned_pose(s.time));
    for (std::size_t slot = 0; slot < s.fingers.size(); ++slot) {
      const FingerSample& f = s.fingers[slot];
      if (f.phase != motion::FingerPhase::kEngaged) continue;
      const auto range = predicted_range(plan, waypoint, static_cast<int>(slot));
      if (range && outside(f.normal_force, *range) > tolerance) {
        return Departure{s.time, static_cast<int>(slot), f.normal_force, *range};
      }
    }
  }
  return std::nullopt;
}

// A finger that struck the object right after a move began: far over its predicted highest.
std::optional<Departure> impact(const Plan& plan, const motion::Trace& trace,
                                const motion::Schedule& schedule, const motion::Segment& segment) {
  for (const TraceSample& s : trace.samples) {
    if (s.segment != segment.index || s.time <= segment.start_time) continue;
    if (s.time > segment.start_time + kImpactWindowS) break;
    const int waypoint = waypoint_at(plan, segment, schedule.planned_pose(s.time));
    for (std::size_t slot = 0; slot < s.fingers.size(); ++slot) {
      const auto range = predicted_range(plan, waypoint, static_cast<int>(slot));
      const double high = range ? (*range)[1] : plan.scene.fingers.max_normal_force;
      if (s.fingers[slot].normal_force > kImpactFactor * std::max(high, 1.0)) {
        return Departure{s.time, static_cast<int>(slot), s.fingers[slot].normal_force,
                         range.value_or(std::array<double, 2>{0.0, high})};
      }
    }
  }
  return std::nullopt;
}

// An engaged finger whose force at the failure lies outside its predicted range: found there
// when the failure comes while the move speeds up or slows down, where first_departure does not
// look.
std::optional<Departure> off_range_at_failure(const Plan& plan, const Diagnosis& diagnosis) {
  const double tolerance = kRangeTolerance * plan.scene.fingers.max_normal_force;
  for (std::size_t slot = 0; slot < diagnosis.fingers.size(); ++slot) {
    const FingerAtFailure& f = diagnosis.fingers[slot];
    if (f.phase != motion::to_string(motion::FingerPhase::kEngaged) || !f.predicted_range) continue;
    if (outside(f.measured_normal_force, *f.predicted_range) > tolerance) {
      return Departure{diagnosis.time, static_cast<int>(slot), f.measured_normal_force,
                       *f.predicted_range};
    }
  }
  return std::nullopt;
}

std::string describe(const char* format, const Departure& d) {
  char text[320];
  std::snprintf(text, sizeof text, format, d.slot, d.measured, d.range[0], d.range[1], d.time);
  return text;
}

void classify(const Plan& plan, const motion::Trace& trace, const motion::Schedule& schedule,
              const Check& check, Diagnosis& diagnosis) {
  const motion::Segment& segment = failure_segment(schedule, check, diagnosis.segment);
  if (trace.blow_up && trace.blow_up->reason.find("jammed") != std::string::npos) {
    diagnosis.classification = FailureClass::kExecution;
    diagnosis.evidence = "the replay stopped: " + trace.blow_up->reason;
    return;
  }
  if (segment.kind != SegmentKind::kMove) {
    diagnosis.classification = FailureClass::kExecution;
    diagnosis.evidence = std::string("it failed during a ") + motion::to_string(segment.kind) +
                         " segment, where no step check applies";
    return;
  }
  if (const auto hit = impact(plan, trace, schedule, segment)) {
    diagnosis.classification = FailureClass::kExecution;
    diagnosis.evidence = describe(
        "finger %d struck with %.3g N against a predicted [%.3g, %.3g] N at t = %.2f s, right "
        "after the move began",
        *hit);
    return;
  }
  const auto departure =
      first_departure(plan, trace, schedule, segment, std::min(diagnosis.time, segment.end_time));
  const bool near_miss = std::isfinite(check.value) && check.threshold > 0.0 &&
                         check.value <= kNearMiss * check.threshold;
  if (!departure && near_miss) {
    diagnosis.classification = FailureClass::kThreshold;
    char text[200];
    std::snprintf(text, sizeof text,
                  "%s = %.4g is within 20 %% of its threshold %.4g and the finger forces stayed "
                  "within their predicted ranges",
                  check.name.c_str(), check.value, check.threshold);
    diagnosis.evidence = text;
    return;
  }
  diagnosis.classification = FailureClass::kModel;
  if (departure) {
    diagnosis.evidence = describe(
        "finger %d measured %.3g N outside the predicted [%.3g, %.3g] N from t = %.2f s on",
        *departure);
    return;
  }
  if (const auto at_failure = off_range_at_failure(plan, diagnosis)) {
    diagnosis.evidence = describe(
        "finger %d measured %.3g N against the predicted [%.3g, %.3g] N when it failed "
        "(t = %.2f s), below the move's cruise speed, where the forces are not compared with the "
        "sliding prediction",
        *at_failure);
    return;
  }
  diagnosis.evidence =
      "the finger forces stayed within their predicted ranges but the object did not follow the "
      "planned motion";
}

}  // namespace

const char* to_string(FailureClass failure) {
  switch (failure) {
    case FailureClass::kModel:
      return "model";
    case FailureClass::kExecution:
      return "execution";
    case FailureClass::kThreshold:
      return "threshold";
  }
  return "?";
}

std::optional<FailureClass> failure_class_from_string(std::string_view text) {
  for (FailureClass c :
       {FailureClass::kModel, FailureClass::kExecution, FailureClass::kThreshold}) {
    if (text == to_string(c)) return c;
  }
  return std::nullopt;
}

Diagnosis diagnose(const Plan& plan, const motion::Trace& trace, const motion::Schedule& schedule,
                   std::span<const Check> checks) {
  const Check& check = first_failure(checks);
  Diagnosis diagnosis;
  diagnosis.check = check.name;
  diagnosis.time = check.first_time.value_or(check.time);
  const TraceSample& sample = sample_at(trace, diagnosis.time);
  diagnosis.segment =
      std::clamp(sample.segment, 0, static_cast<int>(schedule.segments().size()) - 1);
  const motion::Segment& segment = schedule.segments()[static_cast<std::size_t>(diagnosis.segment)];
  diagnosis.segment_kind = motion::to_string(segment.kind);
  diagnosis.waypoint = waypoint_at(plan, segment, schedule.planned_pose(sample.time));
  for (std::size_t slot = 0; slot < sample.fingers.size(); ++slot) {
    const FingerSample& f = sample.fingers[slot];
    FingerAtFailure finger;
    finger.phase = motion::to_string(f.phase);
    finger.mode = f.mode;
    finger.in_contact = f.in_contact;
    finger.measured_normal_force = f.normal_force;
    finger.commanded_force = f.commanded_force;
    finger.predicted_range = predicted_range(plan, diagnosis.waypoint, static_cast<int>(slot));
    diagnosis.fingers.push_back(finger);
  }
  classify(plan, trace, schedule, check, diagnosis);
  return diagnosis;
}

nlohmann::json diagnosis_to_json(const Diagnosis& d) {
  nlohmann::json fingers = nlohmann::json::array();
  for (const FingerAtFailure& f : d.fingers) {
    nlohmann::json finger = {{"phase", f.phase},
                             {"mode", f.mode ? nlohmann::json(to_string(*f.mode)) : nullptr},
                             {"in_contact", f.in_contact},
                             {"measured_normal_force", f.measured_normal_force}};
    finger["commanded_force"] = f.commanded_force ? nlohmann::json(*f.commanded_force) : nullptr;
    finger["predicted_range"] =
        f.predicted_range ? nlohmann::json{(*f.predicted_range)[0], (*f.predicted_range)[1]}
                          : nlohmann::json(nullptr);
    fingers.push_back(finger);
  }
  return {{"check", d.check},
          {"time", d.time},
          {"segment", d.segment},
          {"segment_kind", d.segment_kind},
          {"waypoint", d.waypoint},
          {"fingers", fingers},
          {"classification", to_string(d.classification)},
          {"evidence", d.evidence}};
}

Diagnosis parse_diagnosis(const JsonNode& node) {
  node.require_object({"check", "time", "segment", "segment_kind", "waypoint", "fingers",
                       "classification", "evidence"});
  Diagnosis d;
  d.check = node.child("check").string();
  d.time = node.child("time").number();
  d.segment = static_cast<int>(node.child("segment").integer(0, INT32_MAX));
  d.segment_kind = node.child("segment_kind").string();
  d.waypoint = static_cast<int>(node.child("waypoint").integer(-1, INT32_MAX));
  const JsonNode classification = node.child("classification");
  const auto parsed =
      failure_class_from_string(classification.one_of({"model", "execution", "threshold"}));
  d.classification = *parsed;
  d.evidence = node.child("evidence").string();
  const JsonNode fingers = node.child("fingers");
  for (std::size_t i = 0; i < fingers.array_size(); ++i) {
    const JsonNode f = fingers.element(i);
    f.require_object({"phase", "mode", "in_contact", "measured_normal_force", "commanded_force",
                      "predicted_range"});
    FingerAtFailure finger;
    finger.phase = f.child("phase").string();
    if (!f.child("mode").raw().is_null()) {
      finger.mode = f.child("mode").one_of({"position", "force"}) == "force"
                        ? ControlMode::kForce
                        : ControlMode::kPosition;
    }
    finger.in_contact = f.child("in_contact").boolean();
    finger.measured_normal_force = f.child("measured_normal_force").number();
    if (!f.child("commanded_force").raw().is_null()) {
      finger.commanded_force = f.child("commanded_force").number();
    }
    if (!f.child("predicted_range").raw().is_null()) {
      const auto bounds = f.child("predicted_range").numbers(2);
      finger.predicted_range = std::array<double, 2>{bounds[0], bounds[1]};
    }
    d.fingers.push_back(finger);
  }
  return d;
}

}  // namespace graspless::validate
