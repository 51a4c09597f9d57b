#include "graspless/compare/ompl_planner.hpp"

#include <ompl/base/PlannerData.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <optional>

#include "graspless/model/thread_cpu_time.hpp"
#include "manipulation_space.hpp"

namespace graspless::compare {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;
using compare::ManipulationStateSpace;

// Longest motion one extension tries, in Delta-steps (OMPL's "range"). GMRRT walks all the way to
// its sample; OMPL's planners keep a motion only when all of it is valid (KPIECE1 keeps a valid
// prefix), so they need a bound.
constexpr double kRangeSteps = 100.0;
// What a regrasp adds to the distance between states, in Delta-steps: the nearest node to a
// sample is one with the sample's fingers unless another is more than this much closer.
constexpr double kRegraspSteps = 20.0;
// KPIECE1's grid cell, in Delta-steps along x, y and the weighted heading.
constexpr double kCellSteps = 50.0;

// OMPL seeds every RNG it creates from one process-wide generator, which RNG::setSeed restarts
// (OMPL 1.5 logs an error when seeds were drawn before, and restarts it all the same). A run holds
// this lock while it restarts the generator with its own seed and creates its planner, whose
// generators (KPIECE1's grid's among them, which nothing else can reseed) draw their seeds from
// it; samplers are created under the lock too, so no other run draws a seed in between. Our
// sampler and goal draw from the run's Random. So a run's numbers depend on its seed alone,
// whatever other threads do, and nothing of one run's randomness carries over to the next.
// Recursive, since a planner's setup may create a sampler while its run holds the lock.
std::recursive_mutex& ompl_seeding_mutex() {
  static std::recursive_mutex mutex;
  return mutex;
}

std::uint_fast32_t ompl_seed(std::uint64_t seed) {
  const auto folded = static_cast<std::uint32_t>(seed ^ (seed >> 32));
  return folded == 0 ? 1 : folded;  // OMPL ignores a zero seed
}

std::vector<PlannedFinger> with_controls(std::span<const FingerLocation> fingers,
                                         std::span<const FingerControl> controls) {
  std::vector<PlannedFinger> planned;
  for (std::size_t i = 0; i < fingers.size(); ++i) planned.push_back({fingers[i], controls[i]});
  return planned;
}

class OmplRun {
 public:
  OmplRun(const Scene& scene, const std::string& planner_name);
  Plan solve(const planner::PlannerOptions& options);

 private:
  ob::PlannerPtr make_planner(const std::string& name) const;
  std::optional<int> initial_finger_set();
  std::vector<Waypoint> to_waypoints(og::PathGeometric& path);
  void append_motion(const ob::State* from, const ob::State* to, std::vector<Waypoint>& path);
  std::vector<FingerControl> rest_controls(std::span<const FingerLocation> fingers);
  std::string stop_reason(const planner::PlannerOptions& options,
                          std::chrono::steady_clock::time_point start) const;
  Plan finish(bool reached, std::string reason, std::vector<Waypoint> path, double cpu_start);

