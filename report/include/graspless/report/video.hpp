#pragma once

#include <atomic>
#include <filesystem>
#include <functional>
#include <string>

#include "graspless/report/timeline.hpp"

namespace graspless::report {

struct VideoSettings {
  int width = 1280;  // both even (yuv420p)
  int height = 720;
  int frames_per_second = 30;
  // Seconds of motion per second of video; above 1 makes long replays shorter to watch and to
  // render.
  double playback_speed = 1.0;
  int samples = 4;  // MSAA samples per pixel
  std::string ffmpeg_executable = "ffmpeg";
  std::string preset = "veryfast";
};

struct VideoOutcome {
  int frames = 0;
  bool cancelled = false;  // stopped by the cancel flag; no file was published
  double wall_time_s = 0.0;
};

// Called after each frame with the frames done and the total.
using FrameProgress = std::function<void(int done, int total)>;

// Renders the timeline at the video's frame rate (perspective view with a top-view inset, the
// time, the current action and the fingers' modes and forces drawn on it) and encodes it to H.264
// through ffmpeg. The file appears only when complete. Throws render::ToolNotFoundError when
// ffmpeg is missing, std::invalid_argument for an odd or non-positive size, std::runtime_error when
// rendering or encoding fails.
VideoOutcome write_video(const MotionTimeline& timeline, const std::filesystem::path& path,
                         const VideoSettings& settings, const FrameProgress& progress = {},
                         const std::atomic<bool>* cancel = nullptr);

}  // namespace graspless::report
