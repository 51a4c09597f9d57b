#pragma once

#include <cstdio>
#include <filesystem>

namespace graspless::render {

// A uniquely named file beside a target path that is removed unless committed, so an interrupted
// or failed write never leaves a partial target (and never clobbers the old one).
class TemporaryFile {
 public:
  // Creates the file; `keep_extension` keeps the target's extension on the temporary name (tools
  // such as ffmpeg pick the format by it). Throws std::runtime_error naming the directory.
  explicit TemporaryFile(const std::filesystem::path& target, bool keep_extension = false);
  ~TemporaryFile();
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;

  const std::filesystem::path& path() const { return path_; }
  // The open file for writing; nullptr after close_stream().
  std::FILE* stream() const { return stream_; }
  // Flushes to disk and closes; throws std::runtime_error on failure.
  void close_stream();
  // Renames the file over the target. Throws std::runtime_error naming both paths.
  void commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path path_;
  std::FILE* stream_ = nullptr;
  bool committed_ = false;
};

}  // namespace graspless::render
