#include "graspless/report/timeline.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

#include "graspless/model/pose.hpp"
#include "graspless/model/scene.hpp"

namespace graspless::report {
namespace {

double lerp(double a, double b, double s) { return a + (b - a) * s; }
double lerp_angle(double a, double b, double s) { return a + wrap_angle(b - a) * s; }

motion::Pose6 interpolate(const motion::Pose6& a, const motion::Pose6& b, double s) {
  return {lerp(a.x, b.x, s),
          lerp(a.y, b.y, s),
          lerp(a.z, b.z, s),
          lerp_angle(a.roll, b.roll, s),
          lerp_angle(a.pitch, b.pitch, s),
          lerp_angle(a.yaw, b.yaw, s)};
}

// Continuous quantities are interpolated. Discrete ones (phase, mode) are those of the last sample
// at or before the time: the next sample may already belong to the next segment. Forces are
// averages over the interval before a sample, so they come from the later one.
FingerState interpolate(const motion::FingerSample& a, const motion::FingerSample& b, double s) {
  const motion::FingerSample& known = s < 1.0 ? a : b;
  FingerState state;
  state.phase = known.phase;
  state.present = known.phase != motion::FingerPhase::kAbsent;
  const bool both_present =
      a.phase != motion::FingerPhase::kAbsent && b.phase != motion::FingerPhase::kAbsent;
  state.center =
      both_present ? Eigen::Vector3d(a.center + (b.center - a.center) * s) : known.center;
  state.mode = known.mode;
  state.on_face = known.phase == motion::FingerPhase::kEngaged;
  state.normal_force = b.normal_force;
  state.commanded_force = known.commanded_force ? b.commanded_force : std::nullopt;
  return state;
}

void check_trace_matches_plan(const motion::Trace& trace, const motion::Schedule& schedule) {
  const auto& planned = schedule.segments();
  const std::size_t count = trace.segments.size();
  bool matches = count <= planned.size();
  for (std::size_t i = 0; matches && i < count; ++i) {
    matches = trace.segments[i].kind == planned[i].kind &&
              trace.segments[i].first_waypoint == planned[i].first_waypoint &&
              trace.segments[i].last_waypoint == planned[i].last_waypoint;
  }
  if (!matches) {
    throw InputError("trace: its " + std::to_string(count) + " segments do not match the plan's " +
                     std::to_string(planned.size()) +
                     " (kind and waypoints); was it recorded from another plan?");
  }
}

// The segment running at time t: the last one starting at or before t (a segment's end time
// belongs to the next one). The samples cannot say this: the sample after t may be the next
// segment's first.
std::optional<int> segment_containing(const std::vector<motion::Segment>& segments, double t) {
  const auto after = std::upper_bound(
      segments.begin(), segments.end(), t,
      [](double time, const motion::Segment& segment) { return time < segment.start_time; });
  if (after == segments.begin()) return std::nullopt;
  return (after - 1)->index;
}

}  // namespace

Eigen::Isometry3d pose6_transform(const motion::Pose6& pose) {
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();
  transform.translate(Eigen::Vector3d(pose.x, pose.y, pose.z));
  transform.rotate(Eigen::AngleAxisd(pose.yaw, Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(pose.pitch, Eigen::Vector3d::UnitY()) *
                   Eigen::AngleAxisd(pose.roll, Eigen::Vector3d::UnitX()));
  return transform;
}

double default_playback_speed(double motion_s) {
  return std::max(1.0, motion_s / kDefaultVideoSeconds);
}

std::string video_length_problem(double motion_s, double playback_speed) {
  char text[256];
  if (!(playback_speed >= kMinPlaybackSpeed && playback_speed <= kMaxPlaybackSpeed)) {
    std::snprintf(text, sizeof text,
                  "playback speed %g is outside [%g, %g] seconds of motion per second of video",
                  playback_speed, kMinPlaybackSpeed, kMaxPlaybackSpeed);
    return text;
  }
  const double video_s = motion_s / playback_speed;
  if (video_s > kMaxVideoSeconds) {
    std::snprintf(text, sizeof text,
                  "%.1f s of motion at playback speed %g makes a %.0f s video, longer than the "
                  "%.0f s allowed; use a playback speed of at least %.3g",
                  motion_s, playback_speed, video_s, kMaxVideoSeconds, motion_s / kMaxVideoSeconds);
    return text;
  }
  return {};
}

int video_frame_count(double duration_s, int fps) {
  if (!(duration_s > 0.0) || fps <= 0) return 1;
  const double frames = duration_s * fps;
  const int whole = static_cast<int>(std::floor(frames + 1e-9));
  return whole + 1 + (frames - whole > 1e-9 ? 1 : 0);
}

double video_frame_time(int index, double duration_s, int fps) {
  if (fps <= 0) return 0.0;
  return std::clamp(static_cast<double>(index) / fps, 0.0, std::max(duration_s, 0.0));
}

MotionTimeline::MotionTimeline(const Plan& plan, const motion::Trace* trace)
    : plan_(&plan),
      trace_(trace != nullptr && !trace->samples.empty() ? trace : nullptr),
      schedule_(plan, trace != nullptr ? trace->schedule : motion::ScheduleOptions{}) {
  if (trace_ == nullptr) return;
  check_trace_matches_plan(*trace_, schedule_);
  const double spacing = 2e-3 * plan.scene.field.maxCoeff();
  for (const motion::TraceSample& sample : trace_->samples) {
    const Eigen::Vector2d point(sample.simulated.x, sample.simulated.y);
    if (path_points_.empty() || (point - path_points_.back()).norm() >= spacing) {
      path_points_.push_back(point);
      path_times_.push_back(sample.time);
    }
  }
}

const std::vector<motion::Segment>& MotionTimeline::segments() const {
  return trace_ != nullptr && !trace_->segments.empty() ? trace_->segments : schedule_.segments();
}

double MotionTimeline::duration() const {
  return trace_ != nullptr ? trace_->samples.back().time : schedule_.duration();
}

MotionState MotionTimeline::at(double t) const {
  const double clamped = std::clamp(t, 0.0, duration());
  return trace_ != nullptr ? replayed_state(clamped) : planned_state(clamped);
}

MotionState MotionTimeline::planned_state(double t) const {
  MotionState state;
  state.time = t;
  state.segment = schedule_.segment_at(t);
  state.planned = motion::Pose6::planar(schedule_.planned_pose(t));
  state.object = state.planned;
  for (int slot = 0; slot < schedule_.slot_count(); ++slot) {
    const motion::FingerTarget target = schedule_.finger_target(slot, t);
    FingerState finger;
    finger.phase = target.phase;
    finger.present = target.phase != motion::FingerPhase::kAbsent && target.finger.has_value();
    finger.center = target.center;
    if (target.finger) finger.mode = target.finger->control.mode;
    finger.on_face = target.phase == motion::FingerPhase::kEngaged;
    finger.normal_force = target.normal_force;
    if (target.force_controlled()) finger.commanded_force = target.normal_force;
    state.fingers.push_back(finger);
  }
  return state;
}

MotionState MotionTimeline::replayed_state(double t) const {
  const std::vector<motion::TraceSample>& samples = trace_->samples;
  const auto later = std::lower_bound(
      samples.begin(), samples.end(), t,
      [](const motion::TraceSample& sample, double time) { return sample.time < time; });
  const motion::TraceSample& b = later == samples.end() ? samples.back() : *later;
  const motion::TraceSample& a =
      later == samples.begin() || later == samples.end() ? b : *(later - 1);
  const double span = b.time - a.time;
  const double s = span > 0.0 ? std::clamp((t - a.time) / span, 0.0, 1.0) : 1.0;

  MotionState state;
  state.time = t;
  state.segment = segment_containing(trace_->segments, t).value_or(b.segment);
  state.object = interpolate(a.simulated, b.simulated, s);
  state.planned = interpolate(a.planned, b.planned, s);
  const std::size_t fingers = std::min(a.fingers.size(), b.fingers.size());
  for (std::size_t i = 0; i < fingers; ++i) {
    state.fingers.push_back(interpolate(a.fingers[i], b.fingers[i], s));
  }
  return state;
}

std::vector<Eigen::Vector2d> MotionTimeline::simulated_path_until(double t) const {
  const auto end = std::upper_bound(path_times_.begin(), path_times_.end(), t);
  std::vector<Eigen::Vector2d> points(path_points_.begin(),
                                      path_points_.begin() + (end - path_times_.begin()));
  if (trace_ != nullptr && !points.empty()) {
    const motion::Pose6 now = at(t).object;
    points.emplace_back(now.x, now.y);
  }
  return points;
}

std::string MotionTimeline::action_at(double t) const {
  const std::vector<motion::Segment>& all = segments();
  if (all.empty()) return "start";
  const int index = at(t).segment;
  return motion::to_string(
      all[static_cast<std::size_t>(std::clamp<int>(index, 0, static_cast<int>(all.size()) - 1))]
          .kind);
}

}  // namespace graspless::report
