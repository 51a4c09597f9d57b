#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "graspless/model/scene.hpp"

// A picture of a scene before any planning: is the problem the one meant?
namespace graspless::report {

struct PreviewOptions {
  int width = 1280;
  int height = 720;
  int samples = 4;              // MSAA samples per pixel
  std::string title = "scene";  // starts the caption, e.g. the file name
};

struct PreviewResult {
  std::vector<std::filesystem::path> images;  // preview_perspective.png, preview_top.png
  int candidates = 0;                         // candidate finger locations drawn
  int usable_faces = 0;                       // faces that can carry a finger
};

// Writes into `directory` (created if needed) a perspective and a top view of the field, the
// obstacles, the object at the start pose, a ghost of it at the goal and, as small markers on the
// object at the start, the candidate finger locations the planner begins with
// (planner.initial_candidates per usable face; the search adds more where it needs them). Each
// file is written atomically. Throws std::runtime_error when no off-screen OpenGL context can be
// made or a file cannot be written, std::invalid_argument for a size below 2x2.
PreviewResult write_scene_preview(const Scene& scene, const std::filesystem::path& directory,
                                  const PreviewOptions& options = {});

}  // namespace graspless::report
