#include "plot_data.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "graspless/model/pose.hpp"

namespace graspless::report {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDegrees = 180.0 / kPi;
// Planned motion without a replay is sampled this often for the plots.
constexpr double kPlannedSampleRate = 20.0;

const char* const kPlannedColor = "#2360cd";
const char* const kSimulatedColor = "#cd2d96";
const char* const kCommandColor = "#202020";
const char* const kFingerColors[] = {"#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#17becf"};

// One row of plot data: what the plots show at one instant.
struct PlotSample {
  double time = 0.0;
  motion::Pose6 planned;
  std::optional<motion::Pose6> simulated;
  std::vector<double> normal_force{};  // NaN while a slot is empty or unknown (planned motion)
  std::vector<double> command{};       // NaN unless force-controlled
};

std::vector<PlotSample> replay_samples(const motion::Trace& trace) {
  std::vector<PlotSample> rows;
  rows.reserve(trace.samples.size());
  for (const motion::TraceSample& sample : trace.samples) {
    PlotSample row{.time = sample.time, .planned = sample.planned, .simulated = sample.simulated};
    for (const motion::FingerSample& finger : sample.fingers) {
      const bool present = finger.phase != motion::FingerPhase::kAbsent;
      row.normal_force.push_back(present ? finger.normal_force : kNaN);
      row.command.push_back(finger.commanded_force.value_or(kNaN));
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

std::vector<PlotSample> planned_samples(const MotionTimeline& timeline) {
  const double duration = timeline.duration();
  const int count = std::max(2, static_cast<int>(std::ceil(duration * kPlannedSampleRate)) + 1);
  std::vector<PlotSample> rows;
  rows.reserve(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) {
    const MotionState state = timeline.at(duration * i / (count - 1));
    PlotSample row{.time = state.time, .planned = state.planned, .simulated = std::nullopt};
    for (const FingerState& finger : state.fingers) {
      row.normal_force.push_back(kNaN);
      row.command.push_back(finger.present ? finger.commanded_force.value_or(kNaN) : kNaN);
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

std::vector<PlotBand> regrasp_bands(const MotionTimeline& timeline) {
  std::vector<PlotBand> bands;
  for (const motion::Segment& segment : timeline.segments()) {
    if (segment.kind == motion::SegmentKind::kRegrasp) {
      bands.push_back({segment.start_time, segment.end_time});
    }
  }
  return bands;
}

std::optional<double> threshold_of(const validate::Validation* validation,
                                   const std::string& check) {
  if (validation == nullptr) return std::nullopt;
  for (const validate::Check& c : validation->checks) {
    if (c.name == check && std::isfinite(c.threshold)) return c.threshold;
  }
  return std::nullopt;
}

Plot time_plot(std::string title, std::string y_label, const std::vector<PlotBand>& bands) {
  Plot plot;
  plot.title = std::move(title);
  plot.y_label = std::move(y_label);
  plot.bands = bands;
  if (!bands.empty()) plot.band_label = "regrasp";
  return plot;
}

// Planned and (for a replay) simulated curves of one pose coordinate.
Plot pose_plot(const std::vector<PlotSample>& rows, const std::vector<PlotBand>& bands,
               const std::string& name, const std::string& unit,
               double (*planned_value)(const PlotSample&),
               double (*simulated_value)(const PlotSample&)) {
  Plot plot = time_plot(name + ": planned" + (rows.front().simulated ? " and simulated" : ""),
                        name + " [" + unit + "]", bands);
  PlotSeries planned{.label = "planned", .color = kPlannedColor, .dashed = true, .x = {}, .y = {}};
  PlotSeries simulated{
      .label = "simulated", .color = kSimulatedColor, .dashed = false, .x = {}, .y = {}};
  for (const PlotSample& row : rows) {
    planned.x.push_back(row.time);
    planned.y.push_back(planned_value(row));
    if (row.simulated) {
      simulated.x.push_back(row.time);
      simulated.y.push_back(simulated_value(row));
    }
  }
  // The solid simulated curve first, so the dashed plan on top lets it show through.
  if (!simulated.x.empty()) plot.series.push_back(std::move(simulated));
  plot.series.push_back(std::move(planned));
  return plot;
}

// Headings unwrapped along the motion (the simulated one relative to the plan), in degrees.
void unwrap_headings(std::vector<PlotSample>& rows) {
  double previous = 0.0;
  double unwrapped = 0.0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    PlotSample& row = rows[i];
    unwrapped = i == 0 ? row.planned.yaw : unwrapped + wrap_angle(row.planned.yaw - previous);
    previous = row.planned.yaw;
    if (row.simulated) row.simulated->yaw = unwrapped + wrap_angle(row.simulated->yaw - previous);
    row.planned.yaw = unwrapped;
  }
}

std::vector<Plot> pose_plots(const std::vector<PlotSample>& rows,
                             const std::vector<PlotBand>& bands, const std::string& unit) {
  return {
      pose_plot(
          rows, bands, "x", unit, [](const PlotSample& r) { return r.planned.x; },
          [](const PlotSample& r) { return r.simulated->x; }),
      pose_plot(
          rows, bands, "y", unit, [](const PlotSample& r) { return r.planned.y; },
          [](const PlotSample& r) { return r.simulated->y; }),
      pose_plot(
          rows, bands, "heading", "deg",
          [](const PlotSample& r) { return r.planned.yaw * kDegrees; },
          [](const PlotSample& r) { return r.simulated->yaw * kDegrees; }),
  };
}

std::vector<Plot> error_plots(const std::vector<PlotSample>& rows,
                              const std::vector<PlotBand>& bands,
                              const validate::Validation* validation) {
  if (rows.empty() || !rows.front().simulated) return {};
  Plot position = time_plot("Position error |simulated - planned|", "error [length]", bands);
  Plot heading = time_plot("Heading error |simulated - planned|", "error [deg]", bands);
  PlotSeries position_series{
      .label = "position error", .color = kSimulatedColor, .dashed = false, .x = {}, .y = {}};
  PlotSeries heading_series{
      .label = "heading error", .color = kSimulatedColor, .dashed = false, .x = {}, .y = {}};
  for (const PlotSample& row : rows) {
    const motion::Pose6& s = *row.simulated;
    position_series.x.push_back(row.time);
    position_series.y.push_back(std::hypot(s.x - row.planned.x, s.y - row.planned.y));
    heading_series.x.push_back(row.time);
    heading_series.y.push_back(std::fabs(wrap_angle(s.yaw - row.planned.yaw)) * kDegrees);
  }
  position.series.push_back(std::move(position_series));
  heading.series.push_back(std::move(heading_series));
  if (const auto limit = threshold_of(validation, "max_position_error")) {
    position.references.push_back({.y = *limit, .label = "pass threshold", .color = "#b03030"});
  }
  if (const auto limit = threshold_of(validation, "max_heading_error_deg")) {
    heading.references.push_back({.y = *limit, .label = "pass threshold", .color = "#b03030"});
  }
  return {position, heading};
}

std::vector<Plot> force_plots(const std::vector<PlotSample>& rows,
                              const std::vector<PlotBand>& bands, double max_force, bool replayed) {
  std::vector<Plot> plots;
  const std::size_t slots = rows.empty() ? 0 : rows.front().command.size();
  for (std::size_t slot = 0; slot < slots; ++slot) {
    // Numbered from 0, like the fingers in the validation's check names.
    const std::string name = "finger " + std::to_string(slot);
    Plot plot = time_plot(replayed ? "Normal force of " + name + " against its command"
                                   : "Commanded normal force of " + name,
                          "normal force", bands);
    PlotSeries measured{.label = "simulated normal force",
                        .color = kFingerColors[slot % std::size(kFingerColors)],
                        .dashed = false,
                        .x = {},
                        .y = {}};
    PlotSeries command{.label = "command (force control)",
                       .color = kCommandColor,
                       .dashed = true,
                       .x = {},
                       .y = {}};
    for (const PlotSample& row : rows) {
      if (slot >= row.command.size()) continue;
      measured.x.push_back(row.time);
      measured.y.push_back(row.normal_force[slot]);
      command.x.push_back(row.time);
      command.y.push_back(row.command[slot]);
    }
    if (replayed) plot.series.push_back(std::move(measured));
    plot.series.push_back(std::move(command));
    plot.references.push_back({.y = max_force, .label = "max normal force", .color = "#888888"});
    plots.push_back(std::move(plot));
  }
  return plots;
}

// z as the step check found it at every move waypoint, against the waypoint's index.
std::vector<Plot> stability_plots(const Plan& plan) {
  Plot plot;
  plot.title = "Stability z of every step along the path";
  plot.x_label = "waypoint";
  plot.y_label = "stability z";
  PlotSeries z{.label = "z", .color = kPlannedColor, .dashed = false, .x = {}, .y = {}};
  for (std::size_t i = 0; i < plan.path.size(); ++i) {
    const Waypoint& waypoint = plan.path[i];
    z.x.push_back(static_cast<double>(i));
    z.y.push_back(waypoint.action == WaypointAction::kMove && waypoint.z ? *waypoint.z : kNaN);
  }
  if (std::none_of(z.y.begin(), z.y.end(), [](double v) { return std::isfinite(v); })) return {};
  plot.series.push_back(std::move(z));
  plot.references.push_back({.y = plan.scene.planner.z_min, .label = "z_min", .color = "#b03030"});
  return {plot};
}

Plot limit_plot(const std::string& title, const std::string& y_label,
                const std::vector<PlotBand>& bands, std::vector<PlotSeries> series,
                std::optional<double> threshold, const std::string& threshold_label) {
  Plot plot = time_plot(title, y_label, bands);
  plot.series = std::move(series);
  if (threshold) plot.references.push_back({.y = *threshold, .label = threshold_label});
  return plot;
}

PlotSeries finger_series(std::size_t slot, const std::string& what) {
  return {.label = what + " of finger " + std::to_string(slot),
          .color = kFingerColors[slot % std::size(kFingerColors)],
          .dashed = false,
          .x = {},
          .y = {}};
}

std::vector<Plot> limit_plots(const motion::Trace& trace, const Scene& scene,
                              const std::vector<PlotBand>& bands,
                              const validate::Validation* validation) {
  if (trace.samples.empty()) return {};
  PlotSeries tilt{.label = "tilt", .color = kSimulatedColor, .dashed = false, .x = {}, .y = {}};
  PlotSeries lift{.label = "lift", .color = kSimulatedColor, .dashed = false, .x = {}, .y = {}};
  std::vector<PlotSeries> slip;
  std::vector<PlotSeries> friction;
  const std::size_t slots = trace.samples.front().fingers.size();
  for (std::size_t slot = 0; slot < slots; ++slot) {
    slip.push_back(finger_series(slot, "slip"));
    friction.push_back(finger_series(slot, "friction use"));
  }
  const double mu = scene.friction.object_finger;
  // The validation's own floor: below it a ratio of two small numbers says nothing.
  const double small_force = validate::kSmallForceShare * scene.fingers.max_normal_force;
  for (const motion::TraceSample& sample : trace.samples) {
    tilt.x.push_back(sample.time);
    tilt.y.push_back(sample.simulated.tilt() * kDegrees);
    lift.x.push_back(sample.time);
    lift.y.push_back(sample.simulated.z);
    for (std::size_t slot = 0; slot < slots && slot < sample.fingers.size(); ++slot) {
      const motion::FingerSample& finger = sample.fingers[slot];
      const bool present = finger.phase != motion::FingerPhase::kAbsent;
      slip[slot].x.push_back(sample.time);
      slip[slot].y.push_back(present ? finger.slip.norm() : kNaN);
      friction[slot].x.push_back(sample.time);
      friction[slot].y.push_back(finger.normal_force > small_force && mu > 0.0
                                     ? finger.tangential_force / (mu * finger.normal_force)
                                     : kNaN);
    }
  }
  std::vector<Plot> plots;
  plots.push_back(limit_plot("Tilt of the object", "tilt [deg]", bands, {std::move(tilt)},
                             threshold_of(validation, "max_tilt_deg"), "pass threshold"));
  plots.push_back(limit_plot("Lift of the object's base off the floor", "lift [length]", bands,
                             {std::move(lift)}, threshold_of(validation, "max_lift"),
                             "pass threshold"));
  plots.push_back(limit_plot("Slip of each fingertip on its face", "slip [length]", bands,
                             std::move(slip), threshold_of(validation, "max_slip"),
                             "pass threshold"));
  plots.push_back(limit_plot("Friction use: tangential / (mu N) of each fingertip", "friction use",
                             bands, std::move(friction), 1.0, "Coulomb limit"));
  return plots;
}

}  // namespace

ReportPlots make_plots(const MotionTimeline& timeline, const validate::Validation* validation) {
  std::vector<PlotSample> rows =
      timeline.replayed() ? replay_samples(*timeline.trace()) : planned_samples(timeline);
  if (rows.empty()) return {};
  unwrap_headings(rows);
  const std::vector<PlotBand> bands = regrasp_bands(timeline);
  ReportPlots plots;
  plots.pose = pose_plots(rows, bands, "length");
  plots.errors = error_plots(rows, bands, validation);
  plots.forces =
      force_plots(rows, bands, timeline.plan().scene.fingers.max_normal_force, timeline.replayed());
  plots.stability = stability_plots(timeline.plan());
  if (timeline.replayed()) {
    plots.limits = limit_plots(*timeline.trace(), timeline.plan().scene, bands, validation);
  }
  return plots;
}

}  // namespace graspless::report
