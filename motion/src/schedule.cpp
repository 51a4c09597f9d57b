#include "graspless/motion/schedule.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "graspless/model/scene.hpp"

namespace graspless::motion {

using Slots = std::vector<std::optional<PlannedFinger>>;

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

bool same_placement(const std::optional<PlannedFinger>& a, const std::optional<PlannedFinger>& b) {
  if (!a || !b) return !a && !b;
  return a->location == b->location && a->control.mode == b->control.mode;
}

// A finger that keeps its location but changes mode switches in place; only a new location (or a
// finger appearing or leaving) needs the lift-travel-approach of a regrasp.
bool same_location(const std::optional<PlannedFinger>& a, const std::optional<PlannedFinger>& b) {
  if (!a || !b) return !a && !b;
  return a->location == b->location;
}

bool same_placements(const Slots& a, const Slots& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!same_placement(a[i], b[i])) return false;
  }
  return true;
}

bool same_locations(const std::vector<PlannedFinger>& a, const std::vector<PlannedFinger>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!(a[i].location == b[i].location)) return false;
  }
  return true;
}

bool same_configuration(const std::vector<PlannedFinger>& a, const std::vector<PlannedFinger>& b) {
  if (!same_locations(a, b)) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].control.mode != b[i].control.mode) return false;
  }
  return true;
}

