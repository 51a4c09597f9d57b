#include "cli_support.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <stdexcept>
#include <string_view>

#include "graspless/model/atomic_file.hpp"
#include "graspless/model/scene.hpp"
#include "graspless/report/timeline.hpp"

namespace graspless::cli {
namespace {

// Written only by the signal handler; see InterruptGuard.
std::atomic<bool> g_interrupted{false};
std::atomic<int> g_signal{0};

extern "C" void on_signal(int signal_number) {
  g_signal.store(signal_number);
  g_interrupted.store(true);
}

}  // namespace

InterruptGuard::InterruptGuard() {
  g_interrupted.store(false);
  g_signal.store(0);
  struct sigaction action {};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, &previous_int_);
  sigaction(SIGTERM, &action, &previous_term_);
}

InterruptGuard::~InterruptGuard() {
  sigaction(SIGINT, &previous_int_, nullptr);
  sigaction(SIGTERM, &previous_term_, nullptr);
}

const std::atomic<bool>& InterruptGuard::flag() const { return g_interrupted; }

int InterruptGuard::exit_code() const { return 128 + g_signal.load(); }

ProgressLine::ProgressLine() : enabled_(::isatty(STDERR_FILENO) == 1) {}

ProgressLine::~ProgressLine() { clear(); }

void ProgressLine::update(const std::string& text) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (shown_ && now - last_ < std::chrono::milliseconds(100)) return;
  last_ = now;
  std::fprintf(stderr, "\r\033[K%s", text.c_str());
  std::fflush(stderr);
  shown_ = true;
}

void ProgressLine::clear() {
  if (!enabled_ || !shown_) return;
  std::fprintf(stderr, "\r\033[K");
  std::fflush(stderr);
  shown_ = false;
}

void print_error(const std::string& message) { std::cerr << "graspless: " << message << "\n"; }

namespace {

namespace fs = std::filesystem;

std::string quoted(const fs::path& path) { return "'" + path.string() + "'"; }

const char* kind_of(const struct stat& status) {
  if (S_ISDIR(status.st_mode)) return "a directory";
  if (S_ISCHR(status.st_mode)) return "a character device";
  if (S_ISBLK(status.st_mode)) return "a block device";
  if (S_ISFIFO(status.st_mode)) return "a pipe";
  if (S_ISSOCK(status.st_mode)) return "a socket";
  return "not a regular file";
}

void require_not_an_input(const fs::path& path, const struct stat& status,
                          const std::string& option, const std::vector<fs::path>& inputs) {
  for (const fs::path& input : inputs) {
    struct stat input_status {};
    if (::stat(input.c_str(), &input_status) != 0) continue;
    if (input_status.st_dev == status.st_dev && input_status.st_ino == status.st_ino) {
      throw InputError("option " + option + ": " + quoted(path) + " is the input " + quoted(input) +
                       "; writing it would destroy the input (choose another path)");
    }
  }
}

// Creating (and removing) a file is the only test that covers permissions, read-only mounts and
// root alike; access(2) says yes to root on a read-only directory.
void require_writable_directory(const fs::path& directory, const std::string& option,
                                const fs::path& for_path) {
  std::error_code error;
  fs::create_directories(directory, error);
  if (error || !fs::is_directory(directory)) {
    throw InputError("option " + option + ": cannot create the directory " + quoted(directory) +
                     " for " + quoted(for_path) +
                     (error ? " (" + error.message() + ")" : std::string(" (not a directory)")));
  }
  std::string probe = (directory / ".graspless-write-test.XXXXXX").string();
  const int fd = ::mkstemp(probe.data());
  if (fd < 0) {
    const std::string reason = std::strerror(errno);
    throw InputError("option " + option + ": cannot write into the directory " + quoted(directory) +
                     " (" + reason + ")");
  }
  ::close(fd);
  ::unlink(probe.c_str());
}

// /dev/stdout, /dev/fd/N and /proc/.../fd/N name another open file of this process (a terminal,
// a pipe, or whatever the shell redirected to). Renaming a new file over what they resolve to would
// replace the shell's redirect target behind its back, so they are refused like devices, however
// they are reached.
bool names_a_file_descriptor(const fs::path& path) {
  const auto under_descriptors = [](const fs::path& candidate) {
    const std::string text = fs::absolute(candidate).lexically_normal().string();
    return text.rfind("/proc/", 0) == 0 || text.rfind("/dev/fd/", 0) == 0;
  };
  fs::path current = path;
  for (int hop = 0; hop < 40; ++hop) {
    if (under_descriptors(current)) return true;
    std::error_code error;
    if (!fs::is_symlink(fs::symlink_status(current, error)) || error) return false;
    fs::path target = fs::read_symlink(current, error);
    if (error) return false;
    current = target.is_absolute() ? target : current.parent_path() / target;
  }
  return false;
}

}  // namespace

