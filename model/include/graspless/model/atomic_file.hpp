#pragma once

#include <filesystem>
#include <string_view>

namespace graspless {

// Writes `contents` to a temporary file beside `path`, fsyncs it, renames it over `path` and fsyncs
// the directory, so neither an interrupted run nor a crash leaves a partial file: readers see the
// old file or the new one, whole. Throws std::runtime_error on I/O failure (a full disk included),
// leaving the old file in place.
void write_file_atomically(const std::filesystem::path& path, std::string_view contents);

}  // namespace graspless
