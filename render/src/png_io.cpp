#include "graspless/render/png_io.hpp"

#include <png.h>

#include <cstring>
#include <stdexcept>
#include <string>

#include "temporary_file.hpp"

namespace graspless::render {

// libpng's simplified API reports errors through png_image::message instead of longjmp, so no C++
// object lives across a setjmp.
void write_png(const Image& image, const std::filesystem::path& path) {
  if (image.empty()) {
    throw std::runtime_error("cannot write an empty image to " + path.string());
  }
  TemporaryFile file(path);
  png_image description;
  std::memset(&description, 0, sizeof description);
  description.version = PNG_IMAGE_VERSION;
  description.width = static_cast<png_uint_32>(image.width());
  description.height = static_cast<png_uint_32>(image.height());
  description.format = PNG_FORMAT_RGBA;
  // A third larger and several times faster to write; still lossless.
  description.flags = PNG_IMAGE_FLAG_FAST;
  const int written =
      png_image_write_to_stdio(&description, file.stream(), 0, image.bytes().data(), 0, nullptr);
  if (written == 0) {
    const std::string message = description.message;
    png_image_free(&description);
    throw std::runtime_error("writing the PNG " + path.string() + " failed: " + message);
  }
  file.commit();
}

Image read_png(const std::filesystem::path& path) {
  png_image description;
  std::memset(&description, 0, sizeof description);
  description.version = PNG_IMAGE_VERSION;
  if (png_image_begin_read_from_file(&description, path.c_str()) == 0) {
    throw std::runtime_error("cannot read the PNG " + path.string() + ": " + description.message);
  }
  description.format = PNG_FORMAT_RGBA;
  Image image(static_cast<int>(description.width), static_cast<int>(description.height));
  if (png_image_finish_read(&description, nullptr, image.bytes().data(), 0, nullptr) == 0) {
    const std::string message = description.message;
    png_image_free(&description);
    throw std::runtime_error("cannot decode the PNG " + path.string() + ": " + message);
  }
  return image;
}

}  // namespace graspless::render
