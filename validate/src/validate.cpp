#include "graspless/validate/validate.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

#include "graspless/model/json_reader.hpp"
#include "graspless/model/scene.hpp"
#include "graspless/motion/schedule.hpp"
#include "graspless/validate/diagnosis.hpp"

namespace graspless::validate {

using motion::FingerSample;
using motion::Segment;
using motion::SegmentKind;
using motion::Trace;
using motion::TraceSample;

namespace {

constexpr double kDegrees = 180.0 / kPi;

// The largest value seen and where it was seen, and where it first went over `limit`.
struct Worst {
  double value = 0.0;
  int segment = 0;
  double time = 0.0;
  double limit = std::numeric_limits<double>::infinity();
  std::optional<double> first_time;
  int first_segment = 0;

  void offer(double candidate, int at_segment, double at_time) {
    if (!first_time && !(candidate <= limit)) {
      first_time = at_time;
      first_segment = at_segment;
    }
    if (candidate > value) {
      value = candidate;
      segment = at_segment;
      time = at_time;
    }
  }
};

// A Worst that also records where the value first went over `limit`.
Worst watching(double limit) {
  Worst worst;
  worst.limit = limit;
  return worst;
}

class Validator {
 public:
  Validator(const Plan& plan, const Trace& trace, const Thresholds& thresholds)
      : plan_(plan), trace_(trace), thresholds_(thresholds), schedule_(plan, trace.schedule) {}

  Validation run();

 private:
  void require_matching_trace() const;
  void require_well_formed_samples() const;
  void check_trace_coverage();
  void check_trace_physics();
  void check_pose_tracking();
  void check_final_pose();
  void check_fingers();
  void check_move_segments();
  void check_replay_health();
  void add_check(const std::string& name, const Worst& worst, double threshold);
  double sample_period() const { return 1.0 / trace_.sample_rate; }

