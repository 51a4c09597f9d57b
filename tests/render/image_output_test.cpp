#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <string>

#include "graspless/render/image.hpp"
#include "graspless/render/png_io.hpp"
#include "test_directory.hpp"

namespace graspless::render {
namespace {

using testing::TestDirectory;

// Every pixel different, with varying alpha, so any swap of rows, channels or bytes shows.
Image gradient_image(int width, int height) {
  Image image(width, height);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      image.set_pixel(x, y,
                      {static_cast<std::uint8_t>(x * 7), static_cast<std::uint8_t>(y * 11),
                       static_cast<std::uint8_t>(x + y), static_cast<std::uint8_t>(255 - x)});
    }
  }
  return image;
}

TEST(Image, StoresRowsFromTheTop) {
  Image image(3, 2, {1, 2, 3, 4});
  EXPECT_EQ(image.pixel(2, 1), (Rgba8{1, 2, 3, 4}));
  image.set_pixel(0, 0, {9, 9, 9, 9});
  EXPECT_EQ(image.bytes()[0], 9);
  image.flip_vertically();
  EXPECT_EQ(image.pixel(0, 1), (Rgba8{9, 9, 9, 9}));
  EXPECT_EQ(image.pixel(0, 0), (Rgba8{1, 2, 3, 4}));
  EXPECT_THROW(image.pixel(3, 0), std::out_of_range);
  EXPECT_THROW(image.set_pixel(0, -1, {}), std::out_of_range);
  EXPECT_THROW(Image(-1, 2), std::invalid_argument);
}

TEST(Png, RoundTripPreservesEveryPixel) {
  TestDirectory directory;
  const Image original = gradient_image(37, 21);
  write_png(original, directory / "gradient.png");
  const Image loaded = read_png(directory / "gradient.png");
  EXPECT_EQ(loaded, original);
  // Nothing but the finished file is left behind.
  EXPECT_EQ(directory.entries(), std::vector<std::string>{"gradient.png"});
}

TEST(Png, OverwritesAnExistingFile) {
  TestDirectory directory;
  write_png(gradient_image(4, 4), directory / "out.png");
  const Image second(8, 2, {10, 20, 30, 255});
  write_png(second, directory / "out.png");
  EXPECT_EQ(read_png(directory / "out.png"), second);
}

TEST(Png, FailsClearlyAndLeavesNoFile) {
  TestDirectory directory;
  try {
    write_png(gradient_image(4, 4), directory / "missing-dir" / "out.png");
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("missing-dir"), std::string::npos) << error.what();
  }
  EXPECT_THROW(write_png(Image(), directory / "empty.png"), std::runtime_error);
  EXPECT_TRUE(directory.entries().empty());
}

TEST(Png, ReadingGarbageNamesTheFile) {
  TestDirectory directory;
  std::ofstream(directory / "bad.png") << "not a png";
  try {
    read_png(directory / "bad.png");
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("bad.png"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace graspless::render
