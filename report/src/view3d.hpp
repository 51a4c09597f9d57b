#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "graspless/report/timeline.hpp"

namespace graspless::report {

// The view's own script (report/src/view3d_script.js, compiled in).
extern const char* const kView3dScript;

// At most this many frames of the motion go into the report: enough to scrub smoothly, few
// enough that a long replay stays a few hundred kilobytes.
inline constexpr int kView3dMaxFrames = 1500;

// What the view draws: the scene, the object's footprint and height, and per frame the object's
// (simulated or planned) pose, the planned pose and every finger's mode, contact, centre, face
// normal and normal and tangential force.
nlohmann::json view3d_data(const MotionTimeline& timeline);

struct View3d {
  std::string html;  // the section's body, with three.js, its orbit controls and the data inline
  std::string note;  // why there is no view, when `html` is empty
};

// Reads three.min.js and examples/js/controls/OrbitControls.js from `three_directory` (Debian's
// libjs-three puts them in /usr/share/javascript/three). A missing file gives a note, not an
// error: the rest of the report does not need them.
View3d view3d_section(const MotionTimeline& timeline, const std::filesystem::path& three_directory);

}  // namespace graspless::report
