// Frame time of a typical report scene: floor with grid and border, the object, two finger
// spheres, planned and simulated paths of 500 points each. Run:
// build-*/tests/render/render_benchmark
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "graspless/render/camera.hpp"
#include "graspless/render/draw_list.hpp"
#include "graspless/render/renderer.hpp"
#include "graspless/render/text_overlay.hpp"

namespace graspless::render {
namespace {

DrawList typical_scene() {
  DrawList scene;
  scene.floor = Floor{.size = {100.0, 100.0}, .grid_spacing = 10.0};
  Box object;
  object.pose =
      Eigen::Translation3d(30.0, 40.0, 5.0) * Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ());
  object.half_extents = {2.5, 2.5, 5.0};
  object.color = Color::from_rgb8(205, 120, 60);
  scene.boxes.push_back(object);
  scene.spheres.push_back({{27.0, 37.5, 5.0}, 1.0, Color::from_rgb8(220, 50, 50)});
  scene.spheres.push_back({{33.0, 42.5, 5.0}, 1.0, Color::from_rgb8(40, 90, 220)});
  Polyline planned{{}, Color::from_rgb8(30, 100, 230), 3.0F};
  Polyline simulated{{}, Color::from_rgb8(230, 120, 20), 3.0F};
  for (int i = 0; i < 500; ++i) {
    const double t = i / 499.0;
    planned.points.emplace_back(10 + 70 * t, 10 + 30 * t + 20 * std::sin(6 * t), 0.05);
    simulated.points.emplace_back(10 + 70 * t, 11 + 30 * t + 20 * std::sin(6 * t + 0.1), 0.05);
  }
  scene.polylines = {planned, simulated};
  return scene;
}

void render_frame(benchmark::State& state, bool perspective) {
  Renderer renderer(
      RenderSettings{.width = 1280, .height = 720, .samples = static_cast<int>(state.range(0))});
  const DrawList scene = typical_scene();
  const std::vector<Eigen::Vector3d> points{{30.0, 40.0, 10.0}};
  const Camera camera =
      perspective ? frame_task(100.0, 100.0, points, 1280.0 / 720.0) : top_view(100.0, 100.0);
  Image image;
  for (auto _ : state) {  // NOLINT(clang-analyzer-deadcode.DeadStores): the benchmark idiom
    renderer.render(scene, camera, image);
    draw_text(image, 12, 12, format_caption(12.3, "move", 5, 20));
    benchmark::DoNotOptimize(image.bytes().data());
  }
}

void BM_Perspective1280x720(benchmark::State& state) { render_frame(state, true); }
void BM_TopView1280x720(benchmark::State& state) { render_frame(state, false); }
// The argument is the number of MSAA samples (4 is the default).
BENCHMARK(BM_Perspective1280x720)->Arg(4)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_TopView1280x720)->Arg(4)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace graspless::render

BENCHMARK_MAIN();
