#include "graspless/report/html_report.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "graspless/model/body.hpp"
#include "graspless/model/pose.hpp"
#include "graspless/model/version.hpp"
#include "graspless/report/html_writer.hpp"
#include "plot_data.hpp"
#include "report_sections.hpp"

namespace graspless::report {
namespace {

const char* const kStyle = R"css(
body { font: 14px/1.45 system-ui, -apple-system, "Segoe UI", Roboto, sans-serif; color: #1d2330;
       margin: 0 auto; max-width: 1320px; padding: 0 24px 48px; background: #fafbfc; }
header { padding: 18px 0 8px; border-bottom: 1px solid #d8dde6; margin-bottom: 8px; }
h1 { font-size: 24px; margin: 0 0 6px; }
h2 { font-size: 19px; margin: 28px 0 10px; padding-bottom: 4px; border-bottom: 1px solid #e3e7ee; }
h3 { font-size: 15px; margin: 18px 0 6px; }
nav a { margin-right: 14px; color: #2360cd; text-decoration: none; }
.badge { display: inline-block; padding: 3px 10px; border-radius: 4px; font-weight: 600;
         margin-right: 10px; color: #fff; }
.badge.pass { background: #1f8a4c; } .badge.fail { background: #c0392b; }
.badge.none { background: #7a8394; }
.warnings { background: #fff4d6; border: 1px solid #e8c35a; padding: 8px 14px; border-radius: 4px; }
table { border-collapse: collapse; margin: 6px 0 12px; background: #fff; }
th, td { border: 1px solid #dfe3ea; padding: 3px 8px; text-align: left; vertical-align: top; }
thead th { background: #eef1f6; position: sticky; top: 0; }
table.kv th { background: #f3f5f9; font-weight: 600; white-space: nowrap; }
td.num, table.numbers td { font-variant-numeric: tabular-nums; }
tr.fail td { background: #fde8e6; }
.grid2 { display: grid; grid-template-columns: repeat(auto-fit, minmax(420px, 1fr)); gap: 16px; }
figure { margin: 0; background: #fff; border: 1px solid #dfe3ea; border-radius: 4px; padding: 8px; }
figure img, video { width: 100%; height: auto; display: block; }
video { max-width: 1280px; }
.plots { display: grid; grid-template-columns: repeat(auto-fit, minmax(600px, 1fr)); gap: 10px; }
figcaption { font-size: 13px; color: #4a5263; margin-top: 4px; }
svg.plot { width: 100%; height: auto; background: #fff; display: block;
           border: 1px solid #dfe3ea; border-radius: 4px; }
svg.plot text { font: 12px system-ui, sans-serif; fill: #333; }
svg.plot text.title { font-weight: 600; font-size: 13px; }
svg.plot .grid { stroke: #e6e9ef; stroke-width: 1; }
svg.plot .axes { fill: none; stroke: #8a93a3; stroke-width: 1; }
svg.plot .series { fill: none; stroke-width: 1.6; stroke-linejoin: round; }
svg.plot .band { fill: #e9e4f5; }
.view3d canvas { width: 100%; display: block; background: #eceff4; border: 1px solid #d5d9e0; }
.view3d-controls { display: flex; gap: 10px; align-items: center; flex-wrap: wrap; margin: 6px 0; }
.view3d-controls input[type=range] { flex: 1; min-width: 200px; }
.view3d-marks { position: relative; height: 6px; width: 100%; background: #e6e9ef; }
.view3d-marks .mark { position: absolute; top: 0; height: 6px; }
.view3d-marks .mark.regrasp { background: #9467bd; }
.view3d-marks .mark.move { background: #9fb7e6; }
svg.plot rect.hover { fill: transparent; }
svg.plot rect.hover:hover { fill: rgba(35, 96, 205, 0.08); }
.note { color: #5a6273; font-style: italic; }
details summary { cursor: pointer; color: #2360cd; margin: 6px 0; }
)css";

std::string verdict_badge(const validate::Validation* validation) {
  if (validation == nullptr) return "<span class=\"badge none\">not validated</span>";
  return validation->passed ? "<span class=\"badge pass\">validation passed</span>"
                            : "<span class=\"badge fail\">validation failed</span>";
}

std::string plan_badge(const Plan& plan) {
  return plan.reached
             ? "<span class=\"badge pass\">goal reached</span>"
             : "<span class=\"badge fail\">no plan: " + escape_html(plan.reason) + "</span>";
}

// The path's measure (length in d, rotation, moves, regrasps), its length on the floor and its
// smallest step z.
struct PathFigures {
  PathMeasure measure;
  double planar_length = 0.0;
  double min_z = std::numeric_limits<double>::infinity();
};

PathFigures path_figures(const Plan& plan) {
  PathFigures figures;
  figures.measure = measure_path(plan.path, plan.scene.planner.weights);
  for (std::size_t i = 1; i < plan.path.size(); ++i) {
    const Waypoint& waypoint = plan.path[i];
    if (waypoint.action != WaypointAction::kMove) continue;
    figures.planar_length += pose_difference(plan.path[i - 1].pose, waypoint.pose).head<2>().norm();
    if (waypoint.z) figures.min_z = std::min(figures.min_z, *waypoint.z);
  }
  return figures;
}

std::string header_html(const MotionTimeline& timeline, const ReportContent& content) {
  std::string html =
      "<header>\n<h1>" + escape_html(content.title) + "</h1>\n<p>" + plan_badge(timeline.plan()) +
      verdict_badge(content.validation) +
      (timeline.replayed() ? "replayed in Bullet" : "planned motion only (no replay)") +
      "</p>\n<nav>";
  for (const auto& [id, name] :
       std::vector<std::pair<std::string, std::string>>{{"summary", "Summary"},
                                                        {"validation", "Validation"},
                                                        {"view3d", "3D view"},
                                                        {"snapshots", "Snapshots"},
                                                        {"video", "Video"},
                                                        {"plots", "Plots"},
                                                        {"plan", "Plan"},
                                                        {"scene", "Scene"},
                                                        {"planner-statistics", "Planner"},
                                                        {"replay", "Replay"}}) {
    html += "<a href=\"#" + id + "\">" + name + "</a>";
  }
  html += "</nav>\n</header>\n";
  if (!content.warnings.empty()) {
    html += "<div class=\"warnings\"><strong>Warnings</strong><ul>";
    for (const std::string& warning : content.warnings) {
      html += "<li>" + escape_html(warning) + "</li>";
    }
    html += "</ul></div>\n";
  }
  return html;
}

std::string summary_section(const MotionTimeline& timeline, const ReportContent& content) {
  const Plan& plan = timeline.plan();
  const PathFigures figures = path_figures(plan);
  KeyValueTable table;
  for (const auto& [name, value] : content.inputs) table.add(name, escape_html(value));
  table.add("plan",
            plan.reached ? "goal reached" : "goal not reached (" + escape_html(plan.reason) + ")");
  table.add("start \xE2\x86\x92 goal",
            pose_text(plan.scene.start) + " &rarr; " + pose_text(plan.scene.goal));
  table.add("waypoints", std::to_string(plan.path.size()) + " (" +
                             std::to_string(figures.measure.moves) + " moves, " +
                             std::to_string(figures.measure.regrasps) + " regrasps)");
  table.add("path length", format_number(figures.planar_length) + " units, " +
                               format_number(figures.measure.rotation * kDegrees) +
                               "&deg; of rotation, " + format_number(figures.measure.length) +
                               " in the metric d");
  if (std::isfinite(figures.min_z))
    table.add("smallest step stability z", format_number(figures.min_z));
  table.add("planned duration", format_fixed(timeline.schedule().duration(), 2) + " s");
  if (const motion::Trace* trace = timeline.trace()) {
    table.add("replay",
              format_fixed(timeline.duration(), 2) + " s simulated" +
                  (trace->completed ? "" : ", stopped early: " + escape_html(trace->stop_reason)));
  }
  if (content.validation != nullptr) {
    const auto& metrics = content.validation->metrics;
    table.add(
        "validation",
        content.validation->passed
            ? "passed"
            : "failed (" + std::to_string(content.validation->failed_checks().size()) + " checks)");
    using validate::Metric;
    for (const Metric metric : {Metric::kFinalPositionError, Metric::kFinalHeadingErrorDeg,
                                Metric::kMaxPositionError, Metric::kMaxHeadingErrorDeg}) {
      if (const auto it = metrics.find(metric); it != metrics.end()) {
        table.add(std::string(validate::metric_name(metric)), format_number(it->second));
      }
    }
  }
  return section("summary", "Summary", table.html());
}

std::string validation_section(const ReportContent& content) {
  const validate::Validation* validation = content.validation;
  if (validation == nullptr) {
    return section("validation", "Validation",
                   "<p class=\"note\">Not validated: no validation was given (graspless verify "
                   "replays and validates a plan).</p>\n");
  }
  std::string body = "<p>" + verdict_badge(validation) + "</p>\n";
  const std::vector<validate::Check> failed = validation->failed_checks();
  if (!failed.empty()) {
    body += "<p>Failed checks:</p><ul>";
    for (const validate::Check& check : failed) {
      body += "<li><strong>" + escape_html(check.name) +
              "</strong> = " + format_number(check.value) + " &gt; " +
              format_number(check.threshold) + " (segment " + std::to_string(check.segment) +
              ", t = " + format_fixed(check.time, 2) + " s)</li>";
    }
    body += "</ul>\n";
  }
  HtmlTable checks({"check", "value", "threshold", "result", "segment", "time [s]"}, "numbers");
  for (const validate::Check& check : validation->checks) {
    checks.add_row({escape_html(check.name), format_number(check.value),
                    format_number(check.threshold), check.passed ? "pass" : "<strong>FAIL</strong>",
                    std::to_string(check.segment), format_fixed(check.time, 2)},
                   check.passed ? "" : "fail");
  }
  HtmlTable metrics({"metric", "value"}, "numbers");
  for (const auto& [metric, value] : validation->metrics) {
    metrics.add_row({std::string(validate::metric_name(metric)), format_number(value)});
  }
  body += "<div class=\"grid2\"><div><h3>Checks</h3>" + checks.html() +
          "</div><div><h3>Metrics</h3>" + metrics.html() + "</div></div>\n";
  return section("validation", "Validation", body);
}

std::string image_figure(const std::string& link, const std::string& caption) {
  return "<figure><a href=\"" + escape_html(link) + "\"><img src=\"" + escape_html(link) +
         "\" alt=\"" + escape_html(caption) + "\" loading=\"lazy\"></a><figcaption>" +
         escape_html(caption) + "</figcaption></figure>\n";
}

std::string snapshots_section(const ReportContent& content) {
  if (content.snapshots.empty()) {
    return section("snapshots", "Snapshots", "<p class=\"note\">No snapshots were rendered.</p>\n");
  }
  std::string body;
  for (const SnapshotLinks& snapshot : content.snapshots) {
    const std::string when =
        snapshot.moment.title + ", t = " + format_fixed(snapshot.moment.time, 2) + " s";
    body += "<h3>" + escape_html(when) + "</h3>\n<div class=\"grid2\">" +
            image_figure(snapshot.perspective, snapshot.moment.title + ": perspective view") +
            image_figure(snapshot.top, snapshot.moment.title + ": top view") + "</div>\n";
  }
  return section("snapshots", "Snapshots", body);
}

std::string video_section(const MotionTimeline& timeline, const ReportContent& content) {
  if (!content.video) {
    const std::string note = content.video_note.empty() ? "No video was made." : content.video_note;
    return section("video", "Video", "<p class=\"note\">" + escape_html(note) + "</p>\n");
  }
  const std::string link = escape_html(*content.video);
  std::string speed = "real time";
  if (std::fabs(content.video_playback_speed - 1.0) > 1e-9) {
    speed = format_number(content.video_playback_speed, 3) + "&times; real time";
  }
  return section("video", "Video",
                 std::string("<p>") +
                     (timeline.replayed() ? "The replay in Bullet" : "The planned motion") +
                     " (H.264, " + std::to_string(content.video_frames_per_second) + " fps, " +
                     speed + "; <a href=\"" + link + "\">" + link + "</a>).</p>\n" +
                     "<video controls preload=\"metadata\" src=\"" + link + "\"></video>\n");
}

// One group of plots, two to a row on wide screens.
std::string plot_group(const std::vector<Plot>& plots) {
  if (plots.empty()) return "";
  std::string html = "<div class=\"plots\">\n";
  for (const Plot& plot : plots) html += svg_plot(plot);
  return html + "</div>\n";
}

std::string plots_section(const MotionTimeline& timeline, const validate::Validation* validation) {
  const ReportPlots plots = make_plots(timeline, validation);
  std::string body = "<h3>Pose: planned" +
                     std::string(timeline.replayed() ? " against simulated" : "") + "</h3>\n";
  body += plot_group(plots.pose);
  body += "<h3>Position and heading error</h3>\n";
  if (plots.errors.empty()) {
    body += "<p class=\"note\">No replay trace: errors need a replay (graspless verify).</p>\n";
  }
  body += plot_group(plots.errors);
  body += "<h3>Finger normal forces" +
          std::string(timeline.replayed() ? " against commands" : " (commands)") + "</h3>\n";
  if (!timeline.replayed()) {
    body +=
        "<p class=\"note\">Planned commands of force-controlled fingers; position-controlled "
        "fingers take whatever force is needed, which only a replay shows.</p>\n";
  }
  body += plot_group(plots.forces);
  body += "<h3>Stability along the path</h3>\n";
  if (plots.stability.empty()) {
    body += "<p class=\"note\">The plan records no z (it has no moves).</p>\n";
  }
  body += plot_group(plots.stability);
  body += "<h3>Tilt, lift, slip and friction use against their limits</h3>\n";
  if (plots.limits.empty()) {
    body += "<p class=\"note\">No replay trace: these are measured in a replay.</p>\n";
  } else {
    body +=
        "<p class=\"note\">Friction use is the fingertip's tangential force over mu times its "
        "normal force, each averaged over a trace sample, shown while the finger presses with "
        "more than 1 % of the largest normal force. The replay's friction holds the contact "
        "within mu times the normal force of the step before, so while the normal force falls "
        "(a finger unloading or lifting off) the ratio can pass 1 for a moment without any "
        "slip: read it together with the slip plot.</p>\n";
  }
  body += plot_group(plots.limits);
  return section("plots", "Plots", body);
}

// Which build wrote the report, when and from which command, so a report found later can be
// traced to its run.
std::string footer_html(const ReportContent& content) {
  std::string note = "Written by graspless " + escape_html(version_string());
  if (!content.written_at.empty()) note += " on " + escape_html(content.written_at);
  note += ".";
  if (!content.command_line.empty()) {
    note += "<br>Command: <code>" + escape_html(content.command_line) + "</code>";
  }
  return "<footer><p class=\"note\">" + note + "</p></footer>\n</body>\n</html>\n";
}

}  // namespace

std::string report_html(const MotionTimeline& timeline, const ReportContent& content) {
  const Plan& plan = timeline.plan();
  std::string html =
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
      "<title>" +
      escape_html(content.title) + "</title>\n<style>" + kStyle + "</style>\n</head>\n<body>\n";
  html += header_html(timeline, content);
  html += summary_section(timeline, content);
  html += validation_section(content);
  html += section("view3d", "3D view",
                  content.view3d_html.empty()
                      ? "<p class=\"note\">" + escape_html(content.view3d_note) + "</p>\n"
                      : content.view3d_html);
  html += snapshots_section(content);
  html += video_section(timeline, content);
  html += plots_section(timeline, content.validation);
  html += plan_section(timeline);
  html += scene_section(plan.scene);
  html += planner_section(plan);
  html += replay_section(timeline);
  html += footer_html(content);
  return html;
}

}  // namespace graspless::report
