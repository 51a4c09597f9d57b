#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace graspless::render {

// One 8-bit-per-channel RGBA pixel.
struct Rgba8 {
  std::uint8_t r = 0;
  std::uint8_t g = 0;
  std::uint8_t b = 0;
  std::uint8_t a = 255;

  friend bool operator==(const Rgba8&, const Rgba8&) = default;
};

// A tightly packed RGBA8 image; row 0 is the top row (the order of PNG files and video frames).
class Image {
 public:
  Image() = default;
  // Throws std::invalid_argument for a negative size.
  Image(int width, int height, Rgba8 fill = {});

  int width() const { return width_; }
  int height() const { return height_; }
  bool empty() const { return width_ == 0 || height_ == 0; }

  // width * height * 4 bytes, row by row from the top.
  std::span<std::uint8_t> bytes() { return bytes_; }
  std::span<const std::uint8_t> bytes() const { return bytes_; }
  std::span<std::uint8_t> row(int y);
  std::span<const std::uint8_t> row(int y) const;

  bool contains(int x, int y) const { return x >= 0 && y >= 0 && x < width_ && y < height_; }
  // Throw std::out_of_range outside the image.
  Rgba8 pixel(int x, int y) const;
  void set_pixel(int x, int y, Rgba8 color);

  // Swaps rows top-to-bottom (OpenGL reads pixels bottom-up).
  void flip_vertically();

  friend bool operator==(const Image&, const Image&) = default;

 private:
  std::size_t offset(int x, int y) const;

  int width_ = 0;
  int height_ = 0;
  std::vector<std::uint8_t> bytes_;
};

}  // namespace graspless::render
