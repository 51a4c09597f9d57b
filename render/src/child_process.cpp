#include "child_process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

extern char** environ;  // NOLINT(readability-identifier-naming): POSIX's name

namespace graspless::render {
namespace {

bool is_executable_file(const std::filesystem::path& path) {
  struct stat info {};
  return ::stat(path.c_str(), &info) == 0 && S_ISREG(info.st_mode) &&
         ::access(path.c_str(), X_OK) == 0;
}

std::string trim(std::string text) {
  const auto not_space = [](unsigned char c) { return std::isspace(c) == 0; };
  text.erase(text.begin(), std::find_if(text.begin(), text.end(), not_space));
  text.erase(std::find_if(text.rbegin(), text.rend(), not_space).base(), text.end());
  return text;
}

}  // namespace

std::optional<std::filesystem::path> find_executable(std::string_view name) {
  if (name.empty()) {
    return std::nullopt;
  }
  if (name.find('/') != std::string_view::npos) {
    const std::filesystem::path path(name);
    return is_executable_file(path) ? std::optional(path) : std::nullopt;
  }
  const char* search_path = std::getenv("PATH");  // NOLINT(concurrency-mt-unsafe): read only
  const std::string_view directories = search_path != nullptr ? search_path : "/usr/bin:/bin";
  std::size_t start = 0;
  while (start <= directories.size()) {
    const std::size_t end = std::min(directories.find(':', start), directories.size());
    const std::string_view directory = directories.substr(start, end - start);
    // An empty PATH entry means the current directory.
    const std::filesystem::path candidate =
        std::filesystem::path(directory.empty() ? "." : directory) / name;
    if (is_executable_file(candidate)) {
      return candidate;
    }
    start = end + 1;
  }
  return std::nullopt;
}

UniqueFd& UniqueFd::operator=(UniqueFd&& other) noexcept {
  if (this != &other) {
    reset();
    fd_ = other.release();
  }
  return *this;
}

int UniqueFd::release() {
  const int fd = fd_;
  fd_ = -1;
  return fd;
}

void UniqueFd::reset() {
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
}

CapturedOutput::CapturedOutput() : fd_(::memfd_create("graspless-child-stderr", MFD_CLOEXEC)) {
  if (!fd_.valid()) {
    throw std::runtime_error(std::string("cannot create a buffer for a child's messages: ") +
                             std::strerror(errno));
  }
}

std::string CapturedOutput::tail(std::size_t max_bytes) const {
  struct stat info {};
  if (::fstat(fd_.get(), &info) != 0 || info.st_size <= 0) {
    return {};
  }
  const auto size = static_cast<std::size_t>(info.st_size);
  const std::size_t length = std::min(size, max_bytes);
  std::string text(length, '\0');
  const ssize_t got = ::pread(fd_.get(), text.data(), length, static_cast<off_t>(size - length));
  text.resize(got > 0 ? static_cast<std::size_t>(got) : 0);
  return trim(std::move(text));
}

ChildProcess::ChildProcess(const std::filesystem::path& executable,
                           const std::vector<std::string>& arguments, const Streams& streams) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  const int targets[] = {STDIN_FILENO, STDOUT_FILENO, STDERR_FILENO};
  const int sources[] = {streams.stdin_fd, streams.stdout_fd, streams.stderr_fd};
  for (int i = 0; i < 3; ++i) {
    if (sources[i] >= 0) {
      // dup2 clears close-on-exec on the copy, so only these three reach the child.
      posix_spawn_file_actions_adddup2(&actions, sources[i], targets[i]);
    } else {
      posix_spawn_file_actions_addopen(&actions, targets[i], "/dev/null",
                                       i == 0 ? O_RDONLY : O_WRONLY, 0);
    }
  }
  std::vector<std::string> argument_storage;
  argument_storage.push_back(executable.string());
  argument_storage.insert(argument_storage.end(), arguments.begin(), arguments.end());
  std::vector<char*> argv;
  argv.reserve(argument_storage.size() + 1);
  for (std::string& argument : argument_storage) {
    argv.push_back(argument.data());
  }
  argv.push_back(nullptr);
  const int error =
      ::posix_spawn(&pid_, executable.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (error != 0) {
    pid_ = -1;
    throw std::runtime_error("cannot start " + executable.string() + ": " + std::strerror(error));
  }
}

ChildProcess::~ChildProcess() { kill_and_wait(); }

int ChildProcess::wait() {
  while (!status_) {
    int status = 0;
    if (::waitpid(pid_, &status, 0) == pid_) {
      status_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    } else if (errno != EINTR) {
      status_ = -1;  // not our child any more; nothing to reap
    }
  }
  return *status_;
}

void ChildProcess::kill_and_wait() {
  if (pid_ > 0 && !status_) {
    ::kill(pid_, SIGKILL);
    wait();
  }
}

CapturedRun run_and_capture(const std::filesystem::path& executable,
                            const std::vector<std::string>& arguments) {
  int pipe_ends[2];
  if (::pipe2(pipe_ends, O_CLOEXEC) != 0) {
    throw std::runtime_error(std::string("cannot create a pipe: ") + std::strerror(errno));
  }
  UniqueFd read_end(pipe_ends[0]);
  UniqueFd write_end(pipe_ends[1]);
  CapturedOutput errors;
  ChildProcess child(executable, arguments,
                     {.stdout_fd = write_end.get(), .stderr_fd = errors.fd()});
  write_end.reset();  // so reading ends when the child exits
  CapturedRun run;
  char buffer[4096];
  for (;;) {
    const ssize_t got = ::read(read_end.get(), buffer, sizeof buffer);
    if (got > 0) {
      run.standard_output.append(buffer, static_cast<std::size_t>(got));
    } else if (got == 0 || errno != EINTR) {
      break;
    }
  }
  run.exit_code = child.wait();
  run.error_tail = errors.tail();
  return run;
}

std::string describe_exit(int exit_code) {
  if (exit_code > 128) {
    return "(killed by signal " + std::to_string(exit_code - 128) + ")";
  }
  return "(exit status " + std::to_string(exit_code) + ")";
}

}  // namespace graspless::render
