#include "graspless/render/video_encoder.hpp"

#include <sys/socket.h>

#include <cerrno>
#include <condition_variable>
#include <cstdint>
#include <cstring>
#include <deque>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>
#include <utility>
#include <vector>

#include "child_process.hpp"
#include "temporary_file.hpp"

namespace graspless::render {
namespace {

std::filesystem::path require_tool(const std::string& name, const std::string& purpose) {
  std::optional<std::filesystem::path> path = find_executable(name);
  if (!path) {
    throw ToolNotFoundError(name + " not found on PATH (looked for \"" + name +
                            "\"): install the Debian package ffmpeg (apt-get install ffmpeg) " +
                            purpose);
  }
  return *path;
}

std::string size_text(int width, int height) {
  return std::to_string(width) + "x" + std::to_string(height);
}

}  // namespace

class VideoEncoder::Impl {
 public:
  Impl(const std::filesystem::path& output, int width, int height, const VideoOptions& options)
      : output_(output), width_(width), height_(height) {
    if (width < 2 || height < 2 || width % 2 != 0 || height % 2 != 0) {
      throw std::invalid_argument("video frame size " + size_text(width, height) +
                                  " is not allowed: H.264 in yuv420p needs an even width and "
                                  "height of at least 2");
    }
    if (options.frames_per_second < 1) {
      throw std::invalid_argument("video frame rate must be at least 1, got " +
                                  std::to_string(options.frames_per_second));
    }
    const std::filesystem::path ffmpeg =
        require_tool(options.ffmpeg_executable,
                     "to get the MP4 video; PNG snapshots and the report do not "
                     "need it");
    // Keep the extension: ffmpeg chooses the container by it.
    temporary_ = std::make_unique<TemporaryFile>(output, true);
    temporary_->close_stream();

    // A socket rather than a pipe: send() with MSG_NOSIGNAL reports a vanished reader as EPIPE
    // instead of raising SIGPIPE, without touching the process's signal handling.
    int ends[2];
    if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, ends) != 0) {
      throw std::runtime_error(std::string("cannot create a socket pair for ffmpeg: ") +
                               std::strerror(errno));
    }
    to_ffmpeg_ = UniqueFd(ends[0]);
    UniqueFd ffmpeg_input(ends[1]);
    const std::vector<std::string> arguments{
        "-hide_banner", "-nostats", "-loglevel", "error", "-y", "-f", "rawvideo", "-pix_fmt",
        "rgba", "-s", size_text(width, height), "-r", std::to_string(options.frames_per_second),
        "-i", "-", "-an", "-c:v", "libx264", "-pix_fmt", "yuv420p", "-preset", options.preset,
        // The index at the front lets a browser start playing before the whole file is loaded.
        "-movflags", "+faststart", temporary_->path().string()};
    ffmpeg_ = std::make_unique<ChildProcess>(
        ffmpeg, arguments,
        ChildProcess::Streams{.stdin_fd = ffmpeg_input.get(), .stderr_fd = errors_.fd()});
    sender_ = std::thread([this] { send_queued_frames(); });
  }

  ~Impl() {
    stop_sender();
    if (ffmpeg_) {
      to_ffmpeg_.reset();
      ffmpeg_->kill_and_wait();  // before the temporary file is removed under it
    }
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  void add_frame(const Image& frame) {
    if (published_) {
      throw std::logic_error("VideoEncoder::add_frame after finish()");
    }
    throw_if_failed();
    if (frame.width() != width_ || frame.height() != height_) {
      throw std::invalid_argument("video frame of size " +
                                  size_text(frame.width(), frame.height()) + " given to a " +
                                  size_text(width_, height_) + " video");
    }
    std::vector<std::uint8_t> buffer;
    {
      std::unique_lock lock(mutex_);
      changed_.wait(lock, [&] { return queued_.size() < kQueueDepth || !send_error_.empty(); });
      if (!send_error_.empty()) {
        lock.unlock();
        fail_after_send_error();
      }
      if (!spare_.empty()) {
        buffer = std::move(spare_.back());
        spare_.pop_back();
      }
    }
    // Copied outside the lock, so the sender can go on meanwhile; only this thread adds frames.
    buffer.assign(frame.bytes().begin(), frame.bytes().end());
    {
      const std::lock_guard lock(mutex_);
      queued_.push_back(std::move(buffer));
    }
    ++frames_;
    changed_.notify_all();
  }

  void finish() {
    if (published_) {
      return;
    }
    throw_if_failed();
    drain_sender();
    if (!send_error_.empty()) fail_after_send_error();
    to_ffmpeg_.reset();  // end of input: ffmpeg flushes the encoder and writes the index
    const int exit_code = ffmpeg_->wait();
    if (exit_code != 0) {
      fail("ffmpeg failed writing " + output_.string() + " " + describe_exit(exit_code) + ": " +
           errors_.tail());
    }
    if (frames_ == 0) {
      fail("no frames were added to the video " + output_.string());
    }
    // A program that merely exits successfully (a wrong executable) must not publish an empty file.
    std::error_code error;
    if (std::filesystem::file_size(temporary_->path(), error) == 0 || error) {
      fail(temporary_->path().string() +
           " is empty after ffmpeg exited: is the configured ffmpeg executable really ffmpeg?");
    }
    temporary_->commit();
    published_ = true;
  }

  int frames_added() const { return frames_; }
  const std::filesystem::path& output() const { return output_; }

 private:
  // Frames waiting for the sender. Two keep ffmpeg fed while the next frame renders, because
  // ffmpeg reads its input only between converting frames.
  static constexpr std::size_t kQueueDepth = 2;

  // The sender thread: sends queued frames in order until told to stop or a send fails.
  void send_queued_frames() {
    std::unique_lock lock(mutex_);
    while (true) {
      changed_.wait(lock, [&] { return !queued_.empty() || stopping_; });
      if (queued_.empty()) return;
      std::vector<std::uint8_t> buffer = std::move(queued_.front());
      queued_.pop_front();
      lock.unlock();
      const std::string error = send_all(buffer.data(), buffer.size());
      lock.lock();
      spare_.push_back(std::move(buffer));
      if (!error.empty()) {
        send_error_ = error;
        queued_.clear();
        changed_.notify_all();
        return;
      }
      ++frames_sent_;
      changed_.notify_all();
    }
  }

  // Sends what is queued, then ends the thread.
  void drain_sender() {
    {
      const std::lock_guard lock(mutex_);
      stopping_ = true;
    }
    changed_.notify_all();
    if (sender_.joinable()) sender_.join();
  }

  // Drops what is queued and ends the thread, interrupting a send in progress.
  void stop_sender() {
    {
      const std::lock_guard lock(mutex_);
      stopping_ = true;
      queued_.clear();
    }
    changed_.notify_all();
    if (to_ffmpeg_.get() >= 0) ::shutdown(to_ffmpeg_.get(), SHUT_WR);
    if (sender_.joinable()) sender_.join();
  }

  // Returns the reason when ffmpeg stopped reading, empty when everything was sent.
  std::string send_all(const std::uint8_t* data, std::size_t size) {
    while (size > 0) {
      const ssize_t sent = ::send(to_ffmpeg_.get(), data, size, MSG_NOSIGNAL);
      if (sent > 0) {
        data += sent;
        size -= static_cast<std::size_t>(sent);
      } else if (errno != EINTR) {
        return std::strerror(errno);
      }
    }
    return {};
  }

  [[noreturn]] void fail_after_send_error() {
    if (sender_.joinable()) sender_.join();
    to_ffmpeg_.reset();
    const int exit_code = ffmpeg_->wait();
    fail("ffmpeg stopped reading frames for " + output_.string() + " after " +
         std::to_string(frames_sent_) + " frames (" + send_error_ + ") " +
         describe_exit(exit_code) + ": " + errors_.tail());
  }

  // A failure is final: later calls repeat it, and nothing is ever published.
  [[noreturn]] void fail(std::string message) {
    failure_ = std::move(message);
    throw std::runtime_error(failure_);
  }
  void throw_if_failed() const {
    if (!failure_.empty()) {
      throw std::runtime_error(failure_);
    }
  }

  std::filesystem::path output_;
  int width_;
  int height_;
  int frames_ = 0;
  bool published_ = false;
  std::string failure_;  // empty while all is well
  CapturedOutput errors_;
  std::unique_ptr<TemporaryFile> temporary_;
  UniqueFd to_ffmpeg_;
  std::unique_ptr<ChildProcess> ffmpeg_;
  std::mutex mutex_;  // guards the members below it
  std::condition_variable changed_;
  std::deque<std::vector<std::uint8_t>> queued_;
  std::vector<std::vector<std::uint8_t>> spare_;  // sent frames' buffers, for reuse
  bool stopping_ = false;
  std::string send_error_;  // set by the sender when ffmpeg stopped reading
  int frames_sent_ = 0;
  std::thread sender_;  // last: it starts once everything it uses exists
};

