// Plans a scene with the fast profile, replays the plan in Bullet and validates the replay:
// the library's plan-then-verify in a dozen lines. Exit 0 when the replay passed validation.
#include <cstdio>
#include <exception>

#include "graspless/model/scene.hpp"
#include "graspless/physics_check/physics_check.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: plan_and_replay SCENE.json\n");
    return 2;
  }
  try {
    const graspless::Scene scene = graspless::load_scene(argv[1]);
    graspless::PlannerOptions options;
    options.seed = 1;
    options.profile = "fast";
    graspless::PhysicsCheckOptions check;
    check.max_replays = 3;
    const graspless::PhysicsChecked result =
        graspless::plan_with_physics_check(scene, options, check);
    if (!result.plan.reached) {
      std::printf("no plan: %s\n", result.plan.reason.c_str());
      return 1;
    }
    std::printf("plan %s: %zu waypoints, replay %s after %d replay(s)\n",
                graspless::plan_digest(result.plan).c_str(), result.plan.path.size(),
                result.validation->passed ? "passed" : "failed",
                result.plan.physics_check->replays);
    return result.validation->passed ? 0 : 1;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "error: %s\n", error.what());
    return 2;
  }
}
