#pragma once

#include <optional>
#include <utility>

#include "graspless/model/body.hpp"
#include "graspless/render/camera.hpp"
#include "graspless/render/draw_list.hpp"
#include "graspless/render/image.hpp"
#include "graspless/render/renderer.hpp"
#include "graspless/render/scene_draw_list.hpp"
#include "graspless/render/text_overlay.hpp"
#include "graspless/report/timeline.hpp"

namespace graspless::report {

enum class View { kPerspective, kTop };

struct PainterSettings {
  int width = 1280;
  int height = 720;
  int samples = 4;
  // A small top view in the upper right corner of perspective frames (for videos, where the
  // perspective alone hides sideways drift).
  bool top_inset = false;
  // Shown in the caption of video frames ("video at 10x real time"); 0 leaves it out.
  double playback_speed = 0.0;
};

// Paints annotated frames of a timeline: the scene with planned and simulated paths, the object
// and fingers at time t, a caption (time, action, finger modes and forces) and a colour legend.
// Owns its OpenGL contexts; not thread-safe.
class FramePainter {
 public:
  // Throws std::runtime_error when no off-screen OpenGL context can be made.
  FramePainter(const MotionTimeline& timeline, const PainterSettings& settings);

  // The frame at time t; the reference stays valid until the next call.
  const render::Image& paint(double t, View view);

 private:
  render::DrawList scene_at(const MotionState& state) const;
  void draw_caption(const MotionState& state);
  void draw_legend();
  void draw_inset(const render::DrawList& scene);

  const MotionTimeline& timeline_;
  PainterSettings settings_;
  Body body_;
  render::SceneStyle style_;
  render::DrawList backdrop_;  // floor, obstacles, goal ghost and the planned path
  render::Renderer renderer_;
  std::optional<render::Renderer> inset_renderer_;
  render::Camera perspective_;
  render::Camera top_;
  std::pair<int, int> top_size_;  // of top views: the shape of the region they show
  render::Image frame_;
  render::Image inset_;
  int text_scale_ = 2;
  render::Font font_;  // DejaVu Sans sized to the frame (the built-in font without it)
};

}  // namespace graspless::report
