#pragma once

#include <array>
#include <cstdint>

namespace graspless::render {

inline constexpr int kGlyphWidth = 5;
inline constexpr int kGlyphHeight = 7;
inline constexpr char kFirstGlyph = ' ';
inline constexpr char kLastGlyph = '~';

// Rows top to bottom; bit 4 is the leftmost column.
using GlyphRows = std::array<std::uint8_t, kGlyphHeight>;

// The glyph of a printable ASCII character, '?' for anything else.
const GlyphRows& glyph(char character);

}  // namespace graspless::render
