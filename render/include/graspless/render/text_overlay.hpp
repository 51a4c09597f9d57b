#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "graspless/render/image.hpp"

namespace graspless::render {

struct TextStyle {
  Rgba8 color{255, 255, 255, 255};
  int scale = 2;  // each font pixel becomes scale x scale image pixels
  // Blended behind the text for contrast on any background; none when empty.
  std::optional<Rgba8> backdrop = Rgba8{20, 24, 32, 170};
  int padding = 4;  // image pixels of backdrop around the text
};

// Size in image pixels of the text (lines split at '\n') without padding, in the built-in 5x7 font.
int text_width(std::string_view text, int scale);
int text_height(std::string_view text, int scale);

// Draws the text with the top-left corner of its backdrop at (x, y), clipped to the image.
// Characters outside printable ASCII (32..126) are drawn as '?'.
void draw_text(Image& image, int x, int y, std::string_view text, const TextStyle& style = {});

// The video caption, e.g. "t = 12.30 s  move 5/20".
std::string format_caption(double time_s, std::string_view action, int index, int count);

}  // namespace graspless::render
