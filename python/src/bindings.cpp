// The `graspless` Python module's native part (_graspless). The package's __init__.py adds the
// conveniences that are easier in Python (scenes from dicts, JSON as dicts).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <map>
#include <nlohmann/json.hpp>

#include "arrays.hpp"
#include "graspless/mechanics/stability.hpp"
#include "graspless/model/body.hpp"
#include "graspless/model/plan.hpp"
#include "graspless/model/scene.hpp"
#include "graspless/model/version.hpp"
#include "graspless/physics_check/physics_check.hpp"
#include "graspless/planner/gmrrt.hpp"
#include "graspless/planner/plan_checker.hpp"
#include "graspless/report/bundle.hpp"
#include "graspless/sim/replay.hpp"
#include "graspless/validate/validate.hpp"

namespace graspless::python {
namespace {

// A fingertip as Python gives it: (face, u, v) or (face, u, v, mode) with mode "position",
// "force" or None.
using FingerTuple = std::tuple<int, double, double, std::optional<std::string>>;

std::optional<ControlMode> mode_named(const std::optional<std::string>& name) {
  if (!name) return std::nullopt;
  if (*name == "position") return ControlMode::kPosition;
  if (*name == "force") return ControlMode::kForce;
  throw InputError("finger mode '" + *name + "': expected \"position\", \"force\" or None");
}

Scene scene_from_json(const std::string& text, const std::string& source) {
  return parse_scene(nlohmann::json::parse(text), source);
}

// The step's z, modes and commands, as `graspless stability --json` prints them (without its
// force ranges and support).
std::string stability(const Scene& scene, std::array<double, 3> pose, std::array<double, 3> step,
                      const std::vector<FingerTuple>& fingers) {
  const Body body(scene.object);
  std::vector<FingerLocation> locations;
  std::vector<std::optional<ControlMode>> modes;
  for (const auto& [face, u, v, mode] : fingers) {
    if (face < 0 || face >= body.face_count()) {
      throw InputError("finger face " + std::to_string(face) + ": expected 0 to " +
                       std::to_string(body.face_count() - 1));
    }
    locations.push_back({face, u, v});
    modes.push_back(mode_named(mode));
  }
  mechanics::StabilityEvaluator evaluator(scene, body);
  const Pose at{pose[0], pose[1], pose[2]};
  const Eigen::Vector3d direction(step[0], step[1], step[2]);
  const auto result = mechanics::evaluate_given_modes(evaluator, at, direction, locations, modes);
  if (!result) throw InputError("the given modes leave no assignment the mode rules allow");
  nlohmann::json out = {{"z", result->z}, {"feasible", result->feasible()}};
  nlohmann::json controls = nlohmann::json::array();
  for (const FingerControl& control : result->controls) {
    controls.push_back({{"mode", to_string(control.mode)},
                        {"normal_force", control.mode == ControlMode::kForce && result->feasible()
                                             ? nlohmann::json(control.normal_force)
                                             : nlohmann::json(nullptr)}});
  }
  out["fingers"] = controls;
  return out.dump();
}

Plan plan(const Scene& scene, std::optional<std::uint64_t> seed, std::optional<std::string> profile,
          std::optional<std::int64_t> max_iterations, std::optional<double> time_limit,
          bool physics_check, int max_replays) {
  planner::PlannerOptions options;
  options.seed = seed;
  options.profile = std::move(profile);
  options.max_iterations = max_iterations;
  options.time_limit_s = time_limit;
  if (!physics_check) return planner::plan_manipulation(scene, options);
  physics_check::PhysicsCheckOptions check;
  check.max_replays = max_replays;
  return physics_check::plan_with_physics_check(scene, options, check).plan;
}

py::dict check(const Plan& plan) {
  const planner::PlanCheck result = planner::check_plan(plan);
  py::dict out;
  out["valid"] = result.valid;
  out["waypoint"] = result.waypoint;
  out["reason"] = result.reason;
  return out;
}

// Like `graspless replay`: only a plan that reached its goal and passes check_plan.
motion::Trace replay(const Plan& plan) {
  if (!plan.reached || plan.path.empty()) {
    throw InputError("replay: expected a plan that reached its goal (" + plan.reason + ")");
  }
  if (const planner::PlanCheck result = planner::check_plan(plan); !result.valid) {
    throw InputError("replay: check_plan rejects the plan: waypoint " +
                     std::to_string(result.waypoint) + ": " + result.reason);
  }
  return sim::replay_plan(plan);
}

std::vector<std::filesystem::path> render(const Plan& plan, const std::filesystem::path& out,
                                          const motion::Trace* trace,
                                          const validate::Validation* validation, bool video,
                                          int width, int height) {
  report::BundleOptions options;
  options.video = video;
  options.video_path = "replay.mp4";
  options.width = width;
  options.height = height;
  const report::BundleResult result =
      report::write_report_bundle(plan, trace, validation, out, options);
  return result.written();
}

void bind_files(py::module_& m) {
  py::class_<Scene>(m, "Scene", "A scene: object, fingers, friction, field, obstacles, start, goal")
      .def_property_readonly(
          "start",
          [](const Scene& s) { return std::make_tuple(s.start.x, s.start.y, s.start.theta); })
      .def_property_readonly(
          "goal", [](const Scene& s) { return std::make_tuple(s.goal.x, s.goal.y, s.goal.theta); })
      .def_property_readonly("finger_count", [](const Scene& s) { return s.fingers.count; })
      .def("to_json", [](const Scene& s) { return scene_to_json(s).dump(); });
  m.def("load_scene", &load_scene, py::arg("path"), "Reads and validates a scene file");
  m.def("scene_from_json", &scene_from_json, py::arg("text"), py::arg("source") = "<scene>");

  py::class_<Plan>(m, "Plan", "A plan: where each finger goes, its mode and its force")
      .def_readonly("reached", &Plan::reached)
      .def_readonly("reason", &Plan::reason)
      .def_readonly("seed", &Plan::seed)
      .def_readonly("profile", &Plan::profile)
      .def_property_readonly("digest", &plan_digest)
      .def_property_readonly("poses", &plan_poses)
      .def_property_readonly("z", &plan_z)
      .def_property_readonly("commands", &plan_commands)
      .def_property_readonly("actions",
                             [](const Plan& p) {
                               std::vector<std::string> actions;
                               for (const Waypoint& w : p.path)
                                 actions.push_back(to_string(w.action));
                               return actions;
                             })
      .def("__len__", [](const Plan& p) { return p.path.size(); })
      .def("to_json", [](const Plan& p) { return plan_to_json(p).dump(); });
  m.def("load_plan", &load_plan, py::arg("path"));
  m.def("save_plan", &save_plan, py::arg("plan"), py::arg("path"));

  py::class_<motion::Trace>(m, "Trace", "The recorded replay of a plan in Bullet")
      .def_readonly("completed", &motion::Trace::completed)
      .def_readonly("stop_reason", &motion::Trace::stop_reason)
      .def_property_readonly("digest", &motion::trace_digest)
      .def_property_readonly("times", &trace_times)
      .def_property_readonly("planned",
                             [](const motion::Trace& t) { return trace_poses(t, false); })
      .def_property_readonly("simulated",
                             [](const motion::Trace& t) { return trace_poses(t, true); })
      .def_property_readonly("normal_forces",
                             [](const motion::Trace& t) { return trace_finger_values(t, false); })
      .def_property_readonly("in_contact",
                             [](const motion::Trace& t) { return trace_finger_values(t, true); })
      .def("to_json", [](const motion::Trace& t) { return motion::trace_to_json(t).dump(); });
  m.def("load_trace", &motion::load_trace, py::arg("path"));
  m.def("save_trace",
        py::overload_cast<const motion::Trace&, const std::filesystem::path&>(&motion::save_trace),
        py::arg("trace"), py::arg("path"));

  py::class_<validate::Validation>(m, "Validation", "A replay compared with its plan")
      .def_readonly("passed", &validate::Validation::passed)
      .def_property_readonly("metrics",
                             [](const validate::Validation& v) {
                               std::map<std::string, double> named;
                               for (const auto& [metric, value] : v.metrics) {
                                 named[std::string(validate::metric_name(metric))] = value;
                               }
                               return named;
                             })
      .def_property_readonly("failures", &validate::describe_failures)
      .def("to_json",
           [](const validate::Validation& v) { return validate::validation_to_json(v).dump(); });
}

}  // namespace

PYBIND11_MODULE(_graspless, m) {
  m.doc() = "graspless: graspless manipulation planning with a physics replay that checks it";
  m.attr("__version__") = version_string();
  py::register_exception<InputError>(m, "InputError", PyExc_ValueError);
  bind_files(m);
  m.def("stability", &stability, py::arg("scene"), py::arg("pose"), py::arg("step"),
        py::arg("fingers"), "z of one step as JSON text (see graspless.stability)");
  m.def("plan", &plan, py::arg("scene"), py::arg("seed") = std::nullopt,
        py::arg("profile") = std::nullopt, py::arg("max_iterations") = std::nullopt,
        py::arg("time_limit") = std::nullopt, py::arg("physics_check") = false,
        py::arg("max_replays") = physics_check::PhysicsCheckOptions{}.max_replays,
        py::call_guard<py::gil_scoped_release>(), "Plans with GMRRT (the GIL is released)");
  m.def("check_plan", &check, py::arg("plan"), "Re-verifies a plan from its content alone");
  m.def("replay", &replay, py::arg("plan"), py::call_guard<py::gil_scoped_release>(),
        "Replays a checked plan in Bullet (the GIL is released)");
  m.def(
      "validate",
      [](const Plan& plan, const motion::Trace& trace) {
        return validate::validate_trace(plan, trace);
      },
      py::arg("plan"), py::arg("trace"), py::call_guard<py::gil_scoped_release>());
  m.def("render", &render, py::arg("plan"), py::arg("out"), py::arg("trace") = nullptr,
        py::arg("validation") = nullptr, py::arg("video") = false, py::arg("width") = 1280,
        py::arg("height") = 720, py::call_guard<py::gil_scoped_release>(),
        "Snapshots, the HTML report and (video=True) replay.mp4 into the folder `out`");
}

}  // namespace graspless::python
