#pragma once

#include <filesystem>
#include <string_view>

namespace graspless {

// Writes `contents` to a temporary file beside `path`, flushes it and renames it over `path`, so an
// interrupted run never leaves a partial file. Throws std::runtime_error on I/O failure.
void write_file_atomically(const std::filesystem::path& path, std::string_view contents);

}  // namespace graspless
