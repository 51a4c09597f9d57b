#pragma once

#include <sys/types.h>

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace graspless::render {

// The executable `name` would run: itself when it contains a '/', otherwise the first match on
// PATH. Empty when there is none or it is not executable.
std::optional<std::filesystem::path> find_executable(std::string_view name);

// A file descriptor closed with its owner.
class UniqueFd {
 public:
  UniqueFd() = default;
  explicit UniqueFd(int fd) : fd_(fd) {}
  ~UniqueFd() { reset(); }
  UniqueFd(UniqueFd&& other) noexcept : fd_(other.release()) {}
  UniqueFd& operator=(UniqueFd&& other) noexcept;
  UniqueFd(const UniqueFd&) = delete;
  UniqueFd& operator=(const UniqueFd&) = delete;

  int get() const { return fd_; }
  bool valid() const { return fd_ >= 0; }
  int release();
  void reset();

 private:
  int fd_ = -1;
};

// An in-memory file (memfd) that collects a child's stderr for error messages.
class CapturedOutput {
 public:
  CapturedOutput();
  int fd() const { return fd_.get(); }
  // The last `max_bytes` written so far, trimmed.
  std::string tail(std::size_t max_bytes = 2000) const;

 private:
  UniqueFd fd_;
};

// A spawned program (posix_spawn, no shell). The destructor kills and reaps a child still running.
class ChildProcess {
 public:
  struct Streams {
    int stdin_fd = -1;   // -1: /dev/null
    int stdout_fd = -1;  // -1: /dev/null
    int stderr_fd = -1;  // -1: /dev/null
  };

  // Throws std::runtime_error naming the program when it cannot be started.
  ChildProcess(const std::filesystem::path& executable, const std::vector<std::string>& arguments,
               const Streams& streams);
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  // Waits for the exit. Returns the exit code, or 128 + signal number when it was killed.
  int wait();
  // Sends SIGKILL (if still running) and waits.
  void kill_and_wait();

 private:
  pid_t pid_ = -1;
  std::optional<int> status_;
};

struct CapturedRun {
  int exit_code = 0;
  std::string standard_output;
  std::string error_tail;
};

// Runs the program to completion, collecting its standard output.
CapturedRun run_and_capture(const std::filesystem::path& executable,
                            const std::vector<std::string>& arguments);

// "(exit status 1)" or "(killed by signal 9)" for messages.
std::string describe_exit(int exit_code);

}  // namespace graspless::render
