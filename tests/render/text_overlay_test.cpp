#include "graspless/render/text_overlay.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "graspless/render/image.hpp"

namespace graspless::render {
namespace {

constexpr Rgba8 kBlack{0, 0, 0, 255};
constexpr Rgba8 kWhite{255, 255, 255, 255};

TextStyle plain_white(int scale) {
  return TextStyle{.color = kWhite, .scale = scale, .backdrop = std::nullopt, .padding = 0};
}

int lit_pixels(const Image& image) {
  int count = 0;
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      count += image.pixel(x, y) == kWhite ? 1 : 0;
    }
  }
  return count;
}

TEST(TextOverlay, CaptionFormat) {
  EXPECT_EQ(format_caption(12.3, "move", 5, 20), "t = 12.30 s  move 5/20");
  EXPECT_EQ(format_caption(0.0, "regrasp", 1, 3), "t = 0.00 s  regrasp 1/3");
}

TEST(TextOverlay, MeasuresScaledText) {
  // 5 pixels per glyph plus 1 between glyphs, 7 rows; scale multiplies.
  EXPECT_EQ(text_width("A", 1), 5);
  EXPECT_EQ(text_width("AB", 2), 22);
  EXPECT_EQ(text_height("A", 2), 14);
  EXPECT_EQ(text_height("A\nB", 1), 16);
  EXPECT_EQ(text_width("AB\nCDE", 1), 17);
  EXPECT_THROW(text_width("A", 0), std::invalid_argument);
}

TEST(TextOverlay, DrawsTheGlyphPattern) {
  Image image(7, 9, kBlack);
  draw_text(image, 1, 1, "I", plain_white(1));
  // "I": a bar of three on top and bottom, the stem in the middle column.
  EXPECT_EQ(image.pixel(1, 1), kBlack);
  EXPECT_EQ(image.pixel(2, 1), kWhite);
  EXPECT_EQ(image.pixel(4, 1), kWhite);
  EXPECT_EQ(image.pixel(5, 1), kBlack);
  EXPECT_EQ(image.pixel(3, 4), kWhite);
  EXPECT_EQ(image.pixel(2, 4), kBlack);
  EXPECT_EQ(lit_pixels(image), 3 + 5 + 3);
}

TEST(TextOverlay, ScaleTwoQuadruplesThePixels) {
  Image small(80, 20, kBlack);
  Image large(160, 40, kBlack);
  draw_text(small, 0, 0, "t = 1.00 s", plain_white(1));
  draw_text(large, 0, 0, "t = 1.00 s", plain_white(2));
  EXPECT_GT(lit_pixels(small), 20);
  EXPECT_EQ(lit_pixels(large), 4 * lit_pixels(small));
}

TEST(TextOverlay, DistinctCharactersLookDifferent) {
  const std::string characters = "0123456789abcdefghijklmnopqrstuvwxyz/=.";
  std::vector<Image> drawn;
  for (const char character : characters) {
    Image image(5, 7, kBlack);
    draw_text(image, 0, 0, std::string(1, character), plain_white(1));
    for (const Image& earlier : drawn) {
      EXPECT_NE(image, earlier) << "glyph '" << character << "' repeats an earlier one";
    }
    drawn.push_back(image);
  }
}

TEST(TextOverlay, BackdropDarkensAndClipsAtTheEdges) {
  Image image(40, 20, {200, 200, 200, 255});
  TextStyle style;
  style.color = kWhite;
  draw_text(image, 30, 10, "move 12/20", style);      // runs past the right and bottom edges
  EXPECT_LT(image.pixel(31, 11).r, 150);              // under the backdrop
  EXPECT_EQ(image.pixel(5, 5).r, 200);                // untouched
  EXPECT_EQ(image.pixel(31, 11).a, 255);              // the image stays opaque
  draw_text(image, -100, -100, "off screen", style);  // entirely outside: nothing to do
}

TEST(TextOverlay, NonAsciiDrawsAsQuestionMark) {
  Image unknown(5, 7, kBlack);
  Image question(5, 7, kBlack);
  draw_text(unknown, 0, 0, "\x01", plain_white(1));
  draw_text(question, 0, 0, "?", plain_white(1));
  EXPECT_EQ(unknown, question);
}

// The lowest row with a lit pixel of the text drawn alone at the top-left.
int lowest_lit_row(const Font& font, const std::string& text) {
  Image image(64, 64);
  TextStyle style;
  style.backdrop = std::nullopt;
  style.padding = 0;
  font.draw(image, 0, 0, text, style);
  int lowest = -1;
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      if (image.row(y)[static_cast<std::size_t>(x) * 4] > 0) lowest = y;
    }
  }
  return lowest;
}

TEST(Font, DejaVuHasDescendersAndSmoothEdges) {
  const Font font = Font::true_type(kCaptionFontFile, 18);
  EXPECT_TRUE(font.anti_aliased());
  // "p" reaches below the baseline that "o" sits on: the built-in font has no descenders.
  EXPECT_GT(lowest_lit_row(font, "p"), lowest_lit_row(font, "o") + 2);
  EXPECT_GT(font.width("mmm"), font.width("iii"));  // proportional
  EXPECT_GT(font.height("a\nb"), font.height("a"));
  Image image(40, 30);
  TextStyle style;
  style.backdrop = std::nullopt;
  font.draw(image, 0, 0, "O", style);
  bool partial = false;
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      const int value = image.row(y)[static_cast<std::size_t>(x) * 4];
      partial = partial || (value > 0 && value < 255);
    }
  }
  EXPECT_TRUE(partial) << "no anti-aliased edge pixels";
}

TEST(Font, AMissingFontFileIsNamedAndTheCaptionFallsBackToTheBuiltInFont) {
  try {
    Font::true_type("/nonexistent/font.ttf", 18);
    FAIL() << "no error for a missing font";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("/nonexistent/font.ttf"), std::string::npos);
  }
  EXPECT_THROW(Font::true_type(kCaptionFontFile, 2), std::invalid_argument);
  const Font built_in = Font::built_in(2);
  EXPECT_FALSE(built_in.anti_aliased());
  EXPECT_EQ(built_in.width("AB"), 24);
  EXPECT_EQ(lowest_lit_row(built_in, "p"), lowest_lit_row(built_in, "o"));
}

}  // namespace
}  // namespace graspless::render
