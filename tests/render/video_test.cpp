#include <gtest/gtest.h>

#include <string>

#include "graspless/render/image.hpp"
#include "graspless/render/video_encoder.hpp"
#include "test_directory.hpp"

namespace graspless::render {
namespace {

using testing::TestDirectory;

Image frame(int width, int height, int index) {
  Image image(width, height, {30, 30, 30, 255});
  // A moving bar so the encoder has real content.
  for (int y = 0; y < height; ++y) {
    image.set_pixel((index * 2) % width, y, {250, 200, 10, 255});
  }
  return image;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(Video, ThirtyFramesDecodeWithTheRightCountAndSize) {
  TestDirectory directory;
  const auto path = directory / "movie.mp4";
  VideoEncoder encoder(path, 64, 48);
  for (int i = 0; i < 30; ++i) {
    encoder.add_frame(frame(64, 48, i));
  }
  EXPECT_FALSE(std::filesystem::exists(path)) << "published before finish()";
  encoder.finish();
  EXPECT_EQ(encoder.frames_added(), 30);
  const VideoInfo info = probe_video(path);
  EXPECT_EQ(info.frame_count, 30);
  EXPECT_EQ(info.width, 64);
  EXPECT_EQ(info.height, 48);
  EXPECT_EQ(directory.entries(), std::vector<std::string>{"movie.mp4"});
}

TEST(Video, OddSizeIsRejectedNamingTheSize) {
  TestDirectory directory;
  try {
    VideoEncoder encoder(directory / "odd.mp4", 65, 48);
    FAIL() << "expected an exception";
  } catch (const std::invalid_argument& error) {
    EXPECT_TRUE(contains(error.what(), "65x48")) << error.what();
  }
  EXPECT_THROW(VideoEncoder(directory / "odd.mp4", 64, 47), std::invalid_argument);
  EXPECT_TRUE(directory.entries().empty());
}

TEST(Video, MissingFfmpegGivesAClearError) {
  TestDirectory directory;
  try {
    VideoEncoder encoder(directory / "none.mp4", 64, 48,
                         VideoOptions{.ffmpeg_executable = "ffmpeg-that-does-not-exist"});
    FAIL() << "expected an exception";
  } catch (const ToolNotFoundError& error) {
    EXPECT_TRUE(contains(error.what(), "not found on PATH")) << error.what();
    EXPECT_TRUE(contains(error.what(), "Debian package ffmpeg")) << error.what();
    EXPECT_TRUE(contains(error.what(), "PNG")) << error.what();
  }
  EXPECT_TRUE(directory.entries().empty());
}

TEST(Video, FrameOfTheWrongSizeIsRejected) {
  TestDirectory directory;
  VideoEncoder encoder(directory / "movie.mp4", 64, 48);
  EXPECT_THROW(encoder.add_frame(frame(32, 48, 0)), std::invalid_argument);
}

// A stand-in "ffmpeg" that exits at once without reading: writing must report an error instead of
// the test process dying of SIGPIPE, and nothing may be published.
TEST(Video, FfmpegExitingEarlyIsAnErrorNotASignal) {
  TestDirectory directory;
  const auto path = directory / "movie.mp4";
  VideoEncoder encoder(path, 640, 480, VideoOptions{.ffmpeg_executable = "false"});
  bool failed = false;
  for (int i = 0; i < 200 && !failed; ++i) {
    try {
      encoder.add_frame(frame(640, 480, i));
    } catch (const std::runtime_error& error) {
      failed = true;
      EXPECT_TRUE(contains(error.what(), "stopped reading")) << error.what();
      EXPECT_TRUE(contains(error.what(), "exit status 1")) << error.what();
    }
  }
  EXPECT_TRUE(failed);
  // The failure sticks: finishing repeats it and publishes nothing.
  EXPECT_THROW(encoder.finish(), std::runtime_error);
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(Video, EncoderThatWritesNothingIsAnError) {
  TestDirectory directory;
  VideoEncoder encoder(directory / "movie.mp4", 64, 48, VideoOptions{.ffmpeg_executable = "true"});
  // `true` may exit before or after the frame arrives; either way finish() must not publish.
  try {
    encoder.add_frame(frame(64, 48, 0));
  } catch (const std::runtime_error&) {
  }
  EXPECT_THROW(encoder.finish(), std::runtime_error);
  EXPECT_FALSE(std::filesystem::exists(directory / "movie.mp4"));
}

TEST(Video, AbandonedEncoderLeavesNoFile) {
  TestDirectory directory;
  {
    VideoEncoder encoder(directory / "movie.mp4", 64, 48);
    encoder.add_frame(frame(64, 48, 0));
  }
  EXPECT_TRUE(directory.entries().empty());
}

TEST(Video, ProbeReportsUnreadableFiles) {
  TestDirectory directory;
  EXPECT_THROW(probe_video(directory / "absent.mp4"), std::runtime_error);
  EXPECT_THROW(probe_video(directory / "absent.mp4", "ffprobe-that-does-not-exist"),
               ToolNotFoundError);
}

}  // namespace
}  // namespace graspless::render
