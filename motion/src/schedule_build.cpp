// Building a Schedule from a plan: move segments between corners, and the settles, regrasps and
// holds in between, each with its timed phases.
#include <algorithm>
#include <cmath>

#include "graspless/model/scene.hpp"
#include "schedule_parts.hpp"

namespace graspless::motion {
namespace {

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

bool is_corner(const Eigen::Vector3d& before, const Eigen::Vector3d& after, double max_angle) {
  if (before.norm() == 0.0 || after.norm() == 0.0) return false;
  const double cosine = before.dot(after) / (before.norm() * after.norm());
  return std::acos(std::clamp(cosine, -1.0, 1.0)) > max_angle;
}

}  // namespace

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

}  // namespace graspless::motion
