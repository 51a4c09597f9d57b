#include "temporary_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

namespace graspless::render {
namespace {

std::string errno_text() { return std::strerror(errno); }

}  // namespace

TemporaryFile::TemporaryFile(const std::filesystem::path& target, bool keep_extension)
    : target_(target) {
  const std::filesystem::path directory =
      target.has_parent_path() ? target.parent_path() : std::filesystem::path(".");
  const std::string suffix = keep_extension ? target.extension().string() : std::string();
  // A hidden name, so directory listings and globs of finished outputs skip it.
  std::string hidden_name(".");
  hidden_name.append(target.filename().string()).append(".tmp-XXXXXX").append(suffix);
  const std::string pattern = (directory / hidden_name).string();
  std::vector<char> name(pattern.begin(), pattern.end());
  name.push_back('\0');
  const int descriptor = ::mkstemps(name.data(), static_cast<int>(suffix.size()));
  if (descriptor < 0) {
    throw std::runtime_error("cannot create a temporary file in " + directory.string() + " for " +
                             target.string() + ": " + errno_text());
  }
  path_ = name.data();
  // mkstemps makes the file private (0600); outputs are meant to be shared like any other file.
  ::fchmod(descriptor, 0644);
  stream_ = ::fdopen(descriptor, "wb");  // NOLINT(cppcoreguidelines-owning-memory): closed below
  if (stream_ == nullptr) {
    ::close(descriptor);
    std::filesystem::remove(path_);
    throw std::runtime_error("cannot open " + path_.string() + ": " + errno_text());
  }
}

TemporaryFile::~TemporaryFile() {
  if (stream_ != nullptr) {
    std::fclose(stream_);  // NOLINT(cppcoreguidelines-owning-memory)
  }
  if (!committed_) {
    std::error_code ignored;
    std::filesystem::remove(path_, ignored);
  }
}

void TemporaryFile::close_stream() {
  if (stream_ == nullptr) {
    return;
  }
  const bool flushed = std::fflush(stream_) == 0 && ::fsync(::fileno(stream_)) == 0;
  const std::string flush_error = flushed ? std::string() : errno_text();
  const bool closed = std::fclose(stream_) == 0;  // NOLINT(cppcoreguidelines-owning-memory)
  stream_ = nullptr;
  if (!flushed || !closed) {
    throw std::runtime_error("writing " + path_.string() +
                             " failed: " + (flushed ? errno_text() : flush_error));
  }
}

namespace {

// fsync of a file or directory by name. A file written by another process (ffmpeg's video) was
// never flushed by us, and a rename is durable only once its directory is.
bool sync_path(const std::filesystem::path& path, int flags) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | flags);
  if (fd < 0) return false;
  const bool synced = ::fsync(fd) == 0 || errno == EINVAL;
  ::close(fd);
  return synced;
}

}  // namespace

void TemporaryFile::commit() {
  close_stream();
  if (!sync_path(path_, 0)) {
    throw std::runtime_error("cannot flush " + path_.string() + ": " + errno_text());
  }
  std::error_code error;
  std::filesystem::rename(path_, target_, error);
  if (error) {
    throw std::runtime_error("cannot rename " + path_.string() + " to " + target_.string() + ": " +
                             error.message());
  }
  committed_ = true;
  const std::filesystem::path directory =
      target_.has_parent_path() ? target_.parent_path() : std::filesystem::path(".");
  if (!sync_path(directory, O_DIRECTORY)) {
    throw std::runtime_error("cannot flush the directory of " + target_.string() + ": " +
                             errno_text());
  }
}

}  // namespace graspless::render
