#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "graspless/report/moments.hpp"
#include "graspless/report/timeline.hpp"
#include "graspless/validate/validate.hpp"

namespace graspless::report {

// The two pictures of one snapshot moment, as links relative to the report.
struct SnapshotLinks {
  Moment moment;
  std::string perspective;
  std::string top;
};

struct ReportContent {
  std::string title = "graspless report";
  // Shown at the top, e.g. {"plan", "runs/plan.json"}.
  std::vector<std::pair<std::string, std::string>> inputs;
  const validate::Validation* validation = nullptr;
  std::vector<SnapshotLinks> snapshots;
  std::optional<std::string> video;  // link relative to the report
  std::string video_note;            // why there is no video, when there is none
  int video_frames_per_second = 30;
  double video_playback_speed = 1.0;
  std::vector<std::string> warnings;
  // Shown in the footer beside the graspless version when not empty: when the report was written
  // (e.g. "2026-12-17 16:50 UTC") and the command that wrote it.
  std::string written_at;
  std::string command_line;
  // The interactive 3D view (its scripts and data inline), or why there is none.
  std::string view3d_html;
  std::string view3d_note = "No 3D view was requested.";
};

// The report as one HTML page that needs no network: plots are inline SVG, pictures are links
// (into the report's folder, or data: URIs), and the only scripts are those of the 3D view when
// `view3d_html` holds it. Sections (each an element id): summary, validation, view3d, snapshots,
// video, plots, plan, scene, planner-statistics, replay.
std::string report_html(const MotionTimeline& timeline, const ReportContent& content);

}  // namespace graspless::report
