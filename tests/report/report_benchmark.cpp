// Frame time and video wall time of the report's video at 1280x720; not a test (timing varies
// with load). Run: build-*/tests/report/report_benchmark PLAN [TRACE|-|synthetic] [SECONDS]
// Without a trace ("-") it times the planned motion; "synthetic" makes a trace from the plan's
// schedule (what rendering costs does not depend on the physics). The motion is cut to SECONDS
// (default 60).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <string>

#include "frame_painter.hpp"
#include "graspless/model/plan.hpp"
#include "graspless/motion/trace.hpp"
#include "graspless/report/timeline.hpp"
#include "graspless/report/video.hpp"
#include "report_fixtures.hpp"

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// CPU time of the whole process (all threads, llvmpipe's included), which a loaded machine
// disturbs less than wall time.
double process_cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

struct FrameTime {
  double wall_ms = 0.0;
  double cpu_ms = 0.0;
};

// Paints `frames` frames spread over the timeline; returns the time per frame.
FrameTime paint_time(const graspless::report::MotionTimeline& timeline, bool inset, int samples,
                     int frames) {
  using namespace graspless::report;
  FramePainter painter(
      timeline,
      PainterSettings{.width = 1280, .height = 720, .samples = samples, .top_inset = inset});
  painter.paint(0.0, View::kPerspective);  // warm-up
  const auto start = Clock::now();
  const double cpu_start = process_cpu_seconds();
  for (int i = 0; i < frames; ++i) {
    painter.paint(timeline.duration() * i / frames, View::kPerspective);
  }
  return {1000.0 * seconds_since(start) / frames,
          1000.0 * (process_cpu_seconds() - cpu_start) / frames};
}

void print_paint_time(const char* what, const FrameTime& time) {
  std::printf("paint 1280x720, %s: %.1f ms/frame wall, %.1f ms CPU\n", what, time.wall_ms,
              time.cpu_ms);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace graspless;
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s PLAN [TRACE] [SECONDS]\n", argv[0]);
    return 2;
  }
  const Plan plan = load_plan(argv[1]);
  std::optional<motion::Trace> trace;
  const std::string trace_argument = argc > 2 ? argv[2] : "-";
  if (trace_argument == "synthetic") {
    trace = report::testing::synthetic_trace(plan);
  } else if (trace_argument != "-") {
    trace = motion::load_trace(trace_argument);
  }
  const double seconds = argc > 3 ? std::stod(argv[3]) : 60.0;
  if (trace) {
    while (!trace->samples.empty() && trace->samples.back().time > seconds)
      trace->samples.pop_back();
  }
  const report::MotionTimeline timeline(plan, trace ? &*trace : nullptr);
  std::printf("motion: %.1f s (%s)\n", timeline.duration(), trace ? "replay" : "planned");
  print_paint_time("perspective + inset, 4x MSAA", paint_time(timeline, true, 4, 150));
  print_paint_time("perspective only,    4x MSAA", paint_time(timeline, false, 4, 150));
  print_paint_time("perspective + inset, 2x MSAA", paint_time(timeline, true, 2, 150));
  print_paint_time("perspective + inset, no MSAA", paint_time(timeline, true, 1, 150));
  if (!trace && timeline.duration() > seconds + 1.0) {
    std::printf("(video of the whole planned motion, %.1f s)\n", timeline.duration());
  }
  const auto path = std::filesystem::temp_directory_path() / "graspless-report-benchmark.mp4";
  report::VideoSettings settings;
  if (const char* samples = std::getenv("GRASPLESS_VIDEO_SAMPLES"))
    settings.samples = std::atoi(samples);
  const report::VideoOutcome video = report::write_video(timeline, path, settings);
  std::printf("video 1280x720 of %.1f s: %d frames in %.1f s wall (%.1f ms/frame)\n",
              timeline.duration(), video.frames, video.wall_time_s,
              1000.0 * video.wall_time_s / video.frames);
  std::filesystem::remove(path);
  return 0;
}
