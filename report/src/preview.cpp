#include "graspless/report/preview.hpp"

#include <algorithm>
#include <string>

#include "graspless/model/body.hpp"
#include "graspless/model/candidates.hpp"
#include "graspless/model/obstacle.hpp"
#include "graspless/model/pose.hpp"
#include "graspless/render/camera.hpp"
#include "graspless/render/png_io.hpp"
#include "graspless/render/renderer.hpp"
#include "graspless/render/scene_draw_list.hpp"
#include "graspless/render/text_overlay.hpp"

namespace graspless::report {
namespace {

namespace fs = std::filesystem;

// Markers small enough that neighbouring candidates stay apart, large enough to see.
constexpr double kMarkerShareOfFingerRadius = 0.35;
const render::Color kCandidateColor = render::Color::from_rgb8(150, 60, 200);

// The object's reach (footprint and fingers) at the start and the goal, and the obstacles' tops.
std::vector<Eigen::Vector3d> points_of_interest(const Scene& scene, const Body& body) {
  std::vector<Eigen::Vector3d> points;
  const double reach = body.footprint_radius() + 2.0 * scene.fingers.radius;
  for (const Pose& pose : {scene.start, scene.goal}) {
    for (const double dx : {-reach, reach}) {
      for (const double dy : {-reach, reach}) {
        points.emplace_back(pose.x + dx, pose.y + dy, body.height());
      }
    }
  }
  for (const Obstacle& obstacle : scene.obstacles) {
    const std::vector<Eigen::Vector3d> corners = obstacle_world_corners(obstacle);
    points.insert(points.end(), corners.begin(), corners.end());
  }
  return points;
}

render::DrawList preview_draw_list(const Scene& scene, const Body& body,
                                   const CandidateSet& candidates) {
  render::SceneStyle style;
  style.show_goal = true;
  render::DrawList list = render::scene_backdrop(scene, style);
  const Eigen::Isometry3d start = pose_transform(scene.start);
  render::add_object(list, scene.object, body, start, style.object);
  const double marker = kMarkerShareOfFingerRadius * scene.fingers.radius;
  for (const FingerLocation& location : candidates.all()) {
    list.spheres.push_back({start * body.sphere_center(location, marker), marker, kCandidateColor});
  }
  // A straight line from start to goal: what the planner's metric measures, not a path.
  list.polylines.push_back(render::path_polyline(
      std::vector<Eigen::Vector2d>{{scene.start.x, scene.start.y}, {scene.goal.x, scene.goal.y}},
      style.planned_path.with_alpha(0.5F), 2.0F));
  return list;
}

void draw_caption(render::Image& image, const render::Font& font, const std::string& text) {
  const int scale = std::max(1, image.height() / 360);
  render::TextStyle style;
  style.padding = 3 * scale;
  font.draw(image, 4 * scale, 4 * scale, text, style);
}

}  // namespace

PreviewResult write_scene_preview(const Scene& scene, const fs::path& directory,
                                  const PreviewOptions& options) {
  const Body body(scene.object);
  CandidateSet candidates(body, scene.fingers, scene.planner.initial_candidates);
  PreviewResult result;
  result.candidates = static_cast<int>(candidates.all().size());
  for (int face = 0; face < body.face_count(); ++face) {
    result.usable_faces += candidates.on_face(face).empty() ? 0 : 1;
  }
  const render::DrawList list = preview_draw_list(scene, body, candidates);
  render::Renderer renderer(render::RenderSettings{
      .width = options.width, .height = options.height, .samples = options.samples});
  const double aspect = static_cast<double>(options.width) / options.height;
  const std::vector<Eigen::Vector3d> points = points_of_interest(scene, body);
  const render::Camera perspective =
      render::frame_task(scene.field.x(), scene.field.y(), points, aspect);
  const render::Camera top =
      render::top_view(scene.field.x(), scene.field.y(), std::max(20.0, 2.0 * body.height()));
  const std::string caption =
      options.title + ": start (object), goal (green), " + std::to_string(result.candidates) +
      " candidate finger locations on " + std::to_string(result.usable_faces) + " faces (purple)";
  const render::Font font = render::Font::caption(9 * std::max(1, options.height / 360));
  fs::create_directories(directory);
  for (const auto& [camera, name] :
       {std::pair{perspective, "preview_perspective.png"}, std::pair{top, "preview_top.png"}}) {
    render::Image image = renderer.render(list, camera);
    draw_caption(image, font, caption);
    render::write_png(image, directory / name);
    result.images.push_back(directory / name);
  }
  return result;
}

}  // namespace graspless::report
