#include "graspless/report/video.hpp"

#include <chrono>
#include <stdexcept>

#include "frame_painter.hpp"
#include "graspless/render/video_encoder.hpp"

namespace graspless::report {

VideoOutcome write_video(const MotionTimeline& timeline, const std::filesystem::path& path,
                         const VideoSettings& settings, const FrameProgress& progress,
                         const std::atomic<bool>* cancel) {
  const auto started = std::chrono::steady_clock::now();
  if (const std::string problem =
          video_length_problem(timeline.duration(), settings.playback_speed);
      !problem.empty()) {
    throw std::invalid_argument(problem);
  }
  // The encoder first: a missing ffmpeg is reported before any OpenGL work.
  render::VideoEncoder encoder(path, settings.width, settings.height,
                               render::VideoOptions{.frames_per_second = settings.frames_per_second,
                                                    .ffmpeg_executable = settings.ffmpeg_executable,
                                                    .preset = settings.preset});
  FramePainter painter(timeline, PainterSettings{.width = settings.width,
                                                 .height = settings.height,
                                                 .samples = settings.samples,
                                                 .top_inset = true,
                                                 .playback_speed = settings.playback_speed});
  const double video_duration = timeline.duration() / settings.playback_speed;
  const int total = video_frame_count(video_duration, settings.frames_per_second);
  VideoOutcome outcome;
  for (int frame = 0; frame < total; ++frame) {
    if (cancel != nullptr && cancel->load()) {
      outcome.cancelled = true;
      return outcome;  // the encoder's destructor removes the partial file
    }
    const double t = settings.playback_speed *
                     video_frame_time(frame, video_duration, settings.frames_per_second);
    encoder.add_frame(painter.paint(t, View::kPerspective));
    if (progress) progress(frame + 1, total);
  }
  encoder.finish();
  outcome.frames = encoder.frames_added();
  outcome.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return outcome;
}

}  // namespace graspless::report