// Puts the plan's fingers into slots. A finger that stays where it was keeps its slot, so a
// regrasp moves only the fingers whose location changes, whatever order the plan lists them in.
Slots assign_slots(const Slots& previous, const std::vector<PlannedFinger>& fingers) {
  Slots slots(previous.size());
  std::vector<bool> placed(fingers.size(), false);
  for (std::size_t f = 0; f < fingers.size(); ++f) {
    for (std::size_t s = 0; s < previous.size(); ++s) {
      if (!slots[s] && previous[s] && previous[s]->location == fingers[f].location) {
        slots[s] = fingers[f];
        placed[f] = true;
        break;
      }
    }
  }
  std::size_t next_free = 0;
  for (std::size_t f = 0; f < fingers.size(); ++f) {
    if (placed[f]) continue;
    while (slots[next_free]) ++next_free;
    slots[next_free] = fingers[f];
  }
  return slots;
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

namespace {

bool is_corner(const Eigen::Vector3d& before, const Eigen::Vector3d& after, double max_angle) {
  if (before.norm() == 0.0 || after.norm() == 0.0) return false;
  const double cosine = before.dot(after) / (before.norm() * after.norm());
  return std::acos(std::clamp(cosine, -1.0, 1.0)) > max_angle;
}

}  // namespace

// A move segment: the object slides along the waypoints' poses, leg by leg.
struct Schedule::Motion {
  // A stretch of the path between corners, with its own smooth start and stop.
  struct Leg {
    double start_time = 0.0;      // after the start of the move segment
    double start_distance = 0.0;  // path distance d where it starts
    MotionProfile profile;
  };

  std::vector<Leg> legs;
  std::vector<Pose> poses;                      // poses[0] is where the segment starts
  std::vector<double> distance;                 // cumulative d at each pose
  std::vector<double> theta;                    // unwrapped heading at each pose
  Slots fingers;                                // locations and modes; controls of the first step
  std::vector<std::vector<double>> step_force;  // [slot][step] commanded normal force
  std::vector<Eigen::Vector3d> park;            // where unused slots wait

  double duration() const {
    return legs.empty() ? 0.0 : legs.back().start_time + legs.back().profile.duration();
  }

  // Path distance covered after `local_time`.
  double distance_at(double local_time) const {
    if (legs.empty()) return 0.0;
    auto leg = std::upper_bound(legs.begin(), legs.end(), local_time,
                                [](double t, const Leg& l) { return t < l.start_time; });
    if (leg != legs.begin()) --leg;
    return leg->start_distance + leg->profile.distance_at(local_time - leg->start_time);
  }
};

// A settle, regrasp or hold: the object rests at `pose` while fingers change.
struct Schedule::Transition {
  Pose pose;
  Slots from;
  Slots to;
  std::vector<bool> changing;
  // Where each slot's finger starts travelling from (its lift-off point or park position); a
  // slot that ends unused waits there.
  std::vector<Eigen::Vector3d> travel_start;
  double unload_end = 0, lift_end = 0, travel_end = 0, approach_end = 0, press_end = 0, end = 0;
  double guard_start = 0;  // where the approach turns into the guarded creep
};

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

void Schedule::build(const Plan& plan) {
  path_ = plan.path;
  const int n = static_cast<int>(path_.size());
  if (n == 0) throw InputError("plan: \"path\" is empty; a replay needs at least the start");
  if (path_[0].action == WaypointAction::kMove) {
    throw InputError("plan: path[0].action is \"move\"; the path must begin with \"start\"");
  }
  slot_count_ = std::max(plan.scene.fingers.count, 0);
  for (int w = 0; w < n; ++w) {
    slot_count_ = std::max(slot_count_, static_cast<int>(path_[w].fingers.size()));
    for (std::size_t f = 0; f < path_[w].fingers.size(); ++f) {
      const int face = path_[w].fingers[f].location.face;
      if (face < 0 || face >= body_.face_count() || face == body_.bottom_face()) {
        throw InputError("plan: path[" + std::to_string(w) + "].fingers[" + std::to_string(f) +
                         "].face is " + std::to_string(face) + "; expected a face index in [0, " +
                         std::to_string(body_.face_count()) + ") other than the bottom face " +
                         std::to_string(body_.bottom_face()));
      }
    }
    if (w > 0 && path_[w].action == WaypointAction::kStart) {
      throw InputError("plan: path[" + std::to_string(w) +
                       "].action is \"start\"; only path[0] may be the start");
    }
  }
  current_.assign(static_cast<std::size_t>(slot_count_), std::nullopt);

  // The fingers placed at a rest waypoint; when the next move keeps them, its controls apply.
  auto rest_fingers = [&](int w) {
    std::vector<PlannedFinger> fingers = path_[w].fingers;
    if (w + 1 < n && path_[w + 1].action == WaypointAction::kMove &&
        same_locations(fingers, path_[w + 1].fingers)) {
      fingers = path_[w + 1].fingers;
    }
    return assign_slots(current_, fingers);
  };

  add_transition(SegmentKind::kSettle, 0, rest_fingers(0));
  int i = 1;
  while (i < n) {
    if (path_[i].action == WaypointAction::kRegrasp) {
      add_transition(SegmentKind::kRegrasp, i, rest_fingers(i));
      ++i;
      continue;
    }
    int last = i;
    while (last + 1 < n && path_[last + 1].action == WaypointAction::kMove &&
           same_configuration(path_[last + 1].fingers, path_[i].fingers)) {
      ++last;
    }
    const Slots run = assign_slots(current_, path_[i].fingers);
    // Moves whose fingers differ from those on the object without a regrasp between them: the
    // object is at rest here, so change the fingers the way a regrasp would.
    if (!same_placements(run, current_)) add_transition(SegmentKind::kRegrasp, i - 1, run);
    add_move(i, last);
    i = last + 1;
  }
  add_final_hold(n - 1);
}

Eigen::Vector3d Schedule::slot_start(const Transition& tr, std::size_t slot) const {
  // Its lift-off point, the park position it waited at, or (never used yet) the approach point of
  // the new finger; a slot never used at all waits above the object.
  if (tr.from[slot]) return sphere_center_world(tr.pose, *tr.from[slot], options_.lift_distance);
  if (slot < parks_.size() && parks_[slot]) return *parks_[slot];
  if (tr.to[slot]) return sphere_center_world(tr.pose, *tr.to[slot], options_.approach_gap);
  return to_world(tr.pose, Eigen::Vector3d(0, 0, body_.height() + 5 * finger_radius_));
}

void Schedule::time_phases(Transition& tr, SegmentKind kind) const {
  bool force_before = false;
  bool force_after = false;
  bool lift = false;
  bool approach = false;
  double longest_travel = 0.0;
  for (std::size_t s = 0; s < tr.to.size(); ++s) {
    const auto& before = tr.from[s];
    const auto& after = tr.to[s];
    force_before |= before && before->control.mode == ControlMode::kForce;
    force_after |= after && after->control.mode == ControlMode::kForce;
    if (!tr.changing[s]) continue;
    lift |= before.has_value();
    if (!after) continue;
    approach = true;
    const Eigen::Vector3d goal = sphere_center_world(tr.pose, *after, options_.approach_gap);
    longest_travel = std::max(longest_travel, (goal - tr.travel_start[s]).norm());
  }
  // The final hold keeps every finger as it is; elsewhere force-controlled fingers let go first so
  // that no finger pushes the object while others lift off (it rests on the floor alone).
  const bool holding = kind == SegmentKind::kHold;
  const double travel = longest_travel > 1e-9 ? std::max(options_.min_travel_time,
                                                         longest_travel / options_.travel_speed)
                                              : 0.0;
  tr.unload_end = force_before && !holding ? options_.unload_time : 0.0;
  tr.lift_end = tr.unload_end + (lift ? options_.lift_time : 0.0);
  tr.travel_end = tr.lift_end + travel;
  const double guard = guard_distance();
  tr.guard_start = tr.travel_end + (approach ? options_.approach_time : 0.0);
  tr.approach_end = tr.guard_start + (approach && guard > 0.0 ? guard / options_.guard_speed : 0.0);
  tr.press_end = tr.approach_end + (force_after && !holding ? options_.press_time : 0.0);
  tr.end = tr.press_end + (holding ? options_.final_hold_time : options_.hold_time);
}

void Schedule::push_segment(SegmentKind kind, int first, int last, double duration, int detail) {
  Segment segment;
  segment.index = static_cast<int>(segments_.size());
  segment.kind = kind;
  segment.start_time = clock_;
  segment.end_time = clock_ + duration;
  segment.first_waypoint = first;
  segment.last_waypoint = last;
  clock_ = segment.end_time;
  segments_.push_back(segment);
  detail_index_.push_back(detail);
}

void Schedule::add_transition(SegmentKind kind, int waypoint, const Slots& to) {
  Transition tr;
  tr.pose = path_[waypoint].pose;
  tr.from = current_;
  tr.to = to;
  const auto slots = static_cast<std::size_t>(slot_count_);
  for (std::size_t s = 0; s < slots; ++s) {
    tr.changing.push_back(!same_location(tr.from[s], tr.to[s]));
    tr.travel_start.push_back(slot_start(tr, s));
  }
  time_phases(tr, kind);

  parks_.resize(slots);
  for (std::size_t s = 0; s < slots; ++s) {
    if (!tr.to[s]) parks_[s] = tr.travel_start[s];
  }
  current_ = tr.to;
  push_segment(kind, waypoint, waypoint, tr.end, static_cast<int>(transitions_.size()));
  transitions_.push_back(std::move(tr));
}

void Schedule::add_final_hold(int waypoint) {
  add_transition(SegmentKind::kHold, waypoint, current_);
}

// Splits the move's path at its corners; each leg starts and stops smoothly on its own.
void Schedule::add_legs(Motion& motion) const {
  const double max_angle = options_.corner_angle_deg * kPi / 180.0;
  std::size_t leg_start = 0;
  const std::size_t last = motion.poses.size() - 1;
  for (std::size_t k = 1; k <= last; ++k) {
    const bool corner =
        k < last &&
        is_corner(weighted_difference(weights_, motion.poses[k - 1], motion.poses[k]),
                  weighted_difference(weights_, motion.poses[k], motion.poses[k + 1]), max_angle);
    if (!corner && k < last) continue;
    Motion::Leg leg;
    leg.start_time = motion.duration();
    leg.start_distance = motion.distance[leg_start];
    leg.profile =
        MotionProfile(motion.distance[k] - motion.distance[leg_start], options_.speed, ramp_time_);
    motion.legs.push_back(leg);
    leg_start = k;
  }
}

void Schedule::add_move(int first, int last) {
  Motion motion;
  motion.poses.push_back(path_[first - 1].pose);
  motion.distance.push_back(0.0);
  motion.theta.push_back(path_[first - 1].pose.theta);
  for (int w = first; w <= last; ++w) {
    const Pose from = motion.poses.back();
    motion.poses.push_back(path_[w].pose);
    motion.distance.push_back(motion.distance.back() +
                              pose_distance(weights_, from, path_[w].pose));
    motion.theta.push_back(motion.theta.back() + pose_difference(from, path_[w].pose).z());
  }
  add_legs(motion);

  motion.fingers = assign_slots(current_, path_[first].fingers);
  const auto slots = static_cast<std::size_t>(slot_count_);
  motion.step_force.assign(slots, {});
  motion.park.assign(slots, Eigen::Vector3d::Zero());
  for (std::size_t s = 0; s < slots; ++s) {
    if (!parks_.empty() && parks_[s]) motion.park[s] = *parks_[s];
  }
  // The same slot assignment holds for every step of the run (same locations in the same order).
  for (int w = first; w <= last; ++w) {
    const Slots step_slots = assign_slots(current_, path_[w].fingers);
    for (std::size_t s = 0; s < slots; ++s) {
      motion.step_force[s].push_back(step_slots[s] ? step_slots[s]->control.normal_force : 0.0);
    }
  }

  // After the move the fingers carry the last step's commands.
  current_ = assign_slots(current_, path_[last].fingers);
  push_segment(SegmentKind::kMove, first, last, motion.duration(),
               static_cast<int>(motions_.size()));
  motions_.push_back(std::move(motion));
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
