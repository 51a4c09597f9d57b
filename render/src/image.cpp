#include "graspless/render/image.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace graspless::render {

Image::Image(int width, int height, Rgba8 fill) : width_(width), height_(height) {
  if (width < 0 || height < 0) {
    throw std::invalid_argument("image size must not be negative, got " + std::to_string(width) +
                                "x" + std::to_string(height));
  }
  bytes_.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4);
  for (std::size_t i = 0; i < bytes_.size(); i += 4) {
    bytes_[i] = fill.r;
    bytes_[i + 1] = fill.g;
    bytes_[i + 2] = fill.b;
    bytes_[i + 3] = fill.a;
  }
}

std::span<std::uint8_t> Image::row(int y) {
  return std::span(bytes_).subspan(offset(0, y), static_cast<std::size_t>(width_) * 4);
}

std::span<const std::uint8_t> Image::row(int y) const {
  return std::span(bytes_).subspan(offset(0, y), static_cast<std::size_t>(width_) * 4);
}

std::size_t Image::offset(int x, int y) const {
  if (!contains(x, y) && !(x == 0 && y >= 0 && y < height_)) {
    throw std::out_of_range("pixel (" + std::to_string(x) + ", " + std::to_string(y) +
                            ") is outside the " + std::to_string(width_) + "x" +
                            std::to_string(height_) + " image");
  }
  return (static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
          static_cast<std::size_t>(x)) *
         4;
}

Rgba8 Image::pixel(int x, int y) const {
  const std::size_t i = offset(x, y);
  return {bytes_[i], bytes_[i + 1], bytes_[i + 2], bytes_[i + 3]};
}

void Image::set_pixel(int x, int y, Rgba8 color) {
  const std::size_t i = offset(x, y);
  bytes_[i] = color.r;
  bytes_[i + 1] = color.g;
  bytes_[i + 2] = color.b;
  bytes_[i + 3] = color.a;
}

void Image::flip_vertically() {
  for (int top = 0, bottom = height_ - 1; top < bottom; ++top, --bottom) {
    std::ranges::swap_ranges(row(top), row(bottom));
  }
}

}  // namespace graspless::render
