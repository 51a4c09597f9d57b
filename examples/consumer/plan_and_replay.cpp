// Plans a scene with the fast profile and the physics check, replays the plan in Bullet and
// validates the replay: the library's plan-then-verify in a dozen lines. Exit 0 when the replay
// passed validation.
#include <cstdio>
#include <exception>

#include "graspless/model/scene.hpp"
#include "graspless/physics_check/pipeline.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: plan_and_replay SCENE.json\n");
    return 2;
  }
  try {
    const graspless::Scene scene = graspless::load_scene(argv[1]);
    graspless::physics_check::PipelineOptions options;
    options.planner.seed = 1;
    options.planner.profile = "fast";
    options.physics_check_replays = 3;
    const graspless::physics_check::PipelineResult result =
        graspless::physics_check::plan_replay_validate(scene, options);
    if (!result.validation) {
      std::printf("no plan: %s%s\n", result.plan.reason.c_str(), result.error.c_str());
      return 1;
    }
    std::printf("plan %s: %zu waypoints, replay %s after %d replay(s)\n",
                graspless::plan_digest(result.plan).c_str(), result.plan.path.size(),
                result.passed() ? "passed" : "failed", result.plan.physics_check->replays);
    return result.passed() ? 0 : 1;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "error: %s\n", error.what());
    return 2;
  }
}
