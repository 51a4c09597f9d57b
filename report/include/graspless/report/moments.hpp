#pragma once

#include <string>
#include <vector>

#include "graspless/report/timeline.hpp"

namespace graspless::report {

// An instant worth a snapshot.
struct Moment {
  std::string slug;   // for file names: "start", "regrasp-1", "goal" or "end"
  std::string title;  // for people: "Start", "Regrasp 1 (waypoint 12)", "Goal"
  double time = 0.0;
  int segment = 0;
};

// The start (once the fingers are placed), the end of every regrasp (the new fingers placed; also
// the finger changes the replay makes between moves whose fingers differ) and the goal (the end of
// the motion; "end" when the goal was not reached or the replay stopped early). Regrasps after the
// end of an early-stopped replay are left out.
std::vector<Moment> snapshot_moments(const MotionTimeline& timeline);

}  // namespace graspless::report