  const Plan& plan_;
  const Trace& trace_;
  const Thresholds& thresholds_;
  motion::Schedule schedule_;
  Validation result_;
};

void Validator::require_matching_trace() const {
  const std::string what = "trace does not belong to the plan: ";
  if (trace_.samples.empty()) throw InputError("trace: \"samples\" is empty; nothing to validate");
  if (trace_.finger_count != schedule_.slot_count()) {
    throw InputError(what + "\"finger_count\" is " + std::to_string(trace_.finger_count) +
                     ", the plan has " + std::to_string(schedule_.slot_count()) + " finger slots");
  }
  const std::vector<Segment>& planned = schedule_.segments();
  if (trace_.segments.size() != planned.size()) {
    throw InputError(what + "\"segments\" has " + std::to_string(trace_.segments.size()) +
                     " entries, the plan gives " + std::to_string(planned.size()));
  }
  for (std::size_t i = 0; i < planned.size(); ++i) {
    const Segment& a = trace_.segments[i];
    const Segment& b = planned[i];
    const double tolerance = 1e-6 * std::max(1.0, b.end_time);
    if (a.kind != b.kind || a.first_waypoint != b.first_waypoint ||
        a.last_waypoint != b.last_waypoint || std::abs(a.start_time - b.start_time) > tolerance ||
        std::abs(a.end_time - b.end_time) > tolerance) {
      throw InputError(what + "\"segments[" + std::to_string(i) + "]\" is a " + to_string(a.kind) +
                       " over waypoints " + std::to_string(a.first_waypoint) + "-" +
                       std::to_string(a.last_waypoint) + ", the plan gives a " + to_string(b.kind) +
                       " over " + std::to_string(b.first_waypoint) + "-" +
                       std::to_string(b.last_waypoint));
    }
  }
}

void Validator::add_check(const std::string& name, const Worst& worst, double threshold) {
  Check check;
  check.name = name;
  check.value = worst.value;
  check.threshold = threshold;
  check.passed = std::isfinite(worst.value) && worst.value <= threshold;
  check.segment = worst.segment;
  check.time = worst.time;
  if (!check.passed) {
    // Where it first went over: the worst sample when the limit was not watched.
    check.first_time = worst.first_time.value_or(worst.time);
    check.first_segment = worst.first_time ? worst.first_segment : worst.segment;
  }
  result_.checks.push_back(check);
}

void Validator::check_pose_tracking() {
  Worst position = watching(thresholds_.max_position_error);
  Worst heading = watching(thresholds_.max_heading_error_deg);
  Worst tilt = watching(thresholds_.max_tilt_deg);
  Worst roll, pitch;
  Worst lift = watching(thresholds_.max_lift);
  for (const TraceSample& s : trace_.samples) {
    const Pose planned = schedule_.planned_pose(s.time);
    const double dx = s.simulated.x - planned.x;
    const double dy = s.simulated.y - planned.y;
    position.offer(std::hypot(dx, dy), s.segment, s.time);
    heading.offer(std::abs(wrap_angle(s.simulated.yaw - planned.theta)) * kDegrees, s.segment,
                  s.time);
    tilt.offer(s.simulated.tilt() * kDegrees, s.segment, s.time);
    roll.offer(std::abs(s.simulated.roll) * kDegrees, s.segment, s.time);
    pitch.offer(std::abs(s.simulated.pitch) * kDegrees, s.segment, s.time);
    lift.offer(s.simulated.z, s.segment, s.time);
  }
  result_.metrics[Metric::kMaxPositionError] = position.value;
  result_.metrics[Metric::kMaxHeadingErrorDeg] = heading.value;
  result_.metrics[Metric::kMaxTiltDeg] = tilt.value;
  result_.metrics[Metric::kMaxRollDeg] = roll.value;
  result_.metrics[Metric::kMaxPitchDeg] = pitch.value;
  result_.metrics[Metric::kMaxLift] = lift.value;
  add_check("max_position_error", position, thresholds_.max_position_error);
  add_check("max_heading_error_deg", heading, thresholds_.max_heading_error_deg);
  add_check("max_tilt_deg", tilt, thresholds_.max_tilt_deg);
  add_check("max_lift", lift, thresholds_.max_lift);
}

void Validator::check_final_pose() {
  const TraceSample& last = trace_.samples.back();
  const Pose& goal = plan_.path.back().pose;
  Worst position, heading;
  position.offer(std::hypot(last.simulated.x - goal.x, last.simulated.y - goal.y), last.segment,
                 last.time);
  heading.offer(std::abs(wrap_angle(last.simulated.yaw - goal.theta)) * kDegrees, last.segment,
                last.time);
  // offer() keeps only values above zero; a perfect final pose still names its place.
  position.segment = heading.segment = last.segment;
  position.time = heading.time = last.time;
  result_.metrics[Metric::kFinalPositionError] = position.value;
  result_.metrics[Metric::kFinalHeadingErrorDeg] = heading.value;
  add_check("final_position_error", position, thresholds_.final_position_error);
  add_check("final_heading_error_deg", heading, thresholds_.final_heading_error_deg);
}

void Validator::check_fingers() {
  const double max_force = plan_.scene.fingers.max_normal_force;
  const double mu = plan_.scene.friction.object_finger;
  const double small_force = kSmallForceShare * max_force;
  Worst slip = watching(thresholds_.max_slip);
  Worst friction_use, force_finger_force;
  Worst position_force = watching(thresholds_.position_force_factor * max_force);
  for (const TraceSample& s : trace_.samples) {
    for (const FingerSample& f : s.fingers) {
      slip.offer(f.slip.norm(), s.segment, s.time);
      if (f.normal_force > small_force && mu > 0.0) {
        friction_use.offer(f.tangential_force / (mu * f.normal_force), s.segment, s.time);
      }
      if (f.mode == ControlMode::kPosition) {
        position_force.offer(f.normal_force, s.segment, s.time);
      } else if (f.mode == ControlMode::kForce) {
        force_finger_force.offer(f.normal_force, s.segment, s.time);
      }
    }
  }
  result_.metrics[Metric::kMaxSlip] = slip.value;
  result_.metrics[Metric::kMaxFrictionUse] = friction_use.value;
  result_.metrics[Metric::kMaxPositionFingerForce] = position_force.value;
  result_.metrics[Metric::kMaxForceFingerForce] = force_finger_force.value;
  add_check("max_slip", slip, thresholds_.max_slip);
  add_check("max_position_finger_force", position_force,
            thresholds_.position_force_factor * max_force);
}

void Validator::check_move_segments() {
  const double floor = kSmallForceShare * plan_.scene.fingers.max_normal_force;
  Worst worst_loss, worst_tracking;
  for (const Segment& segment : schedule_.segments()) {
    if (segment.kind != SegmentKind::kMove) continue;
    for (int slot = 0; slot < schedule_.slot_count(); ++slot) {
      const auto finger = schedule_.move_finger(segment.index, slot);
      if (!finger) continue;
      const bool force_controlled = finger->control.mode == ControlMode::kForce;
      Worst loss, tracking;
      loss.segment = tracking.segment = segment.index;
      loss.time = tracking.time = segment.start_time;
      bool loss_started = false;
      double squared_error = 0.0;
      double squared_command = 0.0;
      int samples = 0;
      double worst_error = -1.0;
      for (const TraceSample& s : trace_.samples) {
        if (s.segment != segment.index || s.time <= segment.start_time) continue;
        const FingerSample& f = s.fingers[static_cast<std::size_t>(slot)];
        loss.value += (1.0 - f.contact_fraction) * sample_period();
        if (f.contact_fraction < 1.0 && !loss_started) {
          loss_started = true;
          loss.time = s.time;
        }
        if (!loss.first_time && loss.value > thresholds_.max_contact_loss_s) {
          loss.first_time = s.time;
          loss.first_segment = segment.index;
        }
        if (!force_controlled) continue;
        const double command = schedule_.finger_target(slot, s.time).normal_force;
        const double error = f.normal_force - command;
        squared_error += error * error;
        squared_command += command * command;
        ++samples;
        if (std::abs(error) > worst_error) {
          worst_error = std::abs(error);
          tracking.time = s.time;
        }
      }
      const std::string suffix = "_finger_" + std::to_string(slot);
      add_check("contact_loss_s" + suffix, loss, thresholds_.max_contact_loss_s);
      worst_loss.offer(loss.value, loss.segment, loss.time);
      if (force_controlled && samples > 0) {
        const double rms_command = std::sqrt(squared_command / samples);
        tracking.value = std::sqrt(squared_error / samples) / std::max(rms_command, floor);
        add_check("force_tracking_rms" + suffix, tracking, thresholds_.max_force_tracking_rms);
        worst_tracking.offer(tracking.value, tracking.segment, tracking.time);
      }
    }
  }
  result_.metrics[Metric::kMaxContactLossS] = worst_loss.value;
  result_.metrics[Metric::kMaxForceTrackingRms] = worst_tracking.value;
}

void Validator::check_replay_health() {
  Worst blow_up;
  if (trace_.blow_up) {
    blow_up.value = 1.0;
    blow_up.segment = trace_.blow_up->segment;
    blow_up.time = trace_.blow_up->time;
  }
  Worst incomplete;
  if (!trace_.completed) {
    incomplete.value = 1.0;
    incomplete.segment = trace_.samples.back().segment;
    incomplete.time = trace_.stats.sim_time_s;
  }
  result_.metrics[Metric::kBlowUp] = blow_up.value;
  result_.metrics[Metric::kReplayIncomplete] = incomplete.value;
  result_.metrics[Metric::kSimTimeS] = trace_.stats.sim_time_s;
  result_.metrics[Metric::kReplaySpeed] = trace_.stats.speed();
  add_check("blow_up", blow_up, 0.0);
  add_check("replay_incomplete", incomplete, 0.0);
}

// The samples must be what a replay of this plan writes: one per sample period from time zero, each
// labelled with the segment running at its time. Anything else is a malformed trace (edited, cut
// and pasted, or from another program), and no verdict can be drawn from it.
void Validator::require_well_formed_samples() const {
  const std::string what = "trace: malformed samples: ";
  const double period = sample_period();
  const double ticks_per_sample = period / trace_.time_step;
  if (std::abs(ticks_per_sample - std::round(ticks_per_sample)) > 1e-6 * ticks_per_sample ||
      std::round(ticks_per_sample) < 1.0) {
    throw InputError(what + "\"sample_rate\" " + std::to_string(trace_.sample_rate) +
                     " is not a whole number of time steps of " + std::to_string(trace_.time_step) +
                     " s");
  }
  const double tolerance = 1e-6 * std::max(1.0, schedule_.duration());
  if (std::abs(trace_.samples.front().time) > tolerance) {
    throw InputError(what + "the first sample is at t = " +
                     std::to_string(trace_.samples.front().time) + " s, not at 0");
  }
  for (std::size_t i = 0; i < trace_.samples.size(); ++i) {
    const TraceSample& s = trace_.samples[i];
    const std::string where =
        "samples[" + std::to_string(i) + "] (t = " + std::to_string(s.time) + " s): ";
    if (s.time > schedule_.duration() + trace_.time_step + tolerance) {
      throw InputError(what + where + "later than the end of the plan's replay at " +
                       std::to_string(schedule_.duration()) + " s");
    }
    if (i > 0 && s.time - trace_.samples[i - 1].time > period + tolerance) {
      throw InputError(what + where + "follows the previous sample after " +
                       std::to_string(s.time - trace_.samples[i - 1].time) +
                       " s, more than the sample period " + std::to_string(period) + " s");
    }
    if (s.segment != schedule_.segment_at(s.time)) {
      throw InputError(what + where + "labelled segment " + std::to_string(s.segment) +
                       ", but the plan runs segment " +
                       std::to_string(schedule_.segment_at(s.time)) + " then");
    }
  }
}

// A trace that stops before the plan's replay ends (cut, or stopped early) has not shown that the
// rest of the plan works: the uncovered time is a failed check.
void Validator::check_trace_coverage() {
  const TraceSample& last = trace_.samples.back();
  Worst uncovered;
  uncovered.offer(schedule_.duration() - last.time, last.segment, last.time);
  uncovered.segment = last.segment;
  uncovered.time = last.time;
  int segments_without_samples = 0;
  for (const Segment& segment : schedule_.segments()) {
    // Only a segment at least a sample period long must hold a sample time.
    if (segment.duration() < sample_period()) continue;
    const bool sampled =
        std::any_of(trace_.samples.begin(), trace_.samples.end(),
                    [&](const TraceSample& s) { return s.segment == segment.index; });
    if (!sampled) ++segments_without_samples;
  }
  result_.metrics[Metric::kTraceUncoveredS] = uncovered.value;
  result_.metrics[Metric::kSegmentsWithoutSamples] = segments_without_samples;
  add_check("trace_uncovered_s", uncovered, sample_period());
  Worst missing;
  missing.offer(segments_without_samples, last.segment, last.time);
  add_check("segments_without_samples", missing, 0.0);
}

// What no replay of the plan can record: contact forces below zero, or a finger working in another
// control mode than the plan gives it.
void Validator::check_trace_physics() {
  Worst negative_force, wrong_mode;
  int mismatches = 0;
  for (const TraceSample& s : trace_.samples) {
    for (std::size_t slot = 0; slot < s.fingers.size(); ++slot) {
      const FingerSample& f = s.fingers[slot];
      negative_force.offer(std::max(-f.normal_force, -f.tangential_force), s.segment, s.time);
      if (f.commanded_force) negative_force.offer(-*f.commanded_force, s.segment, s.time);
      const motion::FingerTarget target = schedule_.finger_target(static_cast<int>(slot), s.time);
      std::optional<ControlMode> planned_mode;
      if (target.finger) planned_mode = target.finger->control.mode;
      // The value is the count; the place is the first mismatch's, the one a reader needs.
      if (f.mode != planned_mode && ++mismatches == 1) wrong_mode.offer(1.0, s.segment, s.time);
    }
  }
  result_.metrics[Metric::kMaxNegativeForce] = negative_force.value;
  result_.metrics[Metric::kModeMismatches] = mismatches;
  add_check("max_negative_force", negative_force, 0.0);
  wrong_mode.value = mismatches;
  add_check("mode_mismatches", wrong_mode, 0.0);
  Worst unchecked;
  if (trace_.unchecked) unchecked.offer(1.0, 0, 0.0);
  result_.metrics[Metric::kPlanUnchecked] = unchecked.value;
  add_check("plan_unchecked", unchecked, 0.0);
}

Validation Validator::run() {
  require_matching_trace();
  require_well_formed_samples();
  check_trace_coverage();
  check_trace_physics();
  check_replay_health();
  check_final_pose();
  check_pose_tracking();
  check_fingers();
  check_move_segments();
  result_.passed = std::all_of(result_.checks.begin(), result_.checks.end(),
                               [](const Check& c) { return c.passed; });
  if (!result_.passed) result_.diagnosis = diagnose(plan_, trace_, schedule_, result_.checks);
  return result_;
}

}  // namespace

std::vector<Check> Validation::failed_checks() const {
  std::vector<Check> failed;
  for (const Check& c : checks) {
    if (!c.passed) failed.push_back(c);
  }
  return failed;
}

namespace {

// Returns the plan's digest.
std::string require_digest_of(const Plan& plan, const Trace& trace) {
  std::string digest = plan_digest(plan);
  if (trace.plan_digest != digest) {
    throw InputError(
        "trace does not belong to the plan: the trace was replayed from the plan " +
        (trace.plan_digest.empty() ? std::string("(none recorded)") : trace.plan_digest) +
        ", this plan's digest is " + digest +
        " (replay this plan with `graspless replay` to get its trace)");
  }
  return digest;
}

Validation validated(const Plan& plan, const Trace& trace, const Thresholds& thresholds,
                     const std::function<std::string()>& trace_digest) {
  std::string digest = require_digest_of(plan, trace);
  Validator validator(plan, trace, thresholds);
  Validation validation = validator.run();
  validation.plan_digest = std::move(digest);
  validation.trace_digest = trace_digest();
  assert(validation.trace_digest == motion::trace_digest(trace));
  return validation;
}

}  // namespace

void require_trace_of_plan(const Plan& plan, const Trace& trace) { require_digest_of(plan, trace); }

Validation validate_trace(const Plan& plan, const Trace& trace, const Thresholds& thresholds) {
  return validated(plan, trace, thresholds, [&trace] { return motion::trace_digest(trace); });
}

Validation validate_trace(const Plan& plan, const Trace& trace,
                          const std::function<std::string()>& trace_digest,
                          const Thresholds& thresholds) {
  return validated(plan, trace, thresholds, trace_digest);
}

std::string describe_failures(const Validation& validation) {
  std::string text;
  for (const Check& c : validation.failed_checks()) {
    char line[256];
    std::snprintf(line, sizeof line, "%s = %.6g > %.6g (segment %d, t = %.2f s)\n", c.name.c_str(),
                  c.value, c.threshold, c.segment, c.time);
    text += line;
  }
  return text;
}

}  // namespace graspless::validate
