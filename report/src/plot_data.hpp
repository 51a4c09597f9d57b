#pragma once

#include <vector>

#include "graspless/report/timeline.hpp"
#include "graspless/validate/validate.hpp"
#include "svg_plot.hpp"

namespace graspless::report {

struct ReportPlots {
  std::vector<Plot> pose;       // x, y and heading over time: planned, and simulated for a replay
  std::vector<Plot> errors;     // position and heading error over time (replays only)
  std::vector<Plot> forces;     // per finger: normal force against the command
  std::vector<Plot> stability;  // z of every move step along the path, with z_min
  // Replays only: tilt, lift and fingertip slip against their pass thresholds, and each finger's
  // friction use against the Coulomb limit.
  std::vector<Plot> limits;
};

// The report's plots. Regrasps are shaded; the validation's thresholds, when given, are drawn as
// reference lines on the error plots.
ReportPlots make_plots(const MotionTimeline& timeline, const validate::Validation* validation);

}  // namespace graspless::report
