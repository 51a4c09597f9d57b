#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>

#include "cli_support.hpp"
#include "finger_argument.hpp"
#include "graspless/mechanics/stability.hpp"
#include "graspless/model/body.hpp"
#include "graspless/model/scene.hpp"

namespace graspless::cli {
namespace {

// Modes the user fixed are kept; the rules choose the others, keeping the largest z.
mechanics::StabilityResult evaluate(mechanics::StabilityEvaluator& evaluator, const Pose& pose,
                                    const Eigen::Vector3d& step,
                                    const std::vector<FingerArgument>& fingers) {
  std::vector<FingerLocation> locations;
  std::vector<std::optional<ControlMode>> modes;
  for (const auto& finger : fingers) {
    locations.push_back(finger.location);
    modes.push_back(finger.mode);
  }
  const bool all_given =
      std::all_of(modes.begin(), modes.end(), [](const auto& mode) { return mode.has_value(); });
  if (all_given) {
    std::vector<ControlMode> given;
    for (const auto& mode : modes) given.push_back(*mode);
    if (!evaluator.modes_admissible(locations, given)) {
      print_error("warning: these modes break the control-mode rules of the planner");
    }
  }
  auto result = mechanics::evaluate_given_modes(evaluator, pose, step, locations, modes);
  if (!result) {
    throw InputError(
        "option --finger: the given modes leave no assignment the rules allow (top-face fingers "
        "are force-controlled, at most one finger of a pinch is position-controlled); give every "
        "finger's mode to evaluate it anyway");
  }
  return std::move(*result);
}

void print_text(const mechanics::StabilityResult& result, const std::optional<ForceRange>& range,
                const std::vector<FingerArgument>& fingers) {
  if (result.feasible()) {
    std::printf("z = %.6g (feasible%s)\n", result.z, result.z >= kZCap ? ", capped" : "");
  } else {
    std::printf("z = -1 (infeasible: no equilibrium even without disturbance)\n");
  }
  for (std::size_t i = 0; i < fingers.size(); ++i) {
    const auto& location = fingers[i].location;
    const auto& control = result.controls[i];
    std::printf("finger %zu: face %d u %g v %g  %s", i, location.face, location.u, location.v,
                to_string(control.mode));
    if (control.mode == ControlMode::kForce && result.feasible()) {
      std::printf("  N_cmd = %.6g", control.normal_force);
    }
    if (range && range->equilibrium && control.mode == ControlMode::kPosition) {
      std::printf("  N in [%.6g, %.6g]", range->lowest[i], range->highest[i]);
    }
    std::printf("\n");
  }
  if (range && range->equilibrium) {
    if (range->support) {
      std::printf(
          "support = %.6g (the lowest load the footprint carries away from one of its edges over "
          "all undisturbed equilibria; below zero some of them tips the object)\n",
          *range->support);
    }
    std::printf(
        "force margin = %.6g (how far every position finger's force stays inside (0, "
        "max_normal_force)%s over all undisturbed equilibria)\n",
        range->margin, range->support ? ", and the support above zero," : "");
  }
}

void print_json(const mechanics::StabilityResult& result, const std::optional<ForceRange>& range) {
  const bool ranged = range && range->equilibrium;
  nlohmann::json fingers = nlohmann::json::array();
  for (std::size_t i = 0; i < result.controls.size(); ++i) {
    const auto& control = result.controls[i];
    nlohmann::json finger = {{"mode", to_string(control.mode)}};
    if (control.mode == ControlMode::kForce && result.feasible()) {
      finger["normal_force"] = control.normal_force;
    } else {
      finger["normal_force"] = nullptr;
    }
    finger["force_range"] =
        ranged ? nlohmann::json{range->lowest[i], range->highest[i]} : nlohmann::json(nullptr);
    fingers.push_back(finger);
  }
  nlohmann::json out = {{"z", result.z}, {"feasible", result.feasible()}, {"fingers", fingers}};
  out["force_margin"] = ranged ? nlohmann::json(range->margin) : nlohmann::json(nullptr);
  out["support"] =
      ranged && range->support ? nlohmann::json(*range->support) : nlohmann::json(nullptr);
  std::cout << out.dump() << "\n";
}

}  // namespace

void add_stability_command(CLI::App& app, Action& action) {
  auto* command = app.add_subcommand(
      "stability",
      "Stability z of one quasi-static step (docs/mechanics.md): the largest disturbance the "
      "fingers, floor and friction can resist while the object moves from POSE along STEP.");
  struct Arguments {
    std::string scene;
    std::vector<double> pose;
    std::vector<double> step;
    std::vector<std::string> fingers;
    bool json = false;
  };
  auto args = std::make_shared<Arguments>();
  command->add_option("scene", args->scene, "Scene file (JSON)")->required();
  command->add_option("--pose", args->pose, "Object pose X Y THETA")->expected(3)->required();
  command->add_option("--step", args->step, "Step direction DX DY DTHETA (world frame)")
      ->expected(3)
      ->required();
  command
      ->add_option("--finger", args->fingers,
                   "FACE,U,V[,MODE]: a fingertip location; MODE is position or force, absent "
                   "lets the control-mode rules choose (repeat for each finger)")
      ->required()
      ->allow_extra_args(false);
  command->add_flag("--json", args->json,
                    "Print one JSON object {z, feasible, force_margin, support, fingers: [{mode, "
                    "normal_force, force_range}]}");
  command->callback([args, &action] {
    action = [args] {
      const Scene scene = load_scene(args->scene);
      const Body body(scene.object);
      std::vector<FingerArgument> fingers;
      for (const auto& text : args->fingers) {
        fingers.push_back(parse_finger_argument(text, body, scene.fingers));
      }
      for (double value : args->pose) {
        if (!std::isfinite(value)) throw InputError("option --pose: expected finite numbers");
      }
      for (double value : args->step) {
        if (!std::isfinite(value)) throw InputError("option --step: expected finite numbers");
      }
      const Pose pose{args->pose[0], args->pose[1], args->pose[2]};
      const Eigen::Vector3d step(args->step[0], args->step[1], args->step[2]);
      mechanics::StabilityEvaluator evaluator(scene, body);
      const mechanics::StabilityResult result = evaluate(evaluator, pose, step, fingers);
      std::optional<ForceRange> range;
      if (result.feasible()) {
        std::vector<FingerLocation> locations;
        for (const auto& finger : fingers) locations.push_back(finger.location);
        range = evaluator.force_range(pose, step, locations, result.controls);
      }
      if (args->json) {
        print_json(result, range);
      } else {
        print_text(result, range, fingers);
      }
      return kSuccess;
    };
  });
}

}  // namespace graspless::cli
