#pragma once

#include <atomic>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "graspless/model/plan.hpp"
#include "graspless/motion/trace.hpp"
#include "graspless/validate/validate.hpp"

namespace graspless::report {

struct BundleProgress {
  std::string stage;  // "snapshots" or "video"
  int done = 0;
  int total = 0;
};

struct BundleOptions {
  int width = 1280;  // of snapshots and video; the video needs both even
  int height = 720;
  int samples = 4;  // MSAA samples per pixel of the snapshots (1 is faster and jaggier)
  // The same for the video's frames. Multisampling costs llvmpipe half of a video's time, and the
  // video's compression hides most of what it smooths.
  int video_samples = 1;
  bool snapshots = true;
  bool video = true;
  // Relative to the bundle's directory unless absolute. Keep it inside the directory for a
  // self-contained folder.
  std::filesystem::path video_path = "video.mp4";
  // 25 rather than 30: smooth enough for slow sliding, and a sixth less of verify's time.
  int frames_per_second = 25;
  // Seconds of motion per second of video; unset, default_playback_speed of the motion.
  std::optional<double> playback_speed;
  std::string ffmpeg_executable = "ffmpeg";  // looked up on PATH unless it holds a '/'
  std::string video_preset = "superfast";    // x264: faster than veryfast, twice the size
  std::string title = "graspless report";
  std::vector<std::pair<std::string, std::string>> inputs;  // listed in the report, e.g. file names
  std::string command_line;  // shown in the report's footer with the version and the time
  // report.html holds its snapshots as data: URIs (the PNG files are still written), so the page
  // alone is the whole report apart from the video.
  bool self_contained = true;
  // The interactive 3D view (three.js, inline). Without three.js the report says so.
  bool interactive_view = true;
  std::filesystem::path three_js_directory = "/usr/share/javascript/three";
  std::function<void(const BundleProgress&)> on_progress;
  const std::atomic<bool>* cancel = nullptr;  // checked between frames
};

struct BundleResult {
  std::vector<std::filesystem::path> snapshots;  // perspective and top view of every moment
  std::optional<std::filesystem::path> video;
  int video_frames = 0;
  double video_wall_time_s = 0.0;
  std::optional<std::filesystem::path> report;  // report.html, unless cancelled
  // What could not be made and why (no ffmpeg, no OpenGL); the rest was still written.
  std::vector<std::string> warnings;
  bool cancelled = false;  // files finished before the cancel flag was seen are kept

  std::vector<std::filesystem::path> written() const;
};

// Writes into `directory` (created if needed) PNG snapshots at the start, each regrasp and the
// goal in a perspective and a top view, the video of the replay (of the planned motion when
// `trace` is null), and report.html that shows them with the scene, the planner statistics, the
// plan, the validation (when given) and the plots. Every file is written atomically. A missing
// ffmpeg or OpenGL is a warning, not an error. Throws InputError when the plan cannot be scheduled
// (e.g. an empty path) or the trace belongs to another plan, std::invalid_argument for a size
// below 2x2, std::runtime_error when the directory or a file cannot be written.
BundleResult write_report_bundle(const Plan& plan, const motion::Trace* trace,
                                 const validate::Validation* validation,
                                 const std::filesystem::path& directory,
                                 const BundleOptions& options = {});

}  // namespace graspless::report
