#include "graspless/motion/schedule.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "graspless/model/scene.hpp"
#include "schedule_parts.hpp"

namespace graspless::motion {

double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

namespace {

// Integral of the smoothstep from 0 to x (x in [0, 1]).
double smoothstep_integral(double x) { return x * x * x - x * x * x * x / 2; }

double progress(double t, double start, double duration) {
  return duration > 0.0 ? smoothstep((t - start) / duration) : 1.0;
}

}  // namespace

MotionProfile::MotionProfile(double length, double speed, double ramp_time)
    : length_(std::max(length, 0.0)) {
  if (length_ == 0.0) return;
  if (length_ >= speed * ramp_time) {
    peak_speed_ = speed;
    ramp_ = ramp_time;
    duration_ = length_ / speed + ramp_time;
  } else {
    // Same peak acceleration (1.5 speed / ramp_time) as the full profile, no cruise.
    ramp_ = std::sqrt(length_ * ramp_time / speed);
    peak_speed_ = length_ / ramp_;
    duration_ = 2 * ramp_;
  }
}

double MotionProfile::distance_at(double t) const {
  if (t <= 0.0 || duration_ == 0.0) return 0.0;
  if (t >= duration_) return length_;
  if (t < ramp_) return peak_speed_ * ramp_ * smoothstep_integral(t / ramp_);
  if (t > duration_ - ramp_) {
    return length_ - peak_speed_ * ramp_ * smoothstep_integral((duration_ - t) / ramp_);
  }
  return peak_speed_ * (ramp_ / 2 + (t - ramp_));
}

const char* to_string(SegmentKind kind) {
  switch (kind) {
    case SegmentKind::kSettle:
      return "settle";
    case SegmentKind::kMove:
      return "move";
    case SegmentKind::kRegrasp:
      return "regrasp";
    case SegmentKind::kHold:
      return "hold";
  }
  return "?";
}

std::optional<SegmentKind> segment_kind_from_string(std::string_view text) {
  for (SegmentKind kind :
       {SegmentKind::kSettle, SegmentKind::kMove, SegmentKind::kRegrasp, SegmentKind::kHold}) {
    if (text == to_string(kind)) return kind;
  }
  return std::nullopt;
}

const char* to_string(FingerPhase phase) {
  switch (phase) {
    case FingerPhase::kAbsent:
      return "absent";
    case FingerPhase::kLift:
      return "lift";
    case FingerPhase::kTravel:
      return "travel";
    case FingerPhase::kApproach:
      return "approach";
    case FingerPhase::kEngaged:
      return "engaged";
  }
  return "?";
}

Schedule::Schedule(const Plan& plan, const ScheduleOptions& options)
    : options_(options),
      body_(plan.scene.object),
      finger_radius_(plan.scene.fingers.radius),
      weights_(plan.scene.planner.weights),
      ramp_time_(std::max(options.ramp_time, 1.5 * options.speed * plan.scene.object.mass /
                                                 plan.scene.planner.z_min)) {
  if (!(options_.speed > 0.0) || !(options_.ramp_time >= 0.0) || !(options_.travel_speed > 0.0) ||
      !(options_.corner_angle_deg >= 0.0)) {
    throw InputError(
        "replay options: speed and travel_speed must be positive, ramp_time and "
        "corner_angle_deg >= 0");
  }
  build(plan);
}

Schedule::~Schedule() = default;
Schedule::Schedule(const Schedule&) = default;
Schedule::Schedule(Schedule&&) noexcept = default;
Schedule& Schedule::operator=(const Schedule&) = default;
Schedule& Schedule::operator=(Schedule&&) noexcept = default;

Eigen::Vector3d Schedule::sphere_center_world(const Pose& pose, const PlannedFinger& finger,
                                              double gap) const {
  const Face& face = body_.face(finger.location.face);
  const Eigen::Vector3d in_object =
      body_.sphere_center(finger.location, finger_radius_) + gap * face.normal;
  return to_world(pose, in_object);
}

double Schedule::duration() const { return segments_.back().end_time; }

int Schedule::segment_at(double t) const {
  // The first segment that has not ended yet; zero-length segments are never "running".
  for (const Segment& segment : segments_) {
    if (t < segment.end_time) return segment.index;
  }
  return segments_.back().index;
}

Pose Schedule::move_pose(const Motion& motion, double local_time) const {
  const double s = motion.distance_at(local_time);
  const auto it = std::upper_bound(motion.distance.begin(), motion.distance.end(), s);
  if (it == motion.distance.end()) return motion.poses.back();
  const auto k =
      static_cast<std::size_t>(std::max<std::ptrdiff_t>(it - motion.distance.begin(), 1));
  const double length = motion.distance[k] - motion.distance[k - 1];
  const double f = length > 0.0 ? (s - motion.distance[k - 1]) / length : 1.0;
  const Pose& a = motion.poses[k - 1];
  const Pose& b = motion.poses[k];
  return {a.x + f * (b.x - a.x), a.y + f * (b.y - a.y),
          wrap_angle(motion.theta[k - 1] + f * (motion.theta[k] - motion.theta[k - 1]))};
}

Pose Schedule::planned_pose(double t) const {
  const Segment& segment = segments_[static_cast<std::size_t>(segment_at(t))];
  const int detail = detail_index_[static_cast<std::size_t>(segment.index)];
  if (segment.kind == SegmentKind::kMove) {
    return move_pose(motions_[static_cast<std::size_t>(detail)], t - segment.start_time);
  }
  return transitions_[static_cast<std::size_t>(detail)].pose;
}

namespace {

// Commanded force at path distance s: each step's command holds at the step's middle and the
// command varies linearly between middles, so it never jumps along a move.
double interpolated_force(const std::vector<double>& distance, const std::vector<double>& force,
                          double s) {
  const std::size_t steps = force.size();
  if (steps == 0) return 0.0;
  auto middle = [&](std::size_t k) { return (distance[k] + distance[k + 1]) / 2; };
  if (s <= middle(0)) return force.front();
  for (std::size_t k = 0; k + 1 < steps; ++k) {
    const double a = middle(k);
    const double b = middle(k + 1);
    if (s < b)
      return b > a ? force[k] + (s - a) / (b - a) * (force[k + 1] - force[k]) : force[k + 1];
  }
  return force.back();
}

}  // namespace

FingerTarget Schedule::engaged_target(const Pose& pose, const PlannedFinger& finger,
                                      double force) const {
  FingerTarget target;
  target.phase = FingerPhase::kEngaged;
  target.finger = finger;
  target.center = sphere_center_world(pose, finger, 0.0);
  target.normal_force = finger.control.mode == ControlMode::kForce ? force : 0.0;
  return target;
}

namespace {

FingerTarget absent_target(const Eigen::Vector3d& where) {
  FingerTarget target;
  target.phase = FingerPhase::kAbsent;
  target.center = where;
  return target;
}

}  // namespace

FingerTarget Schedule::transition_target(const Transition& tr, int slot, double tau) const {
  const auto s = static_cast<std::size_t>(slot);
  const auto& before = tr.from[s];
  const auto& after = tr.to[s];
  const double unload = 1.0 - progress(tau, 0.0, tr.unload_end);
  const double press = progress(tau, tr.approach_end, tr.press_end - tr.approach_end);
  // A finger that stays put unloads under its old control and presses again under the new one.
  if (!tr.changing[s]) {
    if (!after) return absent_target(tr.travel_start[s]);
    if (tau < tr.unload_end) {
      return engaged_target(tr.pose, *before, before->control.normal_force * unload);
    }
    return engaged_target(tr.pose, *after, after->control.normal_force * press);
  }
  if (tau < tr.lift_end) {
    if (!before) return absent_target(tr.travel_start[s]);
    if (tau < tr.unload_end) {
      return engaged_target(tr.pose, *before, before->control.normal_force * unload);
    }
    return moving_target(
        tr.pose, *before, FingerPhase::kLift,
        options_.lift_distance * progress(tau, tr.unload_end, tr.lift_end - tr.unload_end));
  }
  if (!after) return absent_target(tr.travel_start[s]);
  if (tau < tr.travel_end) {
    FingerTarget target =
        moving_target(tr.pose, *after, FingerPhase::kTravel, options_.approach_gap);
    const double f = progress(tau, tr.lift_end, tr.travel_end - tr.lift_end);
    target.center = tr.travel_start[s] + f * (target.center - tr.travel_start[s]);
    return target;
  }
  if (tau < tr.approach_end)
    return moving_target(tr.pose, *after, FingerPhase::kApproach, approach_gap(tr, tau));
  return engaged_target(tr.pose, *after, after->control.normal_force * press);
}

double Schedule::guard_distance() const {
  if (!(options_.guard_speed > 0.0)) return 0.0;
  return std::clamp(options_.guard_distance, 0.0, options_.approach_gap);
}

// Smoothly down to the guard distance, then at a constant creep to the face.
double Schedule::approach_gap(const Transition& tr, double tau) const {
  const double guard = guard_distance();
  if (tau < tr.guard_start) {
    return guard + (options_.approach_gap - guard) *
                       (1.0 - progress(tau, tr.travel_end, tr.guard_start - tr.travel_end));
  }
  const double creep = tr.approach_end - tr.guard_start;
  return creep > 0.0 ? guard * std::max(0.0, 1.0 - (tau - tr.guard_start) / creep) : 0.0;
}

FingerTarget Schedule::moving_target(const Pose& pose, const PlannedFinger& finger,
                                     FingerPhase phase, double gap) const {
  FingerTarget target;
  target.phase = phase;
  target.finger = finger;
  target.gap = gap;
  target.center = sphere_center_world(pose, finger, gap);
  return target;
}

FingerTarget Schedule::target_at(int slot, double t) const {
  const Segment& segment = segments_[static_cast<std::size_t>(segment_at(t))];
  const auto detail =
      static_cast<std::size_t>(detail_index_[static_cast<std::size_t>(segment.index)]);
  const double tau = t - segment.start_time;
  if (segment.kind != SegmentKind::kMove) return transition_target(transitions_[detail], slot, tau);

  const Motion& motion = motions_[detail];
  const auto s = static_cast<std::size_t>(slot);
  FingerTarget target;
  if (!motion.fingers[s]) {
    target.phase = FingerPhase::kAbsent;
    target.center = motion.park[s];
    return target;
  }
  const PlannedFinger& finger = *motion.fingers[s];
  target.phase = FingerPhase::kEngaged;
  target.finger = finger;
  target.center = sphere_center_world(move_pose(motion, tau), finger, 0.0);
  if (finger.control.mode == ControlMode::kForce) {
    target.normal_force =
        interpolated_force(motion.distance, motion.step_force[s], motion.distance_at(tau));
    target.finger->control.normal_force = target.normal_force;
  }
  return target;
}

FingerTarget Schedule::finger_target(int slot, double t) const {
  if (slot < 0 || slot >= slot_count_) throw std::out_of_range("Schedule: no such finger slot");
  FingerTarget target = target_at(slot, t);
  // Central difference; the paths are smooth inside phases, and a kink at a phase switch only
  // affects the feed-forward velocity for one tick.
  constexpr double h = 1e-6;
  target.velocity = (target_at(slot, t + h).center - target_at(slot, t - h).center) / (2 * h);
  return target;
}

std::optional<PlannedFinger> Schedule::move_finger(int segment, int slot) const {
  const Segment& seg = segments_.at(static_cast<std::size_t>(segment));
  if (seg.kind != SegmentKind::kMove) return std::nullopt;
  const Motion& motion =
      motions_[static_cast<std::size_t>(detail_index_[static_cast<std::size_t>(segment)])];
  return motion.fingers.at(static_cast<std::size_t>(slot));
}

}  // namespace graspless::motion
