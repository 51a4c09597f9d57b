#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <regex>
#include <string>
#include <utility>

#include "cli_support.hpp"
#include "graspless/model/plan.hpp"
#include "graspless/model/scene.hpp"
#include "graspless/motion/trace.hpp"
#include "graspless/report/bundle.hpp"
#include "graspless/report/preview.hpp"
#include "graspless/report/timeline.hpp"
#include "graspless/validate/validate.hpp"

namespace graspless::cli {
namespace {

struct RenderArguments {
  std::string plan;
  std::optional<std::string> trace;
  std::optional<std::string> validation;
  std::string out;
  std::optional<std::string> video;
  std::string size = "1280x720";
  VideoArguments video_options;
  std::string command_line;
};

struct ImageSize {
  int width = 0;
  int height = 0;
};

// "WxH" with both sides in [2, 8192]; even when a video is made (yuv420p halves the chroma).
ImageSize parse_size(const std::string& text, bool for_video) {
  static const std::regex kPattern(R"(^\s*(\d{1,5})\s*[xX]\s*(\d{1,5})\s*$)");
  std::smatch match;
  if (!std::regex_match(text, match, kPattern)) {
    throw InputError("option --size: '" + text + "' is not WIDTHxHEIGHT, e.g. 1280x720");
  }
  const ImageSize size{std::stoi(match[1].str()), std::stoi(match[2].str())};
  const auto in_range = [](int side) { return side >= 2 && side <= 8192; };
  if (!in_range(size.width) || !in_range(size.height)) {
    throw InputError("option --size: " + text + " is out of range; each side must be in [2, 8192]");
  }
  if (for_video && (size.width % 2 != 0 || size.height % 2 != 0)) {
    throw InputError("option --size: " + text +
                     " has an odd side; an H.264 video (yuv420p) needs even sizes, e.g. 1280x720");
  }
  return size;
}

// Progress of the bundle on the terminal's progress line.
std::function<void(const report::BundleProgress&)> progress_reporter(ProgressLine& line) {
  return [&line](const report::BundleProgress& progress) {
    char text[128];
    std::snprintf(text, sizeof text, "rendering %s: %d/%d", progress.stage.c_str(), progress.done,
                  progress.total);
    line.update(text);
  };
}

// Plan files say what they are ("format": "graspless-plan"); scene files have no such key.
bool is_scene_file(const std::string& path) {
  const nlohmann::json json = read_json_file(path);
  return json.is_object() && !json.contains("format");
}

int run_scene_preview(const RenderArguments& args) {
  for (const auto& [given, option] :
       {std::pair{args.trace.has_value(), "--trace"},
        std::pair{args.validation.has_value(), "--validation"},
        std::pair{args.video.has_value(), "--video"},
        std::pair{args.video_options.speed.has_value(), "--video-speed"},
        std::pair{args.video_options.antialias, "--video-antialias"}}) {
    if (given) {
      throw InputError("option " + std::string(option) + ": " + args.plan +
                       " is a scene, whose preview has no replay, validation or video; give a "
                       "plan file to render those");
    }
  }
  const ImageSize size = parse_size(args.size, false);
  const Scene scene = load_scene(args.plan);
  const DirectoryLock lock = prepare_output_directory(
      args.out, "--out", {args.plan}, {"preview_perspective.png", "preview_top.png"});
  report::PreviewOptions options;
  options.width = size.width;
  options.height = size.height;
  options.title = std::filesystem::path(args.plan).filename().string();
  const report::PreviewResult result = report::write_scene_preview(scene, args.out, options);
  for (const auto& file : result.images) std::printf("wrote %s\n", file.c_str());
  std::printf("scene preview: %d candidate finger locations on %d usable faces\n",
              result.candidates, result.usable_faces);
  return kSuccess;
}

int run_render(const RenderArguments& args) {
  if (is_scene_file(args.plan)) return run_scene_preview(args);
  const ImageSize size = parse_size(args.size, args.video.has_value());
  const Plan plan = load_plan(args.plan);
  std::optional<motion::Trace> trace;
  if (args.trace) trace = motion::load_trace(*args.trace);
  if (trace) {
    try {
      validate::require_trace_of_plan(plan, *trace);
    } catch (const InputError& error) {
      throw InputError(*args.trace + ": " + error.what());
    }
  }
  std::optional<validate::Validation> validation;
  if (args.validation) validation = validate::load_validation(*args.validation);
  if (args.video) {
    // Before any frame: a video of hours would only be noticed when it was too late.
    const double motion_s = report::MotionTimeline(plan, trace ? &*trace : nullptr).duration();
    if (const std::string problem = report::video_length_problem(
            motion_s, args.video_options.speed.value_or(report::default_playback_speed(motion_s)));
        !problem.empty()) {
      throw InputError("option --video-speed: " + problem);
    }
  }
  std::vector<std::filesystem::path> inputs{args.plan};
  if (args.trace) inputs.emplace_back(*args.trace);
  if (args.validation) inputs.emplace_back(*args.validation);
  const DirectoryLock lock = prepare_output_directory(args.out, "--out", inputs, {"report.html"});
  if (args.video) prepare_output_path(*args.video, "--video", inputs);

  report::BundleOptions options;
  options.width = size.width;
  options.height = size.height;
  options.video = args.video.has_value();
  apply_video_arguments(args.video_options, options);
  if (args.video) options.video_path = std::filesystem::absolute(*args.video);
  options.command_line = args.command_line;
  options.title = "graspless report: " + std::filesystem::path(args.plan).filename().string();
  options.inputs.emplace_back("plan file", args.plan);
  if (args.trace) options.inputs.emplace_back("trace file", *args.trace);
  if (args.validation) options.inputs.emplace_back("validation file", *args.validation);

  const InterruptGuard guard;
  ProgressLine progress;
  options.on_progress = progress_reporter(progress);
  options.cancel = &guard.flag();
  const report::BundleResult result = report::write_report_bundle(
      plan, trace ? &*trace : nullptr, validation ? &*validation : nullptr, args.out, options);
  progress.clear();

  for (const auto& file : result.written()) std::printf("wrote %s\n", file.c_str());
  if (result.cancelled) {
    print_error("interrupted; the files listed above are complete, nothing partial was left");
    return guard.exit_code();
  }
  for (const std::string& warning : result.warnings) print_error("warning: " + warning);
  // A requested video that could not be made is a failure of this command, although everything
  // else was written.
  return args.video && !result.video ? kInternalError : kSuccess;
}

}  // namespace

void add_render_command(CLI::App& app, Action& action, const std::string& command_line) {
  auto* command = app.add_subcommand(
      "render",
      "Render a plan (and its replay, when a trace is given) off-screen: PNG snapshots at the "
      "start, at each regrasp and at the goal in a perspective and a top view, an HTML report "
      "(report.html) in the output folder and, with --video, an H.264 MP4 of the replay (of the "
      "planned motion without a trace). Given a scene file instead of a plan, it previews the "
      "scene before planning: preview_perspective.png and preview_top.png show the field, the "
      "obstacles, the object at the start, the goal and the candidate finger locations. Exit 0 "
      "when everything asked for was written, 3 when the video could not be made (the snapshots "
      "and the report are still written).");
  auto args = std::make_shared<RenderArguments>();
  args->command_line = command_line;
  command->add_option("plan", args->plan, "Plan file (JSON), or a scene file for a preview")
      ->required();
  command->add_option("--trace", args->trace, "Replay trace (JSON) to show instead of the plan");
  command->add_option("--validation", args->validation,
                      "Validation (validation.json) to include in the report");
  command->add_option("--out", args->out, "Output folder for the snapshots and report.html")
      ->required();
  CLI::Option* video =
      command->add_option("--video", args->video, "Also write an MP4 video to this file");
  command->add_option("--size", args->size, "Image and video size WIDTHxHEIGHT")
      ->capture_default_str();
  for (CLI::Option* option : add_video_options(*command, args->video_options)) {
    option->needs(video);
  }
  command->callback([args, &action] { action = [args] { return run_render(*args); }; });
}

}  // namespace graspless::cli
