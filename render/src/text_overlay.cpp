#include "graspless/render/text_overlay.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <stdexcept>

#include "font5x7.hpp"

namespace graspless::render {
namespace {

// One column and two rows of spacing between glyphs and lines, in font pixels.
constexpr int kAdvance = kGlyphWidth + 1;
constexpr int kLineHeight = kGlyphHeight + 2;

void check_scale(int scale) {
  if (scale < 1) {
    throw std::invalid_argument("text scale must be at least 1, got " + std::to_string(scale));
  }
}

std::uint8_t blend_channel(std::uint8_t under, std::uint8_t over, unsigned alpha) {
  return static_cast<std::uint8_t>((over * alpha + under * (255U - alpha) + 127U) / 255U);
}

// Blends `color` (with its alpha) over the image in the rectangle, clipped to the image.
void blend_rectangle(Image& image, int x0, int y0, int width, int height, Rgba8 color) {
  const int x_begin = std::max(x0, 0);
  const int y_begin = std::max(y0, 0);
  const int x_end = std::min(x0 + width, image.width());
  const int y_end = std::min(y0 + height, image.height());
  for (int y = y_begin; y < y_end; ++y) {
    auto row = image.row(y);
    for (int x = x_begin; x < x_end; ++x) {
      std::uint8_t* pixel = &row[static_cast<std::size_t>(x) * 4];
      pixel[0] = blend_channel(pixel[0], color.r, color.a);
      pixel[1] = blend_channel(pixel[1], color.g, color.a);
      pixel[2] = blend_channel(pixel[2], color.b, color.a);
    }
  }
}

int line_count(std::string_view text) {
  return 1 + static_cast<int>(std::ranges::count(text, '\n'));
}

}  // namespace

int text_width(std::string_view text, int scale) {
  check_scale(scale);
  std::size_t longest = 0;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    longest = std::max(longest, end - start);
    start = end + 1;
  }
  // No trailing spacing after the last glyph.
  return longest == 0 ? 0 : (static_cast<int>(longest) * kAdvance - 1) * scale;
}

int text_height(std::string_view text, int scale) {
  check_scale(scale);
  return (line_count(text) * kLineHeight - (kLineHeight - kGlyphHeight)) * scale;
}

void draw_text(Image& image, int x, int y, std::string_view text, const TextStyle& style) {
  const int scale = style.scale;
  const int padding = style.backdrop ? std::max(style.padding, 0) : 0;
  if (style.backdrop) {
    blend_rectangle(image, x, y, text_width(text, scale) + 2 * padding,
                    text_height(text, scale) + 2 * padding, *style.backdrop);
  }
  int pen_x = x + padding;
  int pen_y = y + padding;
  for (const char character : text) {
    if (character == '\n') {
      pen_x = x + padding;
      pen_y += kLineHeight * scale;
      continue;
    }
    const GlyphRows& rows = glyph(character);
    for (int row = 0; row < kGlyphHeight; ++row) {
      for (int column = 0; column < kGlyphWidth; ++column) {
        if ((rows[row] >> (kGlyphWidth - 1 - column) & 1U) != 0) {
          blend_rectangle(image, pen_x + column * scale, pen_y + row * scale, scale, scale,
                          style.color);
        }
      }
    }
    pen_x += kAdvance * scale;
  }
}

std::string format_caption(double time_s, std::string_view action, int index, int count) {
  std::array<char, 32> time{};
  std::snprintf(time.data(), time.size(), "%.2f", time_s);
  return "t = " + std::string(time.data()) + " s  " + std::string(action) + " " +
         std::to_string(index) + "/" + std::to_string(count);
}

}  // namespace graspless::render
