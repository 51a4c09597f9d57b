#include "graspless/report/bundle.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <fstream>
#include <sstream>
#include <string>

#include "graspless/render/png_io.hpp"
#include "graspless/render/video_encoder.hpp"
#include "graspless/report/timeline.hpp"
#include "graspless/validate/validate.hpp"
#include "report_fixtures.hpp"
#include "test_directory.hpp"

namespace graspless::report {
namespace {

using render::testing::TestDirectory;
using testing::push_regrasp_push_plan;
using testing::synthetic_trace;

constexpr int kWidth = 320;
constexpr int kHeight = 180;

BundleOptions small_bundle() {
  BundleOptions options;
  options.width = kWidth;
  options.height = kHeight;
  return options;
}

std::string read_text(const std::filesystem::path& path) {
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// Every file the report points at (images, video, links) exists inside the bundle's folder.
// Every src="..." and href="..." of the page (but in-page "#anchors"). A plain scan rather than
// a regex: a self-contained page has attribute values of hundreds of kilobytes, which the
// standard library's recursive regex matcher overflows the stack on.
std::vector<std::string> link_targets(const std::string& html) {
  std::vector<std::string> targets;
  for (const std::string attribute : {"src=\"", "href=\""}) {
    for (std::size_t at = html.find(attribute); at != std::string::npos;
         at = html.find(attribute, at + 1)) {
      const std::size_t begin = at + attribute.size();
      const std::size_t end = html.find('"', begin);
      if (end == std::string::npos) break;
      if (end > begin && html[begin] != '#') targets.push_back(html.substr(begin, end - begin));
    }
  }
  return targets;
}

void expect_links_resolve(const std::string& html, const std::filesystem::path& directory) {
  const std::vector<std::string> targets = link_targets(html);
  for (const std::string& target : targets) {
    // A self-contained report holds its pictures.
    if (target.rfind("data:image/png;base64,", 0) == 0) continue;
    EXPECT_FALSE(contains(target, "://")) << target;
    EXPECT_NE(target.front(), '/') << target;
    EXPECT_TRUE(std::filesystem::exists(directory / target)) << target;
  }
  EXPECT_GT(targets.size(), 0U);
}

void expect_no_temporaries(const TestDirectory& directory) {
  for (const std::string& name : directory.entries()) {
    EXPECT_NE(name.front(), '.') << "left behind: " << name;
  }
}

TEST(Bundle, WritesSnapshotsVideoAndReportOfAReplay) {
  TestDirectory directory;
  const Plan plan = push_regrasp_push_plan();
  const motion::Trace trace = synthetic_trace(plan);
  const validate::Validation validation = validate::validate_trace(plan, trace);
  const BundleResult result =
      write_report_bundle(plan, &trace, &validation, directory.path(), small_bundle());
  EXPECT_TRUE(result.warnings.empty()) << result.warnings.front();
  EXPECT_FALSE(result.cancelled);

  // Start, the regrasp and the goal, each in two views: the perspective of the requested size,
  // the top view within that size in the shape of the region it shows (not 16:9 for this push).
  ASSERT_EQ(result.snapshots.size(), 6U);
  for (const auto& path : result.snapshots) {
    const render::Image image = render::read_png(path);
    if (path.filename().string().find("-top.png") != std::string::npos) {
      EXPECT_LE(image.width(), kWidth) << path;
      EXPECT_LE(image.height(), kHeight) << path;
      EXPECT_TRUE(image.width() == kWidth || image.height() == kHeight) << path;
      EXPECT_NE(image.width() * kHeight, kWidth * image.height()) << path;
    } else {
      EXPECT_EQ(image.width(), kWidth) << path;
      EXPECT_EQ(image.height(), kHeight) << path;
    }
  }
  EXPECT_NE(render::read_png(result.snapshots[0]), render::read_png(result.snapshots[1]))
      << "perspective and top view are the same image";
  EXPECT_NE(render::read_png(result.snapshots[1]), render::read_png(result.snapshots[5]))
      << "start and goal look the same";

  ASSERT_TRUE(result.video.has_value());
  const render::VideoInfo video = render::probe_video(*result.video);
  EXPECT_EQ(video.width, kWidth);
  EXPECT_EQ(video.height, kHeight);
  const double motion_s = trace.samples.back().time;
  EXPECT_EQ(video.frame_count, video_frame_count(motion_s / default_playback_speed(motion_s),
                                                 BundleOptions{}.frames_per_second));
  EXPECT_EQ(video.frame_count, result.video_frames);

  ASSERT_TRUE(result.report.has_value());
  const std::string html = read_text(*result.report);
  for (const char* id : {"summary", "validation", "view3d", "snapshots", "video", "plots", "plan",
                         "scene", "planner-statistics", "replay"}) {
    EXPECT_TRUE(contains(html, std::string("<section id=\"") + id + "\">")) << id;
  }
  EXPECT_TRUE(contains(html, "<video controls"));
  // Self-contained by default: the snapshots are in the page, and so is the 3D view's script.
  EXPECT_TRUE(contains(html, "<img src=\"data:image/png;base64,"));
  EXPECT_FALSE(contains(html, "<img src=\"snapshot-"));
  EXPECT_TRUE(contains(html, "id=\"view3d-canvas\""));
  EXPECT_TRUE(contains(html, "OrbitControls"));
  expect_links_resolve(html, directory.path());
  EXPECT_EQ(result.written().size(), 6U + 2U);
  expect_no_temporaries(directory);
}

TEST(Bundle, WithoutFfmpegTheVideoFailsClearlyAndTheRestIsWritten) {
  TestDirectory directory;
  const Plan plan = push_regrasp_push_plan();
  BundleOptions options = small_bundle();
  options.ffmpeg_executable = "ffmpeg-that-does-not-exist";
  const BundleResult result =
      write_report_bundle(plan, nullptr, nullptr, directory.path(), options);
  EXPECT_FALSE(result.video.has_value());
  ASSERT_EQ(result.warnings.size(), 1U);
  EXPECT_TRUE(contains(result.warnings[0], "ffmpeg-that-does-not-exist")) << result.warnings[0];
  EXPECT_TRUE(contains(result.warnings[0], "not found")) << result.warnings[0];
  EXPECT_TRUE(contains(result.warnings[0], "snapshots and the report were still written"))
      << result.warnings[0];

  EXPECT_EQ(result.snapshots.size(), 6U);
  for (const auto& path : result.snapshots) EXPECT_TRUE(std::filesystem::exists(path)) << path;
  ASSERT_TRUE(result.report.has_value());
  const std::string html = read_text(*result.report);
  EXPECT_TRUE(contains(html, "No video: "));
  EXPECT_TRUE(contains(html, "class=\"warnings\""));
  expect_links_resolve(html, directory.path());
  for (const std::string& name : directory.entries()) {
    EXPECT_FALSE(contains(name, ".mp4")) << name;
  }
}

TEST(Bundle, PlannedMotionVideoLastsThePlannedDurationOverThePlaybackSpeed) {
  TestDirectory directory;
  const Plan plan = push_regrasp_push_plan();
  BundleOptions options = small_bundle();
  options.width = 160;
  options.height = 90;
  options.snapshots = false;
  options.video_path = "planned.mp4";
  options.playback_speed = 2.0;
  const BundleResult result =
      write_report_bundle(plan, nullptr, nullptr, directory.path(), options);
  ASSERT_TRUE(result.video.has_value());
  EXPECT_EQ(result.video->filename(), "planned.mp4");
  const render::VideoInfo video = render::probe_video(*result.video);
  EXPECT_EQ(video.frame_count, video_frame_count(MotionTimeline(plan, nullptr).duration() / 2.0,
                                                 BundleOptions{}.frames_per_second));
  EXPECT_EQ(video.width, 160);
  EXPECT_TRUE(result.snapshots.empty());
  expect_no_temporaries(directory);
}

TEST(Bundle, WithoutSelfContainmentOrThreeJsTheReportLinksItsPicturesAndSaysWhy) {
  TestDirectory directory;
  const Plan plan = push_regrasp_push_plan();
  BundleOptions options = small_bundle();
  options.video = false;
  options.self_contained = false;
  options.three_js_directory = directory.path() / "no-three-here";
  const BundleResult result =
      write_report_bundle(plan, nullptr, nullptr, directory.path(), options);
  ASSERT_TRUE(result.report.has_value());
  const std::string html = read_text(*result.report);
  EXPECT_TRUE(contains(html, "<img src=\"snapshot-"));
  EXPECT_FALSE(contains(html, "<script"));
  EXPECT_TRUE(contains(html, "install the Debian package libjs-three"));
  ASSERT_EQ(result.warnings.size(), 1U);
  EXPECT_TRUE(contains(result.warnings[0], "libjs-three")) << result.warnings[0];
  expect_links_resolve(html, directory.path());
}

TEST(Bundle, WithoutAChosenSpeedTheVideoLastsAtMostThirtySeconds) {
  EXPECT_DOUBLE_EQ(default_playback_speed(12.0), 1.0);
  EXPECT_DOUBLE_EQ(default_playback_speed(kDefaultVideoSeconds), 1.0);
  EXPECT_DOUBLE_EQ(default_playback_speed(300.0), 300.0 / kDefaultVideoSeconds);
  TestDirectory directory;
  const Plan plan = push_regrasp_push_plan();
  BundleOptions options = small_bundle();
  options.width = 160;
  options.height = 90;
  options.snapshots = false;
  const double duration = MotionTimeline(plan, nullptr).duration();
  const BundleResult result =
      write_report_bundle(plan, nullptr, nullptr, directory.path(), options);
  ASSERT_TRUE(result.video.has_value());
  const int frames = render::probe_video(*result.video).frame_count;
  const int fps = BundleOptions{}.frames_per_second;
  EXPECT_GE(fps, 25);
  EXPECT_EQ(frames, video_frame_count(duration / default_playback_speed(duration), fps));
  EXPECT_LE(frames, video_frame_count(kDefaultVideoSeconds, fps));
  EXPECT_TRUE(contains(read_text(*result.report), "real time"));
}

TEST(Bundle, OddVideoSizeIsAWarningNamingTheSize) {
  TestDirectory directory;
  const Plan plan = push_regrasp_push_plan();
  BundleOptions options = small_bundle();
  options.width = 161;
  options.height = 90;
  const BundleResult result =
      write_report_bundle(plan, nullptr, nullptr, directory.path(), options);
  EXPECT_FALSE(result.video.has_value());
  ASSERT_EQ(result.warnings.size(), 1U);
  EXPECT_TRUE(contains(result.warnings[0], "161x90")) << result.warnings[0];
  EXPECT_EQ(render::read_png(result.snapshots.front()).width(), 161);
  EXPECT_TRUE(result.report.has_value());
}

TEST(Bundle, CancelledBeforeTheStartWritesNothing) {
  TestDirectory directory;
  const Plan plan = push_regrasp_push_plan();
  const std::atomic<bool> cancel{true};
  BundleOptions options = small_bundle();
  options.cancel = &cancel;
  const BundleResult result =
      write_report_bundle(plan, nullptr, nullptr, directory.path(), options);
  EXPECT_TRUE(result.cancelled);
  EXPECT_TRUE(result.written().empty());
  EXPECT_TRUE(directory.entries().empty());
}

TEST(Bundle, EmptyPlanIsBadInput) {
  TestDirectory directory;
  Plan plan = push_regrasp_push_plan();
  plan.path.clear();
  EXPECT_THROW(write_report_bundle(plan, nullptr, nullptr, directory.path(), small_bundle()),
               InputError);
}

}  // namespace
}  // namespace graspless::report