fs::path prepare_output_path(const fs::path& path, const std::string& option,
                             const std::vector<fs::path>& inputs) {
  fs::path target = path;
  if (names_a_file_descriptor(path)) {
    throw InputError("option " + option + ": " + quoted(path) +
                     " names an open file descriptor, not a file; expected a regular file or a "
                     "new path (use '-' for standard output where the option allows it)");
  }
  struct stat status {};
  if (::stat(path.c_str(), &status) == 0) {
    if (!S_ISREG(status.st_mode)) {
      throw InputError("option " + option + ": " + quoted(path) + " exists and is " +
                       kind_of(status) +
                       "; expected a regular file or a new path (use '-' for standard output "
                       "where the option allows it)");
    }
    require_not_an_input(path, status, option, inputs);
    // Renaming onto a symlink would replace the link; write its target instead.
    std::error_code error;
    if (fs::is_symlink(fs::symlink_status(path, error))) target = fs::canonical(path, error);
    if (error) target = path;
  } else if (errno != ENOENT && errno != ENOTDIR) {
    const std::string reason = std::strerror(errno);
    throw InputError("option " + option + ": cannot use " + quoted(path) + " (" + reason + ")");
  }
  const fs::path directory = target.has_parent_path() ? target.parent_path() : fs::path(".");
  require_writable_directory(directory, option, path);
  return target;
}

DirectoryLock::~DirectoryLock() {
  if (fd_ >= 0) ::close(fd_);
}

DirectoryLock& DirectoryLock::operator=(DirectoryLock&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = other.fd_;
    other.fd_ = -1;
  }
  return *this;
}

DirectoryLock prepare_output_directory(const fs::path& directory, const std::string& option,
                                       const std::vector<fs::path>& inputs,
                                       const std::vector<std::string>& file_names) {
  struct stat status {};
  if (::stat(directory.c_str(), &status) == 0 && !S_ISDIR(status.st_mode)) {
    throw InputError("option " + option + ": cannot create the directory " + quoted(directory) +
                     ": it exists and is " +
                     (S_ISREG(status.st_mode) ? "a regular file" : kind_of(status)));
  }
  require_writable_directory(directory, option, directory);
  const int fd = ::open(directory.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) {
    const std::string reason = std::strerror(errno);
    throw InputError("option " + option + ": cannot open the directory " + quoted(directory) +
                     " (" + reason + ")");
  }
  DirectoryLock lock(fd);
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    throw InputError("option " + option + ": another graspless run is writing into " +
                     quoted(directory) +
                     "; wait for it to finish or choose another folder (two runs in one folder "
                     "would leave a mix of their files)");
  }
  for (const std::string& name : file_names) prepare_output_path(directory / name, option, inputs);
  return lock;
}

OutputFile::OutputFile(const std::string& path, const std::string& option,
                       const std::vector<fs::path>& inputs) {
  if (path == "-") {
    to_stdout_ = true;
    return;
  }
  path_ = prepare_output_path(path, option, inputs);
}

void OutputFile::write(std::string_view contents) const {
  if (!to_stdout_) {
    write_file_atomically(path_, contents);
    return;
  }
  std::fwrite(contents.data(), 1, contents.size(), stdout);
  if (std::fflush(stdout) != 0 || std::ferror(stdout)) {
    throw std::runtime_error(std::string("cannot write to standard output: ") +
                             std::strerror(errno));
  }
}

std::string command_line(int argc, const char* const* argv) {
  std::string line;
  for (int i = 0; i < argc; ++i) {
    const std::string word = argv[i];
    const bool plain = !word.empty() && std::all_of(word.begin(), word.end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) != 0 ||
             std::string_view("_./=:,+-@%").find(c) != std::string_view::npos;
    });
    if (i > 0) line += ' ';
    if (plain) {
      line += word;
      continue;
    }
    line += '\'';
    for (const char c : word) line += c == '\'' ? std::string("'\\''") : std::string(1, c);
    line += '\'';
  }
  return line;
}

CLI::Validator number_validator(std::function<bool(double)> accepts, std::string expected,
                                std::string type_name) {
  return CLI::Validator(
      [accepts = std::move(accepts), expected = std::move(expected)](std::string& text) {
        double value = std::nan("");
        try {
          std::size_t used = 0;
          value = std::stod(text, &used);
          if (used != text.size()) value = std::nan("");
        } catch (const std::exception&) {
          value = std::nan("");
        }
        return std::isnan(value) || !accepts(value)
                   ? "value " + text + " not in range: expected " + expected
                   : std::string();
      },
      std::move(type_name));
}

std::vector<CLI::Option*> add_video_options(CLI::App& command, VideoArguments& video) {
  const CLI::Validator in_range = number_validator(
      [](double v) { return v >= report::kMinPlaybackSpeed && v <= report::kMaxPlaybackSpeed; },
      "seconds of motion per second of video in [0.001, 1000]", "SPEED");
  CLI::Option* speed =
      command
          .add_option("--video-speed", video.speed,
                      "Video playback speed: seconds of motion per second of video, in [0.001, "
                      "1000] (default: real time, or faster for replays over 30 s so that the "
                      "video lasts 30 s); the video may last at most 30 minutes, and its caption "
                      "shows the speed")
          ->check(in_range);
  CLI::Option* antialias = command.add_flag(
      "--video-antialias", video.antialias,
      "Render the video's frames with 4x multisampling, as the PNG snapshots always are (smoother "
      "edges, about twice the video's time)");
  return {speed, antialias};
}

void apply_video_arguments(const VideoArguments& video, report::BundleOptions& options) {
  options.playback_speed = video.speed;
  options.video_samples = video.antialias ? options.samples : 1;
}

}  // namespace graspless::cli
