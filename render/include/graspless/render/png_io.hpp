#pragma once

#include <filesystem>

#include "graspless/render/image.hpp"

namespace graspless::render {

// Writes an 8-bit RGBA PNG atomically: into a temporary file beside `path`, then renamed over it,
// so readers never see a partial file. Throws std::runtime_error naming the path on failure.
void write_png(const Image& image, const std::filesystem::path& path);

// Reads any PNG as 8-bit RGBA (row 0 at the top). Throws std::runtime_error naming the path.
Image read_png(const std::filesystem::path& path);

}  // namespace graspless::render