  Scene scene_;
  std::string planner_name_;
  compare::ManipulationProblem problem_;
  planner::Random random_;
  std::int64_t samples_ = 0;
  std::int64_t motion_checks_ = 0;
  std::shared_ptr<ManipulationStateSpace> space_;
  ob::SpaceInformationPtr si_;
  ob::ProblemDefinitionPtr problem_definition_;
  ob::PlannerPtr planner_;
};

OmplRun::OmplRun(const Scene& scene, const std::string& planner_name)
    : scene_(scene),
      planner_name_(planner_name),
      problem_(scene_),
      random_(scene_.planner.seed),
      space_(std::make_shared<ManipulationStateSpace>(
          scene_, static_cast<int>(problem_.finger_sets().size()),
          kRegraspSteps * scene_.planner.step)),
      si_(std::make_shared<ob::SpaceInformation>(space_)),
      problem_definition_(std::make_shared<ob::ProblemDefinition>(si_)) {
  space_->setStateSamplerAllocator([this](const ob::StateSpace* space) -> ob::StateSamplerPtr {
    const std::lock_guard<std::recursive_mutex> lock(ompl_seeding_mutex());
    return std::make_shared<compare::ManipulationSampler>(space, problem_, random_, samples_);
  });
  si_->setStateValidityChecker([this](const ob::State* state) {
    return problem_.configuration_free(ManipulationStateSpace::pose(state),
                                       ManipulationStateSpace::finger_set(state));
  });
  si_->setMotionValidator(
      std::make_shared<compare::ManipulationMotionValidator>(si_, problem_, motion_checks_));
  si_->setup();
  problem_definition_->setGoal(
      std::make_shared<compare::ManipulationGoal>(si_, problem_, random_, samples_));
  planner_ = make_planner(planner_name);
  planner_->setProblemDefinition(problem_definition_);
  planner_->setup();
}

ob::PlannerPtr OmplRun::make_planner(const std::string& name) const {
  const double range = kRangeSteps * scene_.planner.step;
  if (name == "RRT") {
    auto rrt = std::make_shared<og::RRT>(si_);
    rrt->setRange(range);
    rrt->setGoalBias(scene_.planner.goal_bias);
    return rrt;
  }
  if (name == "RRTConnect") {
    auto connect = std::make_shared<og::RRTConnect>(si_);
    connect->setRange(range);
    return connect;
  }
  auto kpiece = std::make_shared<og::KPIECE1>(si_);
  kpiece->setRange(range);
  kpiece->setGoalBias(scene_.planner.goal_bias);
  kpiece->setProjectionEvaluator(std::make_shared<compare::PoseProjection>(
      space_.get(), scene_.planner.weights, kCellSteps * scene_.planner.step));
  return kpiece;
}

// As GMRRT's first RANDOM_FINGER: a uniform finger set usable at the start.
std::optional<int> OmplRun::initial_finger_set() {
  std::vector<int> usable;
  for (int i = 0; i < static_cast<int>(problem_.finger_sets().size()); ++i) {
    if (problem_.configuration_free(scene_.start, i)) usable.push_back(i);
  }
  if (usable.empty()) return std::nullopt;
  return usable[random_.below(usable.size())];
}

std::string OmplRun::stop_reason(const planner::PlannerOptions& options,
                                 std::chrono::steady_clock::time_point start) const {
  if (options.cancel != nullptr && options.cancel->load()) return "interrupted";
  if (motion_checks_ >= scene_.planner.max_iterations) return "max_iterations";
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return elapsed >= scene_.planner.time_limit_s ? "time_limit" : "";
}

Plan OmplRun::solve(const planner::PlannerOptions& options) {
  const double cpu_start = thread_cpu_seconds();
  const auto start = std::chrono::steady_clock::now();
  const auto finger_set = initial_finger_set();
  if (!finger_set) return finish(false, "no_usable_fingers", {}, cpu_start);
  ob::ScopedState<> start_state(space_);
  ManipulationStateSpace::assign(start_state.get(), scene_.start, *finger_set);
  problem_definition_->addStartState(start_state);
  const ob::PlannerTerminationCondition stop([&] { return !stop_reason(options, start).empty(); });
  const ob::PlannerStatus status = planner_->solve(stop);
  if (status != ob::PlannerStatus::EXACT_SOLUTION) {
    const std::string reason = stop_reason(options, start);
    return finish(false, reason.empty() ? "planner_gave_up" : reason, {}, cpu_start);
  }
  auto& path = *problem_definition_->getSolutionPath()->as<og::PathGeometric>();
  return finish(true, "", to_waypoints(path), cpu_start);
}

std::vector<FingerControl> OmplRun::rest_controls(std::span<const FingerLocation> fingers) {
  const auto assignments = problem_.stability().admissible_modes(fingers);
  std::vector<FingerControl> controls;
  for (ControlMode mode : assignments.front()) controls.push_back({mode, 0.0});
  return controls;
}

// One OMPL motion as plan waypoints: the regrasp, if the fingers change, then the move's
// Delta-steps, checked again by the same MoveChecker that validated the motion. The controls
// carry over from the previous move when the fingers stay, as GMRRT's do; where the move does not
// go through from them, it is checked again from no controls, as the motion validator checked it
// (the controls a step chooses depend on those before it). A step that does not check again is
// left out, so check_plan rejects the plan rather than the plan hiding it.
void OmplRun::append_motion(const ob::State* from, const ob::State* to,
                            std::vector<Waypoint>& path) {
  const Pose start = ManipulationStateSpace::pose(from);
  const int new_set = ManipulationStateSpace::finger_set(to);
  const auto fingers = problem_.fingers(new_set);
  std::vector<FingerControl> previous;
  if (new_set != ManipulationStateSpace::finger_set(from)) {
    path.push_back({WaypointAction::kRegrasp, start, with_controls(fingers, rest_controls(fingers)),
                    std::nullopt});
  } else if (path.back().action == WaypointAction::kMove) {
    for (const PlannedFinger& finger : path.back().fingers) previous.push_back(finger.control);
  }
  const Pose goal = ManipulationStateSpace::pose(to);
  planner::MoveResult move = problem_.mover().check(start, goal, fingers, previous);
  if (move.stop != planner::MoveStop::kReached && !previous.empty()) {
    move = problem_.mover().check(start, goal, fingers, {});
  }
  for (const planner::MoveStep& step : move.steps) {
    path.push_back(planner::move_waypoint(fingers, step));
  }
}

std::vector<Waypoint> OmplRun::to_waypoints(og::PathGeometric& solution) {
  const auto& states = solution.getStates();
  const int first_set = ManipulationStateSpace::finger_set(states.front());
  const auto first_fingers = problem_.fingers(first_set);
  std::vector<Waypoint> path{{WaypointAction::kStart, ManipulationStateSpace::pose(states.front()),
                              with_controls(first_fingers, rest_controls(first_fingers)),
                              std::nullopt}};
  for (std::size_t i = 1; i < states.size(); ++i) append_motion(states[i - 1], states[i], path);
  // At rest the fingers hold the controls of the move that follows, as in GMRRT's plans.
  for (std::size_t i = path.size(); i-- > 1;) {
    if (path[i - 1].action != WaypointAction::kMove && path[i].action == WaypointAction::kMove) {
      path[i - 1].fingers = path[i].fingers;
    }
  }
  return path;
}

Plan OmplRun::finish(bool reached, std::string reason, std::vector<Waypoint> path,
                     double cpu_start) {
  Plan plan;
  plan.reached = reached;
  plan.reason = std::move(reason);
  plan.seed = scene_.planner.seed;
  plan.profile = "ompl:" + planner_name_;
  plan.scene = scene_;
  plan.path = std::move(path);
  for (const Waypoint& waypoint : plan.path) {
    if (waypoint.action == WaypointAction::kRegrasp) ++plan.stats.regrasps;
  }
  ob::PlannerData data(si_);
  planner_->getPlannerData(data);
  plan.stats.cpu_time_s = thread_cpu_seconds() - cpu_start;
  plan.stats.candidates_per_face = problem_.candidates().mean_per_face();
  plan.stats.samples = samples_;
  plan.stats.iterations = motion_checks_;
  plan.stats.tree_nodes = data.numVertices();
  plan.stats.step_checks = problem_.mover().step_checks();
  plan.stats.lp_solves = problem_.stability().lp_solves();
  return plan;
}

Scene effective_scene(const Scene& scene, const planner::PlannerOptions& options) {
  Scene effective = scene;
  if (options.seed) effective.planner.seed = *options.seed;
  if (options.time_limit_s) effective.planner.time_limit_s = *options.time_limit_s;
  if (options.max_iterations) effective.planner.max_iterations = *options.max_iterations;
  return effective;
}

}  // namespace

const std::vector<std::string>& OmplPlanner::known_names() {
  static const std::vector<std::string> names{"RRT", "RRTConnect", "KPIECE1"};
  return names;
}

OmplPlanner::OmplPlanner(std::string_view name) : name_(name) {
  const auto& names = known_names();
  if (std::find(names.begin(), names.end(), name_) == names.end()) {
    std::string accepted;
    for (const std::string& known : names) accepted += (accepted.empty() ? "" : ", ") + known;
    throw InputError("OMPL planner '" + name_ + "' is not available (accepted: " + accepted + ")");
  }
}

Plan OmplPlanner::plan(const Scene& scene, const planner::PlannerOptions& options) const {
  const Scene effective = effective_scene(scene, options);
  std::unique_ptr<OmplRun> run;
  {
    const std::lock_guard<std::recursive_mutex> lock(ompl_seeding_mutex());
    // OMPL's messages would interleave with our output; outcomes come back as return values.
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    ompl::RNG::setSeed(ompl_seed(effective.planner.seed));
    run = std::make_unique<OmplRun>(effective, name_);
  }
  return run->solve(options);
}

}  // namespace graspless::compare
