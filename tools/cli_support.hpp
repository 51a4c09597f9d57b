#pragma once

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "graspless/report/bundle.hpp"

namespace graspless::cli {

// Exit codes (plus 130/143 after SIGINT/SIGTERM).
inline constexpr int kSuccess = 0;
inline constexpr int kNegative = 1;  // no plan found, validation failed, regression
inline constexpr int kBadInput = 2;
inline constexpr int kInternalError = 3;

// A number that `accepts` takes; otherwise "value TEXT not in range: expected EXPECTED". Written
// out because CLI::Range and CLI::PositiveNumber let "nan" through, and a NaN budget would never
// run out. Text that is not a number at all is refused the same way.
CLI::Validator number_validator(std::function<bool(double)> accepts, std::string expected,
                                std::string type_name);

// Seconds for a budget: positive and finite.
inline CLI::Validator finite_positive_seconds() {
  return number_validator([](double v) { return std::isfinite(v) && v > 0.0; },
                          "a positive, finite number of seconds", "POSITIVE");
}

// What a subcommand does once its arguments are parsed; returns the exit code.
using Action = std::function<int()>;

// The command as typed, with arguments quoted where a shell would need it: shown in reports so
// a run can be repeated.
std::string command_line(int argc, const char* const* argv);

// Catches SIGINT and SIGTERM while alive, so long commands can stop cleanly, keep what they
// finished and leave no partial file. A signal handler can only reach static storage: the flag
// below is the one piece of process-wide state, owned by this class and restored on destruction.
class InterruptGuard {
 public:
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

  const std::atomic<bool>& flag() const;
  bool interrupted() const { return flag().load(); }
  // 128 + the signal number (130 for SIGINT, 143 for SIGTERM).
  int exit_code() const;

 private:
  struct sigaction previous_int_ {};
  struct sigaction previous_term_ {};
};

// A single self-overwriting progress line on standard error, shown only on a terminal.
class ProgressLine {
 public:
  ProgressLine();
  ~ProgressLine();
  void update(const std::string& text);  // rate-limited
  void clear();
  bool enabled() const { return enabled_; }

 private:
  bool enabled_;
  bool shown_ = false;
  std::chrono::steady_clock::time_point last_{};
};

// Prints "graspless: <message>" on standard error.
void print_error(const std::string& message);

// Checks an output file before any long work starts, so a run never ends in a file it cannot
// write or in one it must not write. Throws InputError naming the option and the path when the
// path exists and is not a regular file (a device, a directory, a pipe, or a symlink to one: the
// write would replace the node, or could not happen), when it is one of `inputs` (compared by
// device and inode, so other spellings and hard links count), or when its directory cannot be
// created or written (tested by creating a file in it). A symlink to a regular file is followed:
// its target is written and the link kept. Returns the path to write.
std::filesystem::path prepare_output_path(const std::filesystem::path& path,
                                          const std::string& option,
                                          const std::vector<std::filesystem::path>& inputs = {});

// Holds an output folder for one run (an exclusive flock on the folder itself, released when the
// process ends however it ends), so two runs writing into one folder cannot leave a mix of files.
class DirectoryLock {
 public:
  DirectoryLock() = default;
  explicit DirectoryLock(int fd) : fd_(fd) {}
  ~DirectoryLock();
  DirectoryLock(DirectoryLock&& other) noexcept : fd_(other.fd_) { other.fd_ = -1; }
  DirectoryLock& operator=(DirectoryLock&& other) noexcept;
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;

 private:
  int fd_ = -1;
};

// The same for an output folder and the files a command writes into it: the folder may exist (it
// must then be a directory) and is created when missing. Also refuses a folder another graspless
// run is writing into; the returned lock keeps others out until it is destroyed.
[[nodiscard]] DirectoryLock prepare_output_directory(
    const std::filesystem::path& directory, const std::string& option,
    const std::vector<std::filesystem::path>& inputs, const std::vector<std::string>& file_names);

// One JSON output: a file written atomically, or standard output for "-".
class OutputFile {
 public:
  OutputFile(const std::string& path, const std::string& option,
             const std::vector<std::filesystem::path>& inputs = {});

  bool to_stdout() const { return to_stdout_; }
  // What to call it in messages.
  std::string name() const { return to_stdout_ ? "standard output" : path_.string(); }
  void write(std::string_view contents) const;
  // Where the command's own summary lines go: standard error while the file takes standard output.
  std::FILE* messages() const { return to_stdout_ ? stderr : stdout; }

 private:
  bool to_stdout_ = false;
  std::filesystem::path path_;
};

// The video options of render and verify.
struct VideoArguments {
  // --video-speed: seconds of motion per second of video, in [0.001, 1000]. Left out, a replay
  // plays in real time up to 30 s and faster beyond, so the video lasts 30 s.
  std::optional<double> speed;
  // --video-antialias: multisample the video's frames as the snapshots are (twice the time).
  bool antialias = false;
};
// Adds --video-speed and --video-antialias; returns them, for excludes().
std::vector<CLI::Option*> add_video_options(CLI::App& command, VideoArguments& video);
// What the bundle takes from them.
void apply_video_arguments(const VideoArguments& video, report::BundleOptions& options);

void add_stability_command(CLI::App& app, Action& action);
void add_faces_command(CLI::App& app, Action& action);
void add_plan_command(CLI::App& app, Action& action);
void add_check_plan_command(CLI::App& app, Action& action);
void add_bench_command(CLI::App& app, Action& action);
void add_bench_merge_command(CLI::App& app, Action& action);
// replay, validate and verify.
// `command_line` (the whole invocation) goes into the reports these commands write.
void add_replay_commands(CLI::App& app, Action& action, const std::string& command_line);
void add_render_command(CLI::App& app, Action& action, const std::string& command_line);
// export (tools/cmd_export.cpp).
void add_export_command(CLI::App& app, Action& action);
// regress and regress-merge (tools/cmd_regress.cpp).
void add_regress_commands(CLI::App& app, Action& action, const std::string& command_line);

}  // namespace graspless::cli
