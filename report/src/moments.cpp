#include "graspless/report/moments.hpp"

#include <algorithm>
#include <string>

namespace graspless::report {
namespace {

Moment final_moment(const MotionTimeline& timeline) {
  const motion::Trace* trace = timeline.trace();
  const bool stopped_early = trace != nullptr && !trace->completed;
  const bool reached = timeline.plan().reached && !stopped_early;
  Moment moment;
  moment.time = timeline.duration();
  moment.segment = timeline.at(moment.time).segment;
  moment.slug = reached ? "goal" : "end";
  if (reached) {
    moment.title = "Goal";
  } else if (stopped_early) {
    moment.title = "End of the replay (stopped early: " + trace->stop_reason + ")";
  } else {
    moment.title = "End of the plan (goal not reached)";
  }
  return moment;
}

}  // namespace

std::vector<Moment> snapshot_moments(const MotionTimeline& timeline) {
  const std::vector<motion::Segment>& segments = timeline.segments();
  const double end = timeline.duration();
  std::vector<Moment> moments;
  // Just before a segment's end, so the caption still names the segment (its end time belongs to
  // the next one).
  const auto just_before_end = [end](const motion::Segment& segment) {
    return std::min(std::max(segment.start_time, segment.end_time - 1e-6), end);
  };
  const double start_time = segments.empty() ? 0.0 : just_before_end(segments.front());
  moments.push_back({.slug = "start", .title = "Start", .time = start_time, .segment = 0});
  int regrasps = 0;
  for (const motion::Segment& segment : segments) {
    if (segment.kind != motion::SegmentKind::kRegrasp || segment.end_time > end) continue;
    ++regrasps;
    moments.push_back({.slug = "regrasp-" + std::to_string(regrasps),
                       .title = "Regrasp " + std::to_string(regrasps) + " (waypoint " +
                                std::to_string(segment.first_waypoint) + ")",
                       .time = just_before_end(segment),
                       .segment = segment.index});
  }
  moments.push_back(final_moment(timeline));
  return moments;
}

}  // namespace graspless::report
