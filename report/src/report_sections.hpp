#pragma once

#include <string>
#include <vector>

#include "graspless/model/plan.hpp"
#include "graspless/model/pose.hpp"
#include "graspless/model/scene.hpp"
#include "graspless/report/timeline.hpp"

// The parts of report.html that describe the problem and the run (the plan's segments and
// waypoints, the scene, the planner statistics, the replay) and the text helpers the page shares;
// html_report.cpp assembles the page around them.
namespace graspless::report {

inline constexpr double kDegrees = 180.0 / kPi;

// <section id="id"><h2>heading</h2>body</section>; `body` is HTML, `heading` is escaped.
std::string section(const std::string& id, const std::string& heading, const std::string& body);
// "(x, y, theta deg)".
std::string pose_text(const Pose& pose);
std::string join(const std::vector<std::string>& parts, const std::string& separator);
// "(a, b, ...)".
std::string tuple_text(const std::vector<std::string>& parts);

std::string plan_section(const MotionTimeline& timeline);
std::string scene_section(const Scene& scene);
std::string planner_section(const Plan& plan);
std::string replay_section(const MotionTimeline& timeline);

}  // namespace graspless::report
