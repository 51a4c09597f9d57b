#include "graspless/report/bundle.hpp"

#include <chrono>
#include <cstdio>
#include <ctime>
#include <exception>
#include <fstream>
#include <future>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>

#include "frame_painter.hpp"
#include "graspless/model/atomic_file.hpp"
#include "graspless/render/png_io.hpp"
#include "graspless/render/video_encoder.hpp"
#include "graspless/report/html_report.hpp"
#include "graspless/report/html_writer.hpp"
#include "graspless/report/moments.hpp"
#include "graspless/report/timeline.hpp"
#include "graspless/report/video.hpp"
#include "view3d.hpp"

namespace graspless::report {
namespace {

namespace fs = std::filesystem;

std::string snapshot_name(std::size_t index, const Moment& moment, const char* view) {
  char prefix[32];
  std::snprintf(prefix, sizeof prefix, "snapshot-%02zu-", index);
  return prefix + moment.slug + "-" + view + ".png";
}

// A link from the report to `target`: relative when it lies inside the bundle's directory.
std::string link_from(const fs::path& directory, const fs::path& target) {
  std::error_code error;
  const fs::path base = fs::weakly_canonical(directory, error);
  const fs::path full = fs::weakly_canonical(target, error);
  if (!error) {
    const fs::path relative = full.lexically_relative(base);
    if (!relative.empty()) return relative.generic_string();
  }
  return target.generic_string();
}

void ensure_directory(const fs::path& directory) {
  std::error_code error;
  fs::create_directories(directory, error);
  if (error || !fs::is_directory(directory)) {
    throw std::runtime_error("cannot create the report directory '" + directory.string() +
                             "': " + (error ? error.message() : "not a directory"));
  }
}

std::string png_data_uri(const fs::path& path) {
  std::ifstream file(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << file.rdbuf();
  if (!file) throw std::runtime_error("cannot read back the snapshot '" + path.string() + "'");
  return "data:image/png;base64," + base64(bytes.str());
}

// The links become the pictures themselves.
void inline_snapshots(const fs::path& directory, std::vector<SnapshotLinks>& snapshots) {
  for (SnapshotLinks& snapshot : snapshots) {
    for (std::string* link : {&snapshot.perspective, &snapshot.top}) {
      *link = png_data_uri(directory / *link);
    }
  }
}

bool cancelled(const BundleOptions& options) {
  return options.cancel != nullptr && options.cancel->load();
}

// The painter for snapshots, or nothing (and a warning) when there is no OpenGL: the report is
// still worth having.
std::optional<FramePainter> snapshot_painter(const MotionTimeline& timeline,
                                             const BundleOptions& options, BundleResult& result) {
  try {
    return std::optional<FramePainter>(std::in_place, timeline,
                                       PainterSettings{.width = options.width,
                                                       .height = options.height,
                                                       .samples = options.samples,
                                                       .top_inset = false});
  } catch (const std::runtime_error& error) {
    result.warnings.push_back(std::string("snapshots not rendered: ") + error.what());
    return std::nullopt;
  }
}

// Renders both views of every moment: all perspective views, then all top views, so the renderer
// changes its size once. Returns false when cancelled.
bool write_snapshots(const MotionTimeline& timeline, FramePainter& painter,
                     const fs::path& directory, const BundleOptions& options, BundleResult& result,
                     std::vector<SnapshotLinks>& links) {
  const std::vector<Moment> moments = snapshot_moments(timeline);
  const int total = static_cast<int>(moments.size()) * 2;
  for (const Moment& moment : moments)
    links.push_back({.moment = moment, .perspective = {}, .top = {}});
  // Each PNG is compressed on another core while the next snapshot renders.
  std::future<void> writing;
  const auto write_in_background = [&writing](render::Image image, fs::path path) {
    if (writing.valid()) writing.get();
    writing = std::async(std::launch::async, [image = std::move(image), path = std::move(path)] {
      render::write_png(image, path);
    });
  };
  int done = 0;
  for (const View view : {View::kPerspective, View::kTop}) {
    const bool top = view == View::kTop;
    for (std::size_t i = 0; i < moments.size() && !cancelled(options); ++i) {
      const std::string name = snapshot_name(i, moments[i], top ? "top" : "perspective");
      write_in_background(painter.paint(moments[i].time, view), directory / name);
      (top ? links[i].top : links[i].perspective) = name;
      if (options.on_progress) options.on_progress({"snapshots", ++done, total});
    }
  }
  if (writing.valid()) writing.get();  // a failed write throws here
  // Listed moment by moment, each perspective before its top view.
  for (const SnapshotLinks& entry : links) {
    for (const std::string& name : {entry.perspective, entry.top}) {
      if (!name.empty()) result.snapshots.push_back(directory / name);
    }
  }
  return !cancelled(options);
}

// Writes the video; a failure becomes a warning and the reason goes to `note`. Returns false when
// cancelled.
bool write_bundle_video(const MotionTimeline& timeline, const fs::path& path,
                        const BundleOptions& options, BundleResult& result, std::string& note) {
  const VideoSettings settings{.width = options.width,
                               .height = options.height,
                               .frames_per_second = options.frames_per_second,
                               .playback_speed = options.playback_speed.value_or(
                                   default_playback_speed(timeline.duration())),
                               .samples = options.video_samples,
                               .ffmpeg_executable = options.ffmpeg_executable,
                               .preset = options.video_preset};
  const FrameProgress progress = [&options](int done, int total) {
    if (options.on_progress) options.on_progress({"video", done, total});
  };
  try {
    const VideoOutcome outcome = write_video(timeline, path, settings, progress, options.cancel);
    if (outcome.cancelled) return false;
    result.video = path;
    result.video_frames = outcome.frames;
    result.video_wall_time_s = outcome.wall_time_s;
  } catch (const std::exception& error) {
    note = std::string("No video: ") + error.what();
    result.warnings.push_back("video not written (" + std::string(error.what()) +
                              "); the snapshots and the report were still written");
  }
  return true;
}

// The wall-clock time as "YYYY-MM-DD HH:MM UTC".
std::string utc_now() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%d %H:%M UTC", &utc);
  return text;
}

}  // namespace

std::vector<fs::path> BundleResult::written() const {
  std::vector<fs::path> files = snapshots;
  if (video) files.push_back(*video);
  if (report) files.push_back(*report);
  return files;
}

BundleResult write_report_bundle(const Plan& plan, const motion::Trace* trace,
                                 const validate::Validation* validation, const fs::path& directory,
                                 const BundleOptions& options) {
  if (options.width < 2 || options.height < 2) {
    throw std::invalid_argument("image size " + std::to_string(options.width) + "x" +
                                std::to_string(options.height) + " is too small; use at least 2x2");
  }
  const MotionTimeline timeline(plan, trace);
  ensure_directory(directory);
  BundleResult result;
  if (trace != nullptr && trace->samples.empty()) {
    result.warnings.push_back("the trace holds no samples; the planned motion is shown instead");
  }

  ReportContent content;
  content.title = options.title;
  content.inputs = options.inputs;
  content.command_line = options.command_line;
  content.written_at = utc_now();
  content.validation = validation;
  // The view's data is built on another core while the snapshots render.
  std::future<View3d> view3d;
  if (options.interactive_view) {
    view3d = std::async(std::launch::async, [&timeline, &options] {
      return view3d_section(timeline, options.three_js_directory);
    });
  }
  if (options.snapshots) {
    std::optional<FramePainter> painter = snapshot_painter(timeline, options, result);
    if (painter &&
        !write_snapshots(timeline, *painter, directory, options, result, content.snapshots)) {
      result.cancelled = true;
      return result;
    }
    if (options.self_contained) inline_snapshots(directory, content.snapshots);
  }
  if (options.interactive_view) {
    View3d view = view3d.get();
    content.view3d_html = std::move(view.html);
    content.view3d_note = std::move(view.note);
    if (!content.view3d_note.empty()) result.warnings.push_back(content.view3d_note);
  }
  if (options.video) {
    const fs::path video_path =
        options.video_path.is_absolute() ? options.video_path : directory / options.video_path;
    if (!write_bundle_video(timeline, video_path, options, result, content.video_note)) {
      result.cancelled = true;
      return result;
    }
    if (result.video) content.video = link_from(directory, *result.video);
    content.video_frames_per_second = options.frames_per_second;
    content.video_playback_speed =
        options.playback_speed.value_or(default_playback_speed(timeline.duration()));
  } else {
    content.video_note = "No video was requested.";
  }
  content.warnings = result.warnings;
  const fs::path report_path = directory / "report.html";
  write_file_atomically(report_path, report_html(timeline, content));
  result.report = report_path;
  return result;
}

}  // namespace graspless::report
