// Font: glyph bitmaps from FreeType or from the built-in 5x7 font, and drawing with them.
#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <memory>
#include <stdexcept>
#include <string>

#include "font5x7.hpp"
#include "graspless/render/text_overlay.hpp"

namespace graspless::render {
namespace {

constexpr int kGlyphCount = kLastGlyph - kFirstGlyph + 1;

// One FreeType library and face, released together.
class FreeTypeFace {
 public:
  FreeTypeFace(const std::filesystem::path& file, int pixel_size) {
    if (FT_Init_FreeType(&library_) != 0) {
      throw std::runtime_error("FreeType could not be initialised");
    }
    if (FT_New_Face(library_, file.c_str(), 0, &face_) != 0) {
      FT_Done_FreeType(library_);
      throw std::runtime_error("cannot read the font '" + file.string() +
                               "' (install the Debian package fonts-dejavu-core)");
    }
    FT_Set_Pixel_Sizes(face_, 0, static_cast<FT_UInt>(pixel_size));
  }
  ~FreeTypeFace() {
    FT_Done_Face(face_);
    FT_Done_FreeType(library_);
  }
  FreeTypeFace(const FreeTypeFace&) = delete;
  FreeTypeFace& operator=(const FreeTypeFace&) = delete;

  FT_Face face() const { return face_; }

 private:
  FT_Library library_ = nullptr;
  FT_Face face_ = nullptr;
};

std::uint8_t blend(std::uint8_t under, std::uint8_t over, unsigned alpha) {
  return static_cast<std::uint8_t>((over * alpha + under * (255U - alpha) + 127U) / 255U);
}

void blend_pixel(Image& image, int x, int y, Rgba8 color, unsigned alpha) {
  if (x < 0 || y < 0 || x >= image.width() || y >= image.height() || alpha == 0) return;
  std::uint8_t* pixel = &image.row(y)[static_cast<std::size_t>(x) * 4];
  pixel[0] = blend(pixel[0], color.r, alpha);
  pixel[1] = blend(pixel[1], color.g, alpha);
  pixel[2] = blend(pixel[2], color.b, alpha);
}

}  // namespace

Font Font::built_in(int scale) {
  if (scale < 1) {
    throw std::invalid_argument("text scale must be at least 1, got " + std::to_string(scale));
  }
  Font font;
  font.ascent_ = kGlyphHeight * scale;
  font.line_height_ = (kGlyphHeight + 2) * scale;
  for (int code = kFirstGlyph; code <= kLastGlyph; ++code) {
    const GlyphRows& rows = render::glyph(static_cast<char>(code));
    Glyph g{kGlyphWidth * scale,  kGlyphHeight * scale,      0,
            kGlyphHeight * scale, (kGlyphWidth + 1) * scale, {}};
    g.coverage.assign(static_cast<std::size_t>(g.width * g.height), 0);
    for (int y = 0; y < g.height; ++y) {
      for (int x = 0; x < g.width; ++x) {
        const bool on = (rows[y / scale] >> (kGlyphWidth - 1 - x / scale) & 1U) != 0;
        g.coverage[static_cast<std::size_t>(y * g.width + x)] = on ? 255 : 0;
      }
    }
    font.glyphs_.push_back(std::move(g));
  }
  return font;
}

Font Font::true_type(const std::filesystem::path& file, int pixel_size) {
  if (pixel_size < 4) {
    throw std::invalid_argument("font size must be at least 4 pixels, got " +
                                std::to_string(pixel_size));
  }
  const FreeTypeFace loaded(file, pixel_size);
  const FT_Face face = loaded.face();
  Font font;
  font.anti_aliased_ = true;
  font.ascent_ = static_cast<int>(face->size->metrics.ascender >> 6);
  font.line_height_ = static_cast<int>(face->size->metrics.height >> 6);
  for (int code = kFirstGlyph; code <= kLastGlyph; ++code) {
    if (FT_Load_Char(face, static_cast<FT_ULong>(code), FT_LOAD_RENDER) != 0) {
      throw std::runtime_error("the font '" + file.string() + "' has no glyph for '" +
                               std::string(1, static_cast<char>(code)) + "'");
    }
    const FT_GlyphSlot slot = face->glyph;
    const FT_Bitmap& bitmap = slot->bitmap;
    Glyph g{static_cast<int>(bitmap.width),
            static_cast<int>(bitmap.rows),
            slot->bitmap_left,
            slot->bitmap_top,
            static_cast<int>(slot->advance.x >> 6),
            {}};
    g.coverage.resize(static_cast<std::size_t>(g.width * g.height));
    for (int y = 0; y < g.height; ++y) {
      const unsigned char* row = bitmap.buffer + static_cast<std::ptrdiff_t>(y) * bitmap.pitch;
      std::copy(row, row + g.width, g.coverage.begin() + static_cast<std::ptrdiff_t>(y * g.width));
    }
    font.glyphs_.push_back(std::move(g));
  }
  return font;
}

Font Font::caption(int pixel_size) {
  try {
    return true_type(kCaptionFontFile, pixel_size);
  } catch (const std::runtime_error&) {
    // The 5x7 font's cap height is 7 pixels a scale; DejaVu's is about 0.73 em.
    return built_in(std::max(1, (pixel_size * 73 / 100 + 3) / 7));
  }
}

const Font::Glyph& Font::glyph(char character) const {
  const bool printable = character >= kFirstGlyph && character <= kLastGlyph;
  return glyphs_[static_cast<std::size_t>((printable ? character : '?') - kFirstGlyph)];
}

int Font::width(std::string_view text) const {
  int widest = 0;
  int line = 0;
  for (const char character : text) {
    if (character == '\n') {
      line = 0;
      continue;
    }
    line += glyph(character).advance;
    widest = std::max(widest, line);
  }
  return widest;
}

int Font::height(std::string_view text) const {
  const int lines = 1 + static_cast<int>(std::ranges::count(text, '\n'));
  // The last line needs only its ascent and what hangs below the baseline.
  const int descent = std::max(0, line_height_ - ascent_) / 2 + line_height_ / 8;
  return (lines - 1) * line_height_ + ascent_ + descent;
}

void Font::draw(Image& image, int x, int y, std::string_view text, const TextStyle& style) const {
  const int padding = style.backdrop ? std::max(style.padding, 0) : 0;
  if (style.backdrop) {
    const int w = width(text) + 2 * padding;
    const int h = height(text) + 2 * padding;
    for (int row = std::max(y, 0); row < std::min(y + h, image.height()); ++row) {
      for (int column = std::max(x, 0); column < std::min(x + w, image.width()); ++column) {
        blend_pixel(image, column, row, *style.backdrop, style.backdrop->a);
      }
    }
  }
  int pen_x = x + padding;
  int baseline = y + padding + ascent_;
  for (const char character : text) {
    if (character == '\n') {
      pen_x = x + padding;
      baseline += line_height_;
      continue;
    }
    const Glyph& g = glyph(character);
    for (int row = 0; row < g.height; ++row) {
      for (int column = 0; column < g.width; ++column) {
        const unsigned coverage = g.coverage[static_cast<std::size_t>(row * g.width + column)];
        blend_pixel(image, pen_x + g.left + column, baseline - g.top + row, style.color,
                    coverage * style.color.a / 255U);
      }
    }
    pen_x += g.advance;
  }
}

}  // namespace graspless::render