VideoEncoder::VideoEncoder(const std::filesystem::path& output, int width, int height,
                           const VideoOptions& options)
    : impl_(std::make_unique<Impl>(output, width, height, options)) {}
VideoEncoder::~VideoEncoder() = default;
VideoEncoder::VideoEncoder(VideoEncoder&&) noexcept = default;
VideoEncoder& VideoEncoder::operator=(VideoEncoder&&) noexcept = default;

void VideoEncoder::add_frame(const Image& frame) { impl_->add_frame(frame); }
void VideoEncoder::finish() { impl_->finish(); }
int VideoEncoder::frames_added() const { return impl_->frames_added(); }
const std::filesystem::path& VideoEncoder::output() const { return impl_->output(); }

VideoInfo probe_video(const std::filesystem::path& video, const std::string& ffprobe_executable) {
  const std::filesystem::path ffprobe =
      require_tool(ffprobe_executable, "(it ships ffprobe) to inspect videos");
  const CapturedRun run =
      run_and_capture(ffprobe, {"-v", "error", "-count_frames", "-select_streams", "v:0",
                                "-show_entries", "stream=width,height,nb_read_frames", "-of",
                                "default=noprint_wrappers=1", video.string()});
  if (run.exit_code != 0) {
    throw std::runtime_error("ffprobe cannot read " + video.string() + " " +
                             describe_exit(run.exit_code) + ": " + run.error_tail);
  }
  VideoInfo info;
  std::optional<int> width, height, frames;
  std::istringstream lines(run.standard_output);
  std::string line;
  while (std::getline(lines, line)) {
    const std::size_t equals = line.find('=');
    if (equals == std::string::npos) {
      continue;
    }
    const std::string key = line.substr(0, equals);
    const std::string value = line.substr(equals + 1);
    try {
      if (key == "width") {
        width = std::stoi(value);
      } else if (key == "height") {
        height = std::stoi(value);
      } else if (key == "nb_read_frames") {
        frames = std::stoi(value);
      }
    } catch (const std::exception&) {
      // A value such as "N/A"; reported below as missing.
    }
  }
  if (!width || !height || !frames) {
    throw std::runtime_error("ffprobe found no decodable video stream in " + video.string() +
                             ": \"" + run.standard_output + "\"");
  }
  info.width = *width;
  info.height = *height;
  info.frame_count = *frames;
  return info;
}

}  // namespace graspless::render
