#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "graspless/model/body.hpp"
#include "graspless/report/html_writer.hpp"
#include "report_sections.hpp"

namespace graspless::report {
namespace {

// Faces whose outward normal is an axis are named by it (a box's +x, -x, +y, -y), the others
// by their kind.
std::string face_name(const Body& body, int face) {
  if (face == body.top_face()) return "top";
  if (face == body.bottom_face()) return "bottom";
  const Eigen::Vector3d& n = body.face(face).normal;
  constexpr double kAxis = 1.0 - 1e-9;
  if (n.x() > kAxis) return "+x";
  if (n.x() < -kAxis) return "-x";
  if (n.y() > kAxis) return "+y";
  if (n.y() < -kAxis) return "-y";
  return std::abs(n.z()) < 1e-9 ? "side" : "slanted";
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

// The fingers a segment works with: those of its moves, or the ones it places.
const std::vector<PlannedFinger>& segment_fingers(const Plan& plan,
                                                  const std::vector<motion::Segment>& segments,
                                                  std::size_t index) {
  const motion::Segment& segment = segments[index];
  const auto waypoint = [&](int i) -> const Waypoint& {
    return plan.path[static_cast<std::size_t>(
        std::clamp<int>(i, 0, static_cast<int>(plan.path.size()) - 1))];
  };
  if (segment.kind != motion::SegmentKind::kMove && index + 1 < segments.size() &&
      segments[index + 1].kind == motion::SegmentKind::kMove) {
    return waypoint(segments[index + 1].first_waypoint).fingers;
  }
  return waypoint(segment.kind == motion::SegmentKind::kHold ? segment.last_waypoint
                                                             : segment.first_waypoint)
      .fingers;
}

// Commanded force range of each force-controlled finger over a move segment.
std::string command_text(const Plan& plan, const motion::Segment& segment,
                         const std::vector<PlannedFinger>& fingers) {
  std::vector<std::string> parts;
  for (std::size_t f = 0; f < fingers.size(); ++f) {
    if (fingers[f].control.mode != ControlMode::kForce) {
      parts.push_back("&ndash;");
      continue;
    }
    double lo = fingers[f].control.normal_force;
    double hi = lo;
    if (segment.kind == motion::SegmentKind::kMove) {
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

std::string min_z_text(const Plan& plan, const motion::Segment& segment) {
  if (segment.kind != motion::SegmentKind::kMove) return "";
  double lowest = std::numeric_limits<double>::infinity();
  for (int w = segment.first_waypoint; w <= segment.last_waypoint; ++w) {
    const auto& z = plan.path[static_cast<std::size_t>(w)].z;
    if (z) lowest = std::min(lowest, *z);
  }
  return std::isfinite(lowest) ? format_number(lowest) : "";
}

std::string segments_table(const MotionTimeline& timeline, const Body& body) {
  const Plan& plan = timeline.plan();
  const std::vector<motion::Segment>& segments = timeline.schedule().segments();
  HtmlTable table({"segment", "action", "time [s]", "waypoints", "fingers (face, u, v)", "modes",
                   "commanded force", "min z"},
                  "numbers");
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const motion::Segment& segment = segments[i];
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
        {std::to_string(segment.index), motion::to_string(segment.kind),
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

std::string vector_text(const Eigen::Vector3d& v) {
  return format_number(v.x()) + " &times; " + format_number(v.y()) + " &times; " +
         format_number(v.z());
}

// A box's side lengths; a polyhedron's corner count and the extent of its corners.
std::string obstacle_size_text(const Obstacle& obstacle) {
  if (!obstacle.is_polyhedron()) return vector_text(obstacle.size);
  Eigen::AlignedBox3d extent;
  for (const Eigen::Vector3d& v : obstacle.vertices) extent.extend(v);
  return "polyhedron, " + std::to_string(obstacle.vertices.size()) + " points, extent " +
         vector_text(extent.sizes());
}

}  // namespace

std::string section(const std::string& id, const std::string& heading, const std::string& body) {
  return "<section id=\"" + id + "\">\n<h2>" + escape_html(heading) + "</h2>\n" + body +
         "</section>\n";
}

std::string tuple_text(const std::vector<std::string>& parts) {
  // Appended rather than "(" + ...: GCC 12 reports a false -Wrestrict on that form here.
  std::string text = "(";
  text += join(parts, ", ");
  text += ")";
  return text;
}

std::string pose_text(const Pose& pose) {
  return tuple_text({format_fixed(pose.x, 2), format_fixed(pose.y, 2),
                     format_fixed(pose.theta * kDegrees, 1) + "&deg;"});
}

std::string join(const std::vector<std::string>& parts, const std::string& separator) {
  std::string joined;
  for (const std::string& part : parts) {
    if (!joined.empty()) joined += separator;
    joined += part;
  }
  return joined;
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

std::string scene_section(const Scene& scene) {
  KeyValueTable table;
  const ObjectSpec& object = scene.object;
  if (object.shape == ShapeKind::kBox) {
    table.add("object", "box " + vector_text(object.size) + ", mass " + format_number(object.mass));
  } else if (object.shape == ShapeKind::kPolyhedron) {
    const Body body(object);
    table.add("object", "convex polyhedron of " + std::to_string(object.vertices.size()) +
                            " points, " + std::to_string(body.face_count()) + " faces, height " +
                            format_number(object.object_height()) + ", mass " +
                            format_number(object.mass));
  } else {
    std::vector<std::string> vertices;
    for (const Eigen::Vector2d& v : object.polygon) {
      vertices.push_back(tuple_text({format_number(v.x()), format_number(v.y())}));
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
      obstacles.add_row({std::to_string(i + 1),
                         tuple_text({format_number(o.center.x()), format_number(o.center.y())}),
                         obstacle_size_text(o), format_number(o.yaw * kDegrees)});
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
  const motion::Trace* trace = timeline.trace();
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

}  // namespace graspless::report
