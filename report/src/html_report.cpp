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

namespace graspless::report {
namespace {

constexpr double kDegrees = 180.0 / kPi;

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
.note { color: #5a6273; font-style: italic; }
details summary { cursor: pointer; color: #2360cd; margin: 6px 0; }
)css";

std::string pose_text(const Pose& pose) {
  return "(" + format_fixed(pose.x, 2) + ", " + format_fixed(pose.y, 2) + ", " +
         format_fixed(pose.theta * kDegrees, 1) + "&deg;)";
}

std::string face_name(const Body& body, int face) {
  if (face == body.top_face()) return "top";
  if (face == body.bottom_face()) return "bottom";
  if (body.face_count() == 6) {
    static const char* const kBoxFaces[] = {"+x", "-x", "+y", "-y"};
    if (face >= 0 && face < 4) return kBoxFaces[face];
  }
  return "side " + std::to_string(face);
}

std::string finger_text(const Body& body, const PlannedFinger& finger) {
  std::string text =
      "face " + std::to_string(finger.location.face) + " " + face_name(body, finger.location.face) +
      " (" + format_fixed(finger.location.u, 2) + ", " + format_fixed(finger.location.v, 2) + ")";
  return escape_html(text);
}

std::string mode_text(const PlannedFinger& finger) {
  return finger.control.mode == ControlMode::kForce ? "force" : "position";
}

std::string join(const std::vector<std::string>& parts, const std::string& separator) {
  std::string joined;
  for (const std::string& part : parts) {
    if (!joined.empty()) joined += separator;
    joined += part;
  }
  return joined;
}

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

// Planned path length in the planner's metric d and the largest single-step z.
struct PathFigures {
  int moves = 0;
  int regrasps = 0;
  double metric_length = 0.0;
  double planar_length = 0.0;
  double rotation_deg = 0.0;
  double min_z = std::numeric_limits<double>::infinity();
};

PathFigures path_figures(const Plan& plan) {
  PathFigures figures;
  const Eigen::Vector3d& w = plan.scene.planner.weights;
  for (std::size_t i = 1; i < plan.path.size(); ++i) {
    const Waypoint& waypoint = plan.path[i];
    if (waypoint.action == WaypointAction::kRegrasp) ++figures.regrasps;
    if (waypoint.action != WaypointAction::kMove) continue;
    ++figures.moves;
    const Eigen::Vector3d step = pose_difference(plan.path[i - 1].pose, waypoint.pose);
    figures.metric_length += std::sqrt(w.dot(step.cwiseProduct(step)));
    figures.planar_length += step.head<2>().norm();
    figures.rotation_deg += std::fabs(step.z()) * kDegrees;
    if (waypoint.z) figures.min_z = std::min(figures.min_z, *waypoint.z);
  }
  return figures;
}

std::string section(const std::string& id, const std::string& heading, const std::string& body) {
  return "<section id=\"" + id + "\">\n<h2>" + escape_html(heading) + "</h2>\n" + body +
         "</section>\n";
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
  table.add("waypoints", std::to_string(plan.path.size()) + " (" + std::to_string(figures.moves) +
                             " moves, " + std::to_string(figures.regrasps) + " regrasps)");
  table.add("path length", format_number(figures.planar_length) + " units, " +
                               format_number(figures.rotation_deg) + "&deg; of rotation, " +
                               format_number(figures.metric_length) + " in the metric d");
  if (std::isfinite(figures.min_z))
    table.add("smallest step stability z", format_number(figures.min_z));
  table.add("planned duration", format_fixed(timeline.schedule().duration(), 2) + " s");
  if (const sim::Trace* trace = timeline.trace()) {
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
    for (const char* name : {"final_position_error", "final_heading_error_deg",
                             "max_position_error", "max_heading_error_deg"}) {
      if (const auto it = metrics.find(name); it != metrics.end()) {
        table.add(name, format_number(it->second));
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
  for (const auto& [name, value] : validation->metrics) {
    metrics.add_row({escape_html(name), format_number(value)});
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
  return section("plots", "Plots", body);
}

// The fingers a segment works with: those of its moves, or the ones it places.
const std::vector<PlannedFinger>& segment_fingers(const Plan& plan,
                                                  const std::vector<sim::Segment>& segments,
                                                  std::size_t index) {
  const sim::Segment& segment = segments[index];
  const auto waypoint = [&](int i) -> const Waypoint& {
    return plan.path[static_cast<std::size_t>(
        std::clamp<int>(i, 0, static_cast<int>(plan.path.size()) - 1))];
  };
  if (segment.kind != sim::SegmentKind::kMove && index + 1 < segments.size() &&
      segments[index + 1].kind == sim::SegmentKind::kMove) {
    return waypoint(segments[index + 1].first_waypoint).fingers;
  }
  return waypoint(segment.kind == sim::SegmentKind::kHold ? segment.last_waypoint
                                                          : segment.first_waypoint)
      .fingers;
}

// Commanded force range of each force-controlled finger over a move segment.
std::string command_text(const Plan& plan, const sim::Segment& segment,
                         const std::vector<PlannedFinger>& fingers) {
  std::vector<std::string> parts;
  for (std::size_t f = 0; f < fingers.size(); ++f) {
    if (fingers[f].control.mode != ControlMode::kForce) {
      parts.push_back("&ndash;");
      continue;
    }
    double lo = fingers[f].control.normal_force;
    double hi = lo;
    if (segment.kind == sim::SegmentKind::kMove) {
      for (int w = segment.first_waypoint; w <= segment.last_waypoint; ++w) {
        const auto& at = plan.path[static_cast<std::size_t>(w)].fingers;
        if (f < at.size()) {
          lo = std::min(lo, at[f].control.normal_force);
          hi = std::max(hi, at[f].control.normal_force);
        }
      }
    }
    parts.push_back(hi - lo < 5e-3 ? format_fixed(lo, 2)
                                   : format_fixed(lo, 2) + "&ndash;" + format_fixed(hi, 2));
  }
  return join(parts, "<br>");
}

std::string min_z_text(const Plan& plan, const sim::Segment& segment) {
  if (segment.kind != sim::SegmentKind::kMove) return "";
  double lowest = std::numeric_limits<double>::infinity();
  for (int w = segment.first_waypoint; w <= segment.last_waypoint; ++w) {
    const auto& z = plan.path[static_cast<std::size_t>(w)].z;
    if (z) lowest = std::min(lowest, *z);
  }
  return std::isfinite(lowest) ? format_number(lowest) : "";
}

std::string segments_table(const MotionTimeline& timeline, const Body& body) {
  const Plan& plan = timeline.plan();
  const std::vector<sim::Segment>& segments = timeline.schedule().segments();
  HtmlTable table({"segment", "action", "time [s]", "waypoints", "fingers (face, u, v)", "modes",
                   "commanded force", "min z"},
                  "numbers");
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const sim::Segment& segment = segments[i];
    const std::vector<PlannedFinger>& fingers = segment_fingers(plan, segments, i);
    std::vector<std::string> places;
    std::vector<std::string> modes;
    for (const PlannedFinger& finger : fingers) {
      places.push_back(finger_text(body, finger));
      modes.push_back(mode_text(finger));
    }
    const std::string waypoints = segment.first_waypoint == segment.last_waypoint
                                      ? std::to_string(segment.first_waypoint)
                                      : std::to_string(segment.first_waypoint) + "&ndash;" +
                                            std::to_string(segment.last_waypoint);
    table.add_row(
        {std::to_string(segment.index), sim::to_string(segment.kind),
         format_fixed(segment.start_time, 2) + "&ndash;" + format_fixed(segment.end_time, 2),
         waypoints, join(places, "<br>"), join(modes, "<br>"), command_text(plan, segment, fingers),
         min_z_text(plan, segment)});
  }
  return table.html();
}

std::string waypoints_table(const Plan& plan, const Body& body) {
  HtmlTable table(
      {"#", "action", "x", "y", "theta [deg]", "fingers (face, u, v, mode, force)", "z"},
      "numbers");
  for (std::size_t i = 0; i < plan.path.size(); ++i) {
    const Waypoint& waypoint = plan.path[i];
    std::vector<std::string> fingers;
    for (const PlannedFinger& finger : waypoint.fingers) {
      std::string text = finger_text(body, finger);
      text.append(" ").append(mode_text(finger));
      if (finger.control.mode == ControlMode::kForce) {
        text.append(" ").append(format_fixed(finger.control.normal_force, 2));
      }
      fingers.push_back(text);
    }
    table.add_row({std::to_string(i), to_string(waypoint.action), format_fixed(waypoint.pose.x, 3),
                   format_fixed(waypoint.pose.y, 3),
                   format_fixed(waypoint.pose.theta * kDegrees, 2), join(fingers, "; "),
                   waypoint.z ? format_number(*waypoint.z) : ""});
  }
  return table.html();
}

std::string plan_section(const MotionTimeline& timeline) {
  const Plan& plan = timeline.plan();
  const Body body(plan.scene.object);
  std::string html =
      "<p>Segments of the replay schedule: the fingers settle, runs of moves with the same fingers "
      "and modes, regrasps (fingers lift, travel and press on) and a final hold. Commanded forces "
      "are those of the force-controlled fingers (range over the segment's moves). Segments are "
      "numbered from 0, as in the trace and the validation.</p>\n" +
      segments_table(timeline, body) + "<details><summary>All " + std::to_string(plan.path.size()) +
      " waypoints</summary>\n" + waypoints_table(plan, body) + "</details>\n";
  return section("plan", "Plan", html);
}

std::string vector_text(const Eigen::Vector3d& v) {
  return format_number(v.x()) + " &times; " + format_number(v.y()) + " &times; " +
         format_number(v.z());
}

std::string scene_section(const Scene& scene) {
  KeyValueTable table;
  const ObjectSpec& object = scene.object;
  if (object.shape == ShapeKind::kBox) {
    table.add("object", "box " + vector_text(object.size) + ", mass " + format_number(object.mass));
  } else {
    std::vector<std::string> vertices;
    for (const Eigen::Vector2d& v : object.polygon) {
      vertices.push_back("(" + format_number(v.x()) + ", " + format_number(v.y()) + ")");
    }
    table.add("object", "prism, footprint " + join(vertices, " ") + ", height " +
                            format_number(object.height) + ", mass " + format_number(object.mass));
  }
  const FingerSpec& fingers = scene.fingers;
  table.add("fingers", std::to_string(fingers.count) + " spheres of radius " +
                           format_number(fingers.radius) + ", max normal force " +
                           format_number(fingers.max_normal_force) + ", edge margin " +
                           format_number(fingers.edge_margin));
  table.add("friction", "object&ndash;floor " + format_number(scene.friction.object_floor) +
                            ", object&ndash;finger " + format_number(scene.friction.object_finger) +
                            ", " + std::to_string(scene.friction.cone_edges) + " cone edges");
  table.add("gravity", format_number(scene.gravity));
  table.add("field", format_number(scene.field.x()) + " &times; " + format_number(scene.field.y()));
  table.add("start", pose_text(scene.start));
  table.add("goal", pose_text(scene.goal));
  const PlannerParams& p = scene.planner;
  table.add("planner", "profile " + escape_html(p.profile) + ", z_min " + format_number(p.z_min) +
                           ", weights (" + format_number(p.weights.x()) + ", " +
                           format_number(p.weights.y()) + ", " + format_number(p.weights.z()) +
                           "), step " + format_number(p.step) + ", P_regrasp " +
                           format_number(p.p_regrasp) + ", goal bias " +
                           format_number(p.goal_bias) + ", R_f " + format_number(p.R_f) + ", M_f " +
                           std::to_string(p.M_f) + ", initial candidates " +
                           std::to_string(p.initial_candidates) + ", max iterations " +
                           std::to_string(p.max_iterations) + ", time limit " +
                           format_number(p.time_limit_s) + " s, seed " + std::to_string(p.seed));
  std::string html = table.html();
  if (scene.obstacles.empty()) {
    html += "<p>No obstacles.</p>\n";
  } else {
    HtmlTable obstacles({"obstacle", "centre", "size", "yaw [deg]"}, "numbers");
    for (std::size_t i = 0; i < scene.obstacles.size(); ++i) {
      const Obstacle& o = scene.obstacles[i];
      obstacles.add_row(
          {std::to_string(i + 1),
           "(" + format_number(o.center.x()) + ", " + format_number(o.center.y()) + ")",
           vector_text(o.size), format_number(o.yaw * kDegrees)});
    }
    html += obstacles.html();
  }
  return section("scene", "Scene", html);
}

std::string planner_section(const Plan& plan) {
  const PlanStats& s = plan.stats;
  KeyValueTable table;
  table.add("status", plan.reached ? "reached" : "failed (" + escape_html(plan.reason) + ")");
  table.add("seed", std::to_string(plan.seed));
  table.add("profile", escape_html(plan.profile));
  table.add("CPU time", format_number(s.cpu_time_s) + " s");
  table.add("regrasps", std::to_string(s.regrasps));
  table.add("candidates per face", format_number(s.candidates_per_face));
  table.add("samples (RANDOM_STATE calls)", std::to_string(s.samples));
  table.add("iterations", std::to_string(s.iterations));
  table.add("tree nodes", std::to_string(s.tree_nodes));
  table.add("step checks", std::to_string(s.step_checks));
  table.add("LP solves", std::to_string(s.lp_solves));
  return section("planner-statistics", "Planner statistics", table.html());
}

std::string replay_section(const MotionTimeline& timeline) {
  const sim::Trace* trace = timeline.trace();
  if (trace == nullptr) {
    return section(
        "replay", "Replay",
        "<p class=\"note\">No replay trace was given; pictures and plots show the planned "
        "motion at the replay's timing.</p>\n");
  }
  KeyValueTable table;
  table.add("completed", trace->completed ? "yes" : "no: " + escape_html(trace->stop_reason));
  if (trace->blow_up) {
    table.add("blow-up", escape_html(trace->blow_up->reason) +
                             " at t = " + format_fixed(trace->blow_up->time, 3) + " s (segment " +
                             std::to_string(trace->blow_up->segment) + ")");
  }
  table.add("simulated time", format_fixed(trace->stats.sim_time_s, 2) + " s in " +
                                  format_fixed(trace->stats.wall_time_s, 2) + " s wall clock, " +
                                  format_fixed(trace->stats.cpu_time_s, 2) + " s CPU (" +
                                  format_number(trace->stats.cpu_speed(), 3) +
                                  "&times; real time per CPU second)");
  table.add("time step", format_number(trace->time_step) + " s, " +
                             std::to_string(trace->stats.ticks) + " ticks");
  table.add("solver iterations", std::to_string(trace->solver_iterations));
  table.add("samples", std::to_string(trace->samples.size()) + " at " +
                           format_number(trace->sample_rate) + " Hz");
  table.add("contact tolerance", format_number(trace->contact_tolerance));
  table.add("move speed", format_number(trace->schedule.speed) + " d-units per second");
  return section("replay", "Replay", table.html());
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
