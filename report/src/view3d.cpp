#include "view3d.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "graspless/model/body.hpp"
#include "graspless/model/obstacle.hpp"
#include "graspless/model/pose.hpp"
#include "graspless/render/scene_draw_list.hpp"
#include "graspless/report/html_writer.hpp"

namespace graspless::report {
namespace {

using nlohmann::json;

// A tenth of a millimetre on a field in metres, a ten-thousandth of a unit anyway: far finer than
// a pixel, and it keeps the numbers short.
double rounded(double value) { return std::round(value * 1e4) / 1e4; }

json rounded_array(std::initializer_list<double> values) {
  json array = json::array();
  for (const double value : values) array.push_back(rounded(value));
  return array;
}

// What the replay measured at a finger: none without a trace.
struct MeasuredFriction {
  double magnitude = 0.0;                           // mean of the friction force's magnitude
  Eigen::Vector3d force = Eigen::Vector3d::Zero();  // mean friction force on the object
};

json finger_frame(const MotionTimeline& timeline, const Body& body, const MotionState& state,
                  int slot, const MeasuredFriction& friction) {
  const FingerState& finger = state.fingers[static_cast<std::size_t>(slot)];
  if (!finger.present || !finger.mode) {
    return json::array({0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0});
  }
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  const motion::FingerTarget target = timeline.schedule().finger_target(slot, state.time);
  if (target.finger) {
    const Eigen::Isometry3d object = pose6_transform(state.object);
    normal = object.linear() * body.face(target.finger->location.face).normal;
  }
  const int mode = *finger.mode == ControlMode::kForce ? 2 : 1;
  return json::array({mode, finger.on_face ? 1 : 0, rounded(finger.center.x()),
                      rounded(finger.center.y()), rounded(finger.center.z()), rounded(normal.x()),
                      rounded(normal.y()), rounded(normal.z()), rounded(finger.normal_force),
                      rounded(friction.magnitude), rounded(friction.force.x()),
                      rounded(friction.force.y()), rounded(friction.force.z())});
}

std::string read_file(const std::filesystem::path& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) return {};
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

json faces_json(const std::vector<std::vector<Eigen::Vector3d>>& faces) {
  json array = json::array();
  for (const std::vector<Eigen::Vector3d>& face : faces) {
    json corners = json::array();
    for (const Eigen::Vector3d& corner : face) {
      corners.push_back(rounded_array({corner.x(), corner.y(), corner.z()}));
    }
    array.push_back(std::move(corners));
  }
  return array;
}

// Inline script text must not close its own element.
std::string script_safe(std::string text) {
  for (std::size_t at = text.find("</script"); at != std::string::npos;
       at = text.find("</script", at + 2)) {
    text.replace(at, 2, "<\\/");
  }
  return text;
}

}  // namespace

json view3d_data(const MotionTimeline& timeline) {
  const Plan& plan = timeline.plan();
  const Scene& scene = plan.scene;
  const Body body(scene.object);
  // Every face as its corners, counter-clockwise about its outward normal: one description for
  // boxes, prisms and polyhedra. The obstacles' in the world frame, the object's in its own.
  json obstacles = json::array();
  for (const Obstacle& o : scene.obstacles)
    obstacles.push_back(faces_json(obstacle_world_faces(o)));
  std::vector<std::vector<Eigen::Vector3d>> object_faces;
  for (int face = 0; face < body.face_count(); ++face) {
    object_faces.push_back(body.face_corners(face));
  }
  json faces = faces_json(object_faces);
  json segments = json::array();
  for (const motion::Segment& s : timeline.segments()) {
    segments.push_back({rounded(s.start_time), rounded(s.end_time), motion::to_string(s.kind)});
  }
  // Frames at the trace's samples (every few of them) for a replay, else at the same spacing
  // through the planned motion.
  const motion::Trace* trace = timeline.trace();
  const std::size_t available =
      trace != nullptr ? trace->samples.size()
                       : static_cast<std::size_t>(std::ceil(timeline.duration() * 10.0)) + 1;
  const std::size_t stride =
      std::max<std::size_t>(1, (available + kView3dMaxFrames - 1) / kView3dMaxFrames);
  json times = json::array();
  json objects = json::array();
  json planned = json::array();
  json fingers = json::array();
  for (std::size_t i = 0; i < available; i += stride) {
    const double t = trace != nullptr
                         ? trace->samples[i].time
                         : std::min(timeline.duration(), static_cast<double>(i) / 10.0);
    const MotionState state = timeline.at(t);
    times.push_back(rounded(t));
    const motion::Pose6& p = state.object;
    objects.push_back(rounded_array({p.x, p.y, p.z, p.roll, p.pitch, p.yaw}));
    planned.push_back(rounded_array({state.planned.x, state.planned.y, state.planned.yaw}));
    json frame = json::array();
    for (int s = 0; s < static_cast<int>(state.fingers.size()); ++s) {
      MeasuredFriction friction;
      if (trace != nullptr && static_cast<std::size_t>(s) < trace->samples[i].fingers.size()) {
        const motion::FingerSample& measured =
            trace->samples[i].fingers[static_cast<std::size_t>(s)];
        friction = {measured.tangential_force, measured.friction};
      }
      frame.push_back(finger_frame(timeline, body, state, s, friction));
    }
    fingers.push_back(std::move(frame));
  }
  return {{"field", rounded_array({scene.field.x(), scene.field.y()})},
          // The snapshots' grid, so that view and pictures read alike.
          {"grid", render::scene_backdrop(scene).floor->grid_spacing},
          {"obstacles", std::move(obstacles)},
          {"faces", std::move(faces)},
          {"radius", scene.fingers.radius},
          {"mu", scene.friction.object_finger},
          {"max_force", scene.fingers.max_normal_force},
          {"replayed", timeline.replayed()},
          {"segments", std::move(segments)},
          {"times", std::move(times)},
          {"object", std::move(objects)},
          {"planned", std::move(planned)},
          {"fingers", std::move(fingers)}};
}

View3d view3d_section(const MotionTimeline& timeline,
                      const std::filesystem::path& three_directory) {
  View3d view;
  const std::filesystem::path three = three_directory / "three.min.js";
  const std::filesystem::path orbit = three_directory / "examples/js/controls/OrbitControls.js";
  const std::string three_text = read_file(three);
  const std::string orbit_text = read_file(orbit);
  if (three_text.empty() || orbit_text.empty()) {
    view.note = "No 3D view: " + (three_text.empty() ? three : orbit).string() +
                " could not be read (install the Debian package libjs-three).";
    return view;
  }
  view.html =
      "<div class=\"view3d\"><canvas id=\"view3d-canvas\"></canvas>\n"
      "<div class=\"view3d-controls\"><button id=\"view3d-play\" type=\"button\">play</button>"
      " <label>speed <select id=\"view3d-speed\"><option value=\"1\">1x</option>"
      "<option value=\"5\">5x</option><option value=\"10\" selected>10x</option>"
      "<option value=\"30\">30x</option></select></label>"
      " <input id=\"view3d-time\" type=\"range\" min=\"0\" max=\"0\" value=\"0\" step=\"1\">"
      "<div id=\"view3d-marks\" class=\"view3d-marks\"></div></div>\n"
      "<p id=\"view3d-readout\" class=\"note\"></p><pre id=\"view3d-selftest\" "
      "hidden></pre></div>\n"
      "<p class=\"note\">Drag to orbit, scroll to zoom. The object is where the " +
      std::string(timeline.replayed() ? "replay" : "plan") +
      " had it, the green ghost where the plan had it; fingertips are blue (position control) or "
      "red (force control), faded while off their face. Dark arrows show the measured normal "
      "force on the object, orange arrows the measured friction force along the face (both on "
      "one scale), cones the friction cone (mu = " +
      format_number(timeline.plan().scene.friction.object_finger, 3) +
      ") at each contact, turning red as the friction used nears the limit.</p>\n"
      "<script type=\"application/json\" id=\"view3d-data\">" +
      script_safe(view3d_data(timeline).dump()) + "</script>\n<script>" + script_safe(three_text) +
      "</script>\n<script>" + script_safe(orbit_text) + "</script>\n<script>" +
      script_safe(kView3dScript) + "</script>\n";
  return view;
}

}  // namespace graspless::report
