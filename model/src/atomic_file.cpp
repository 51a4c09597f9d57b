#include "graspless/model/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>

namespace graspless {
namespace {

[[noreturn]] void throw_io_error(const std::string& what, const std::filesystem::path& path) {
  throw std::runtime_error(what + " '" + path.string() + "': " + std::strerror(errno));
}

}  // namespace

void write_file_atomically(const std::filesystem::path& path, std::string_view contents) {
  const std::filesystem::path directory =
      path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  // Built piecewise: GCC 12 warns falsely (-Wrestrict) on "." + std::string.
  std::string hidden_name(1, '.');
  hidden_name.append(path.filename().string()).append(".XXXXXX");
  std::string temporary = (directory / hidden_name).string();
  const int fd = ::mkostemp(temporary.data(), O_CLOEXEC);
  if (fd < 0) throw_io_error("cannot create a temporary file for", path);
  const char* data = contents.data();
  std::size_t remaining = contents.size();
  while (remaining > 0) {
    const ssize_t written = ::write(fd, data, remaining);
    if (written < 0) {
      if (errno == EINTR) continue;
      ::close(fd);
      ::unlink(temporary.c_str());
      throw_io_error("cannot write", path);
    }
    data += written;
    remaining -= static_cast<std::size_t>(written);
  }
  // mkstemp creates 0600; outputs are ordinary files.
  ::fchmod(fd, 0644);
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    ::unlink(temporary.c_str());
    throw_io_error("cannot flush", path);
  }
  if (::rename(temporary.c_str(), path.c_str()) != 0) {
    ::unlink(temporary.c_str());
    throw_io_error("cannot rename the temporary file onto", path);
  }
  // The rename lives in the directory: until the directory is on disk, a crash can bring back the
  // old file (or none) even though the new contents were flushed.
  const int directory_fd = ::open(directory.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (directory_fd < 0) throw_io_error("cannot open the directory of", path);
  const int synced = ::fsync(directory_fd);
  ::close(directory_fd);
  if (synced != 0 && errno != EINVAL) throw_io_error("cannot flush the directory of", path);
}

}  // namespace graspless
