#pragma once

#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>

#include "graspless/render/image.hpp"

namespace graspless::render {

// A program the module needs (ffmpeg, ffprobe) is not installed.
class ToolNotFoundError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct VideoOptions {
  int frames_per_second = 30;
  // Looked up on PATH unless it contains a '/'; replaceable for tests and unusual installs.
  std::string ffmpeg_executable = "ffmpeg";
  std::string preset = "veryfast";  // libx264 speed/size trade-off
};

// Encodes RGBA frames to H.264 (yuv420p, playable everywhere) by piping them into an ffmpeg child
// process. The video goes to a temporary file beside `output` and is renamed over it only by
// finish(); destroying an unfinished encoder stops ffmpeg and deletes the partial file.
class VideoEncoder {
 public:
  // Throws std::invalid_argument naming the size when it is not positive and even (yuv420p halves
  // the chroma resolution), ToolNotFoundError when ffmpeg is missing, std::runtime_error when it
  // cannot be started.
  VideoEncoder(const std::filesystem::path& output, int width, int height,
               const VideoOptions& options = {});
  ~VideoEncoder();
  VideoEncoder(VideoEncoder&&) noexcept;
  VideoEncoder& operator=(VideoEncoder&&) noexcept;

  // Throws std::invalid_argument for a frame of another size, std::runtime_error (with ffmpeg's
  // messages) when ffmpeg has stopped reading, e.g. because it failed.
  void add_frame(const Image& frame);
  // Ends the stream, waits for ffmpeg and publishes the file. Throws std::runtime_error with
  // ffmpeg's messages when encoding failed or no frame was added.
  void finish();

  int frames_added() const;
  const std::filesystem::path& output() const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

// What ffprobe sees in a video file: the first video stream's size and decoded frame count.
struct VideoInfo {
  int width = 0;
  int height = 0;
  int frame_count = 0;
};

// Decodes the whole stream (ffprobe -count_frames). Throws ToolNotFoundError when ffprobe is
// missing and std::runtime_error when the file cannot be probed.
VideoInfo probe_video(const std::filesystem::path& video,
                      const std::string& ffprobe_executable = "ffprobe");

}  // namespace graspless::render
