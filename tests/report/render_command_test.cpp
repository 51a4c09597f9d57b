#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "command_runner.hpp"
#include "graspless/model/plan.hpp"
#include "graspless/render/png_io.hpp"
#include "graspless/render/video_encoder.hpp"
#include "report_fixtures.hpp"
#include "test_directory.hpp"

namespace graspless::report {
namespace {

using render::testing::TestDirectory;

using graspless::testing::CommandResult;

CommandResult run(const std::string& arguments, const std::string& environment = "") {
  return graspless::testing::run_graspless(arguments, environment);
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

int count_png(const std::filesystem::path& directory) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(directory)) {
    count += entry.path().extension() == ".png" ? 1 : 0;
  }
  return count;
}

class RenderCommand : public ::testing::Test {
 protected:
  void SetUp() override { save_plan(testing::push_regrasp_push_plan(), plan_path()); }
  std::string plan_path() const { return (directory_ / "plan.json").string(); }
  std::filesystem::path out() const { return directory_ / "out"; }

  TestDirectory directory_;
};

TEST_F(RenderCommand, WritesSnapshotsAndReport) {
  const CommandResult result =
      run("render " + plan_path() + " --out " + out().string() + " --size 320x180");
  EXPECT_EQ(result.exit_code, 0) << result.output;
  EXPECT_EQ(count_png(out()), 6);
  EXPECT_TRUE(std::filesystem::exists(out() / "report.html"));
  EXPECT_TRUE(contains(result.output, "report.html")) << result.output;
  // The footer repeats the command, so the report can be made again.
  std::ifstream report(out() / "report.html");
  const std::string html((std::istreambuf_iterator<char>(report)),
                         std::istreambuf_iterator<char>());
  EXPECT_TRUE(contains(
      html, "render " + plan_path() + " --out " + out().string() + " --size 320x180</code>"));
}

TEST_F(RenderCommand, WritesTheVideoWhereAsked) {
  const auto video = directory_ / "movie.mp4";
  const CommandResult result = run("render " + plan_path() + " --out " + out().string() +
                                   " --size 160x90 --video-speed 4 --video " + video.string());
  EXPECT_EQ(result.exit_code, 0) << result.output;
  EXPECT_EQ(render::probe_video(video).width, 160);
}

TEST_F(RenderCommand, MissingFfmpegExitsThreeAfterWritingTheRest) {
  const auto video = out() / "movie.mp4";
  const CommandResult result = run("render " + plan_path() + " --out " + out().string() +
                                       " --size 160x90 --video " + video.string(),
                                   "PATH=/nonexistent");
  EXPECT_EQ(result.exit_code, 3) << result.output;
  EXPECT_TRUE(contains(result.output, "ffmpeg")) << result.output;
  EXPECT_TRUE(contains(result.output, "not found")) << result.output;
  EXPECT_FALSE(std::filesystem::exists(video));
  EXPECT_EQ(count_png(out()), 6);
  EXPECT_TRUE(std::filesystem::exists(out() / "report.html"));
}

TEST_F(RenderCommand, BadSizesAndFilesAreUsageErrors) {
  const CommandResult odd = run("render " + plan_path() + " --out " + out().string() +
                                " --size 321x180 --video " + (out() / "v.mp4").string());
  EXPECT_EQ(odd.exit_code, 2) << odd.output;
  EXPECT_TRUE(contains(odd.output, "--size")) << odd.output;
  EXPECT_TRUE(contains(odd.output, "even")) << odd.output;

  const CommandResult garbled =
      run("render " + plan_path() + " --out " + out().string() + " --size big");
  EXPECT_EQ(garbled.exit_code, 2) << garbled.output;

  const CommandResult missing =
      run("render " + (directory_ / "none.json").string() + " --out " + out().string());
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
  EXPECT_FALSE(std::filesystem::exists(out() / "report.html"));
}

TEST_F(RenderCommand, PreviewsASceneWithItsCandidateFingerLocations) {
  const std::string scene = std::string(GRASPLESS_SOURCE_DIR) + "/assets/scenes/plan_b.json";
  const CommandResult result =
      run("render " + scene + " --out " + out().string() + " --size 320x180");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_TRUE(contains(result.output, "candidate finger locations")) << result.output;
  const render::Image perspective = render::read_png(out() / "preview_perspective.png");
  const render::Image top = render::read_png(out() / "preview_top.png");
  EXPECT_EQ(perspective.width(), 320);
  EXPECT_EQ(top.height(), 180);
  EXPECT_NE(perspective, top);
  EXPECT_EQ(count_png(out()), 2);
  // A scene has nothing to replay: options that need a plan are refused, naming the option.
  const CommandResult video = run("render " + scene + " --out " + out().string() + " --video " +
                                  (directory_ / "v.mp4").string());
  EXPECT_EQ(video.exit_code, 2) << video.output;
  EXPECT_TRUE(contains(video.output, "--video")) << video.output;
  EXPECT_TRUE(contains(video.output, "is a scene")) << video.output;
}

}  // namespace
}  // namespace graspless::report
