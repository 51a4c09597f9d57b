#include "frame_painter.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "graspless/render/text_overlay.hpp"

namespace graspless::report {
namespace {

using render::Rgba8;

Rgba8 to_rgba8(const render::Color& color) {
  const auto channel = [](float value) {
    return static_cast<std::uint8_t>(std::lround(std::clamp(value, 0.0F, 1.0F) * 255.0F));
  };
  return {channel(color.r), channel(color.g), channel(color.b), 255};
}

// Alpha-blends a rectangle into the image, clipped to it.
void fill_rect(render::Image& image, int x, int y, int width, int height, Rgba8 color) {
  const int x_begin = std::max(0, x);
  const int x_end = std::min(image.width(), x + width);
  if (x_begin >= x_end) return;
  const int alpha = color.a;
  const std::array<int, 3> over{color.r, color.g, color.b};
  for (int row = std::max(0, y); row < std::min(image.height(), y + height); ++row) {
    std::span<std::uint8_t> pixels = image.row(row).subspan(
        static_cast<std::size_t>(x_begin) * 4, static_cast<std::size_t>(x_end - x_begin) * 4);
    for (std::size_t i = 0; i < pixels.size(); i += 4) {
      for (std::size_t c = 0; c < 3; ++c) {
        const int under = pixels[i + c];
        pixels[i + c] = static_cast<std::uint8_t>(under + ((over[c] - under) * alpha + 127) / 255);
      }
      pixels[i + 3] = 255;
    }
  }
}

// Copies `source` into `target` with its top-left corner at (x, y), clipped to the target.
void paste(render::Image& target, const render::Image& source, int x, int y) {
  const int first_column = std::max(0, -x);
  const int last_column = std::min(source.width(), target.width() - x);
  if (first_column >= last_column) return;
  const auto bytes = static_cast<std::size_t>(last_column - first_column) * 4;
  for (int row = std::max(0, -y); row < std::min(source.height(), target.height() - y); ++row) {
    const auto from = source.row(row).subspan(static_cast<std::size_t>(first_column) * 4, bytes);
    const auto to = target.row(y + row).subspan(static_cast<std::size_t>(x + first_column) * 4);
    std::copy(from.begin(), from.end(), to.begin());
  }
}

// The largest even size within width x height with the aspect (width / height) of `region`, so
// that a top view of the region fills its picture.
std::pair<int, int> fitted_size(const Eigen::Vector2d& region, int width, int height) {
  const double aspect = region.y() > 0.0 ? region.x() / region.y() : 1.0;
  const auto even = [](double v) { return std::max(2, static_cast<int>(std::lround(v)) & ~1); };
  if (aspect >= static_cast<double>(width) / height) return {even(width), even(width / aspect)};
  return {even(height * aspect), even(height)};
}

const char* moving_phase_name(motion::FingerPhase phase) {
  switch (phase) {
    case motion::FingerPhase::kLift:
      return "lifting";
    case motion::FingerPhase::kTravel:
      return "travelling";
    case motion::FingerPhase::kApproach:
      return "approaching";
    default:
      return "idle";
  }
}

// "real time", "10x real time", "2.5x real time".
std::string speed_label(double speed) {
  if (std::abs(speed - 1.0) < 1e-9) return "real time";
  char text[48];
  std::snprintf(text, sizeof text, "%.3gx real time", speed);
  return text;
}

std::string finger_label(std::size_t slot, const FingerState& finger, bool replayed) {
  const bool force = finger.mode == ControlMode::kForce;
  const double command = finger.commanded_force.value_or(0.0);
  // Numbered from 0, like the fingers in the validation's check names.
  const int number = static_cast<int>(slot);
  char buffer[96];
  if (!finger.present) {
    std::snprintf(buffer, sizeof buffer, "F%d -", number);
  } else if (!finger.on_face) {
    std::snprintf(buffer, sizeof buffer, "F%d %s", number, moving_phase_name(finger.phase));
  } else if (replayed && force) {
    std::snprintf(buffer, sizeof buffer, "F%d force N %.1f cmd %.1f", number, finger.normal_force,
                  command);
  } else if (replayed) {
    std::snprintf(buffer, sizeof buffer, "F%d position N %.1f", number, finger.normal_force);
  } else if (force) {
    std::snprintf(buffer, sizeof buffer, "F%d force cmd %.1f", number, command);
  } else {
    std::snprintf(buffer, sizeof buffer, "F%d position", number);
  }
  return buffer;
}

// Straight down on the region the task uses (every pose of the object with its fingers' reach,
// the obstacles' corners and the goal) with a margin, clipped to the field: the object and the
// fingers come out larger than in a view of the whole field, which the perspective view shows. Top
// views are rendered in the shape of this region, so it fills the picture.
render::Camera task_top_view(const Plan& plan, const Body& body) {
  const double reach = body.footprint_radius() + 2.0 * plan.scene.fingers.radius;
  Eigen::AlignedBox2d region;
  for (const Eigen::Vector3d& point : render::plan_points_of_interest(plan, body)) {
    region.extend(point.head<2>());
  }
  for (const Pose& pose : {plan.scene.start, plan.scene.goal}) {
    region.extend(Eigen::Vector2d(pose.x - reach, pose.y - reach));
    region.extend(Eigen::Vector2d(pose.x + reach, pose.y + reach));
  }
  render::Camera camera = render::top_view(plan.scene.field.x(), plan.scene.field.y(),
                                           std::max(20.0, 2.0 * body.height()));
  const double margin = std::max(0.08 * region.sizes().maxCoeff(), reach);
  region.min().array() -= margin;
  region.max().array() += margin;
  // No further than just past the field's border: beyond it is only background.
  const double border = 0.02 * plan.scene.field.maxCoeff();
  const Eigen::AlignedBox2d field(Eigen::Vector2d::Constant(-border),
                                  plan.scene.field + Eigen::Vector2d::Constant(border));
  region = region.intersection(field);
  const Eigen::Vector2d half = region.sizes() / 2;
  const Eigen::Vector2d center = region.center();
  camera.eye += Eigen::Vector3d(center.x(), center.y(), 0.0) - camera.target;
  camera.target = Eigen::Vector3d(center.x(), center.y(), 0.0);
  camera.ortho_half_extents = half;
  return camera;
}

}  // namespace

FramePainter::FramePainter(const MotionTimeline& timeline, const PainterSettings& settings)
    : timeline_(timeline),
      settings_(settings),
      body_(timeline.plan().scene.object),
      renderer_(render::RenderSettings{
          .width = settings.width, .height = settings.height, .samples = settings.samples}),
      perspective_(render::plan_camera(timeline.plan(), body_,
                                       static_cast<double>(settings.width) / settings.height)),
      top_(task_top_view(timeline.plan(), body_)),
      top_size_(fitted_size(top_.ortho_half_extents, settings.width, settings.height)),
      text_scale_(std::max(1, settings.height / 360)),
      font_(render::Font::caption(9 * text_scale_)) {
  const Plan& plan = timeline.plan();
  backdrop_ = render::scene_backdrop(plan.scene, style_);
  backdrop_.polylines.push_back(render::planned_path(plan, style_));
  if (settings.top_inset) {
    const auto [width, height] =
        fitted_size(top_.ortho_half_extents, settings.width / 3, settings.height / 3);
    inset_renderer_.emplace(
        render::RenderSettings{.width = width, .height = height, .samples = settings.samples});
  }
}

render::DrawList FramePainter::scene_at(const MotionState& state) const {
  render::DrawList scene = backdrop_;
  if (timeline_.replayed()) {
    const std::vector<Eigen::Vector2d> path = timeline_.simulated_path_until(state.time);
    render::Polyline trail =
        render::path_polyline(path, style_.simulated_path, style_.path_width_px);
    // Just above the planned path, which it mostly covers: the deviation is what matters.
    const double lift = 2e-3 * timeline_.plan().scene.field.maxCoeff();
    for (Eigen::Vector3d& point : trail.points) point.z() = lift;
    scene.polylines.push_back(std::move(trail));
  }
  render::add_object(scene, timeline_.plan().scene.object, body_, pose6_transform(state.object),
                     style_.object);
  const double radius = timeline_.plan().scene.fingers.radius;
  for (const FingerState& finger : state.fingers) {
    if (!finger.present) continue;
    render::Color color =
        finger.mode == ControlMode::kForce ? style_.force_finger : style_.position_finger;
    // Fingers in the air during a regrasp are see-through, so the placed ones stand out.
    if (!finger.on_face) color = color.with_alpha(0.45F);
    scene.spheres.push_back({finger.center, radius, color});
  }
  return scene;
}

const render::Image& FramePainter::paint(double t, View view) {
  const MotionState state = timeline_.at(t);
  const render::DrawList scene = scene_at(state);
  // A top view fills a picture of its region's shape; a perspective view the whole frame.
  const auto [width, height] =
      view == View::kTop ? top_size_ : std::pair{settings_.width, settings_.height};
  if (renderer_.width() != width || renderer_.height() != height) renderer_.resize(width, height);
  renderer_.render(scene, view == View::kTop ? top_ : perspective_, frame_);
  if (view == View::kPerspective && inset_renderer_) draw_inset(scene);
  draw_caption(state);
  draw_legend();
  return frame_;
}

void FramePainter::draw_inset(const render::DrawList& scene) {
  inset_renderer_->render(scene, top_, inset_);
  const int margin = 4 * text_scale_;
  const int border = std::max(1, text_scale_);
  const int x = frame_.width() - inset_.width() - margin - border;
  const int y = margin + border;
  fill_rect(frame_, x - border, y - border, inset_.width() + 2 * border,
            inset_.height() + 2 * border, {40, 46, 60, 255});
  paste(frame_, inset_, x, y);
}

void FramePainter::draw_caption(const MotionState& state) {
  const std::vector<motion::Segment>& segments = timeline_.segments();
  const int count = std::max<int>(1, static_cast<int>(segments.size()));
  std::string text = render::format_caption(state.time, timeline_.action_at(state.time),
                                            std::min(state.segment + 1, count), count);
  text += timeline_.replayed() ? "  (replay)" : "  (planned motion)";
  if (settings_.playback_speed > 0.0) text += "  " + speed_label(settings_.playback_speed);
  std::string fingers;
  for (std::size_t slot = 0; slot < state.fingers.size(); ++slot) {
    if (!fingers.empty()) fingers += "  ";
    fingers += finger_label(slot, state.fingers[slot], timeline_.replayed());
  }
  if (!fingers.empty()) text += "\n" + fingers;
  render::TextStyle style;
  style.padding = 3 * text_scale_;
  const int margin = 4 * text_scale_;
  font_.draw(frame_, margin, margin, text, style);
}

void FramePainter::draw_legend() {
  std::vector<std::pair<std::string, render::Color>> entries{{"planned path", style_.planned_path}};
  if (timeline_.replayed()) entries.emplace_back("simulated path", style_.simulated_path);
  entries.emplace_back("position finger", style_.position_finger);
  entries.emplace_back("force finger", style_.force_finger);
  entries.emplace_back("goal", style_.goal_ghost.with_alpha(1.0F));

  const int scale = text_scale_;
  const int swatch = 7 * scale;
  const int gap = 4 * scale;
  const int padding = 3 * scale;
  const int margin = 4 * scale;
  const int line = std::max(swatch, font_.height("planned")) + padding;
  // Entries in rows that fit the frame: a narrow top view gets two or three.
  std::vector<std::vector<std::size_t>> rows(1);
  int row_width = 0;
  int widest = 0;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const int entry_width = swatch + gap / 2 + font_.width(entries[i].first);
    const int needed = row_width + (rows.back().empty() ? 0 : gap) + entry_width;
    if (!rows.back().empty() && needed + 2 * (margin + padding) > frame_.width()) {
      rows.emplace_back();
      row_width = 0;
    }
    row_width += (rows.back().empty() ? 0 : gap) + entry_width;
    widest = std::max(widest, row_width);
    rows.back().push_back(i);
  }
  const int height = static_cast<int>(rows.size()) * line + padding;
  const int top = frame_.height() - margin - height;
  fill_rect(frame_, margin, top, widest + 2 * padding, height, {20, 24, 32, 170});
  render::TextStyle text_style;
  text_style.backdrop = std::nullopt;
  text_style.padding = 0;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    int x = margin + padding;
    const int y = top + padding + static_cast<int>(r) * line;
    for (const std::size_t i : rows[r]) {
      const auto& [label, color] = entries[i];
      fill_rect(frame_, x, y, swatch, swatch, to_rgba8(color));
      x += swatch + gap / 2;
      font_.draw(frame_, x, y, label, text_style);
      x += font_.width(label) + gap;
    }
  }
}

}  // namespace graspless::report
