#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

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

// A typeface rendered once into bitmaps of its printable ASCII glyphs (32..126; anything else is
// drawn as '?'), so drawing needs no font library and a Font can be shared between threads.
class Font {
 public:
  // The built-in 5x7 font, each font pixel `scale` x `scale` image pixels. Throws
  // std::invalid_argument for a scale below 1.
  static Font built_in(int scale);
  // A TrueType font through FreeType at `pixel_size` pixels per em. Throws std::runtime_error
  // naming the file when FreeType cannot read it, std::invalid_argument for a size below 4.
  static Font true_type(const std::filesystem::path& file, int pixel_size);
  // DejaVu Sans (Debian's fonts-dejavu-core) at `pixel_size`, or the built-in font at about that
  // size when the font file is missing.
  static Font caption(int pixel_size);

  bool anti_aliased() const { return anti_aliased_; }
  // Size in image pixels of the text (lines split at '\n') without padding.
  int width(std::string_view text) const;
  int height(std::string_view text) const;
  // As draw_text, in this font (style.scale is not used).
  void draw(Image& image, int x, int y, std::string_view text, const TextStyle& style) const;

 private:
  struct Glyph {
    int width = 0;
    int height = 0;
    int left = 0;  // from the pen to the bitmap's left edge
    int top = 0;   // from the baseline up to the bitmap's top edge
    int advance = 0;
    std::vector<std::uint8_t> coverage;  // width x height, 0..255
  };
  Font() = default;
  const Glyph& glyph(char character) const;

  std::vector<Glyph> glyphs_;  // kFirst..kLast
  int ascent_ = 0;
  int line_height_ = 0;
  bool anti_aliased_ = false;
};

inline constexpr const char* kCaptionFontFile = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

// The video caption, e.g. "t = 12.30 s  move 5/20".
std::string format_caption(double time_s, std::string_view action, int index, int count);

}  // namespace graspless::render
