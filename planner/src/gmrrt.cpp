#include "graspless/planner/gmrrt.hpp"

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>

#include "gmrrt_search.hpp"
#include "graspless/model/thread_cpu_time.hpp"

namespace graspless::planner {
namespace gmrrt {
namespace {

// The search needs only whether a step reaches z_min; z is computed on the steps of the path it
// returns (simplify_path()).
constexpr mechanics::StepZ kSearchZ = mechanics::StepZ::kAtLeastZMin;

Scene effective_scene(const Scene& scene, const PlannerOptions& options) {
  Scene effective = scene;
  PlannerParams& params = effective.planner;
  if (options.seed) params.seed = *options.seed;
  if (options.time_limit_s) params.time_limit_s = *options.time_limit_s;
  if (options.max_iterations) params.max_iterations = *options.max_iterations;
  if (options.profile) params.profile = *options.profile;
  return effective;
}

}  // namespace

int Gmrrt::nearest_neighbor(const Pose& target) {
  for (std::size_t i = tree_poses_.size(); i < tree_.size(); ++i) tree_poses_.add(tree_[i].pose);
  tree_poses_.nearest(
      target, [&](int i) { return tree_[static_cast<std::size_t>(i)].alive; }, ties_);
  assert(!ties_.empty());  // the root is never removed
  if (ties_.size() == 1) return ties_.front();
  return ties_[random_.below(ties_.size())];
}

int Gmrrt::add_move_node(int parent, MoveResult move) {
  Node node;
  node.pose = move.steps.back().pose;
  node.fingers = tree_[static_cast<std::size_t>(parent)].fingers;
  node.controls = move.steps.back().controls;
  node.parent = parent;
  node.action = WaypointAction::kMove;
  node.steps = PackedSteps(move.steps, static_cast<int>(node.fingers.size()));
  node.step = move.step;
  tree_.push_back(std::move(node));
  const int index = static_cast<int>(tree_.size()) - 1;
  if (pose_distance(params_.weights, tree_.back().pose, scene_.goal) <= kGoalTolerance) {
    goal_node_ = index;
  }
  return index;
}

// Fast profile: from every new node, a straight move towards the goal with the node's fingers.
void Gmrrt::connect_to_goal(int node) {
  if (goal_node_ >= 0) return;
  const Node& from = tree_[static_cast<std::size_t>(node)];
  MoveResult move = mover_.check(from.pose, scene_.goal, from.fingers, from.controls, kSearchZ);
  if (move.steps_done() >= 1) add_move_node(node, std::move(move));
}

double Gmrrt::extend_by_move(int near, const Pose& target) {
  const Node& from = tree_[static_cast<std::size_t>(near)];
  MoveResult move = mover_.check(from.pose, target, from.fingers, from.controls, kSearchZ);
  if (move.steps_planned == 0) return 0.0;
  const double failure_rate = move.failure_rate();
  if (move.steps_done() >= 1) {
    const int node = add_move_node(near, std::move(move));
    if (fast_) connect_to_goal(node);
  }
  return failure_rate;
}

double Gmrrt::extend_by_regrasp(int near, const Pose& target) {
  const Pose pose = tree_[static_cast<std::size_t>(near)].pose;
  auto fingers = fast_ ? best_regrasp_fingers(near, target)
                       : random_fingers(pose, tree_[static_cast<std::size_t>(near)].fingers);
  if (!fingers) return 1.0;
  Node node;
  node.pose = pose;
  node.fingers = std::move(*fingers);
  node.parent = near;
  node.action = WaypointAction::kRegrasp;
  tree_.push_back(std::move(node));
  if (fast_) connect_to_goal(static_cast<int>(tree_.size()) - 1);
  return 0.0;
}

double Gmrrt::extend(const Pose& target) {
  const int near = nearest_neighbor(target);
  if (random_.chance(params_.p_regrasp)) return extend_by_regrasp(near, target);
  return extend_by_move(near, target);
}

void Gmrrt::report_progress(std::chrono::steady_clock::time_point start) {
  if (!options_.on_progress) return;
  const auto now = std::chrono::steady_clock::now();
  if (std::chrono::duration<double>(now - last_progress_).count() < kProgressPeriodS) return;
  last_progress_ = now;
  double best = std::numeric_limits<double>::infinity();
  for (const Node& node : tree_) {
    if (node.alive) best = std::min(best, pose_distance(params_.weights, node.pose, scene_.goal));
  }
  options_.on_progress({iterations_, static_cast<std::int64_t>(tree_.size()),
                        std::chrono::duration<double>(now - start).count(), best});
}

// The root: the start with fingers that can be placed there. False when there are none.
bool Gmrrt::start_tree() {
  auto initial = random_fingers(scene_.start, {});
  if (!initial) return false;
  tree_.push_back({scene_.start, std::move(*initial), {}, -1, WaypointAction::kStart, {}});
  // Already there: the plan is the start alone, not a tour that happens to come back.
  if (pose_distance(params_.weights, scene_.start, scene_.goal) <= kGoalTolerance) goal_node_ = 0;
  return true;
}

Plan Gmrrt::run() {
  cpu_start_ = thread_cpu_seconds();
  const auto start = std::chrono::steady_clock::now();
  last_progress_ = start;
  const std::int64_t round_start = iterations_;
  if (tree_.empty() && !start_tree()) return finish(false, "no_usable_fingers");
  if (goal_node_ >= 0) return finish(true, "");
  if (cancelled()) return finish(false, "interrupted");
  if (fast_ && tree_.size() == 1) connect_to_goal(0);
  while (true) {
    if (goal_node_ >= 0) return finish(true, "");
    if (iterations_ - round_start >= params_.max_iterations) {
      return finish(false, "max_iterations");
    }
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (elapsed >= params_.time_limit_s) return finish(false, "time_limit");
    if (cancelled()) return finish(false, "interrupted");
    ++iterations_;
    const double failure_rate = extend(random_state());
    if (goal_node_ >= 0) return finish(true, "");
    average_.add(failure_rate);
    if (average_.count() > params_.M_f && average_.mean() > params_.R_f) {
      grow_candidates();
      average_.restart();
    }
    report_progress(start);
  }
}

bool Gmrrt::cancelled() const { return options_.cancel != nullptr && options_.cancel->load(); }

bool Gmrrt::edge_banned(const Node& node) const {
  if (node.parent < 0) return false;
  const Node& parent = tree_[static_cast<std::size_t>(node.parent)];
  if (node.action == WaypointAction::kRegrasp) {
    // A ban without an end: these fingers could not be placed at this pose.
    return std::any_of(mover_.bans().begin(), mover_.bans().end(), [&](const StepBan& ban) {
      return !ban.to && ban.covers_nearby(params_.weights, node.pose, node.pose, node.fingers);
    });
  }
  Pose from = parent.pose;
  for (int i = 0; i < node.steps.size(); ++i) {
    const Pose to = node.steps.pose(i);
    if (mover_.banned_nearby(from, to, node.fingers)) return true;
    from = to;
  }
  return false;
}

// Edges lose only what the replay showed (the bans' nearby part); a ban's wider part keeps new
// steps out. Parents come before their children in the tree, so one pass in order reaches every
// subtree.
void Gmrrt::reject(std::span<const StepBan> bans) {
  for (const StepBan& ban : bans) mover_.ban(ban);
  for (Node& node : tree_) {
    if (!node.alive || node.parent < 0) continue;
    node.alive = tree_[static_cast<std::size_t>(node.parent)].alive && !edge_banned(node);
  }
  if (goal_node_ >= 0 && !tree_[static_cast<std::size_t>(goal_node_)].alive) goal_node_ = -1;
  // A start-equals-goal plan has no steps to ban; it stays what it is.
}

std::vector<FingerControl> Gmrrt::default_controls(std::span<const FingerLocation> fingers) const {
  const auto assignments = stability_.admissible_modes(fingers);
  std::vector<FingerControl> controls;
  for (ControlMode mode : assignments.front()) controls.push_back({mode, 0.0});
  return controls;
}

// Grows every face to the next square count unless that passes the scene's cap; then the set
// stays as it is for the rest of the run.
void Gmrrt::grow_candidates() {
  const int side = static_cast<int>(std::lround(std::sqrt(candidates_.target_per_face())));
  if ((side + 1) * (side + 1) > params_.max_candidates_per_face) {
    candidate_cap_reached_ = true;
    return;
  }
  candidates_.add_locations();
}

std::vector<Waypoint> Gmrrt::read_path(int goal_node,
                                       std::vector<Eigen::Vector3d>& move_steps) const {
  move_steps.clear();
  std::vector<int> chain;
  for (int node = goal_node; node >= 0; node = tree_[static_cast<std::size_t>(node)].parent) {
    chain.push_back(node);
  }
  std::reverse(chain.begin(), chain.end());
  std::vector<Waypoint> path;
  const auto with_controls = [](std::span<const FingerLocation> fingers,
                                std::span<const FingerControl> controls) {
    std::vector<PlannedFinger> planned;
    for (std::size_t i = 0; i < fingers.size(); ++i) planned.push_back({fingers[i], controls[i]});
    return planned;
  };
  for (int index : chain) {
    const Node& node = tree_[static_cast<std::size_t>(index)];
    if (node.action != WaypointAction::kMove) {
      // At rest the fingers hold the controls of the move that follows (filled in below).
      path.push_back({node.action, node.pose,
                      with_controls(node.fingers, default_controls(node.fingers)), std::nullopt});
      move_steps.push_back(Eigen::Vector3d::Zero());
      continue;
    }
    for (int i = 0; i < node.steps.size(); ++i) {
      path.push_back(move_waypoint(node.fingers, node.steps.step(i)));
      move_steps.push_back(node.step);
    }
  }
  for (std::size_t i = path.size(); i-- > 1;) {
    if (path[i - 1].action != WaypointAction::kMove && path[i].action == WaypointAction::kMove) {
      path[i - 1].fingers = path[i].fingers;
      for (PlannedFinger& finger : path[i - 1].fingers) finger.force_range.reset();
    }
  }
  return path;
}

Plan Gmrrt::finish(bool reached, std::string reason) {
  Plan plan;
  plan.reached = reached;
  plan.reason = std::move(reason);
  plan.seed = params_.seed;
  plan.profile = params_.profile;
  plan.scene = scene_;
  std::vector<Eigen::Vector3d> move_steps;
  if (reached) plan.path = read_path(goal_node_, move_steps);
  // Table-1 statistics describe the search; simplification is measured on its own.
  const PathMeasure search = measure_path(plan.path, params_.weights);
  plan.stats.regrasps = search.regrasps;
  plan.stats.search_path_length = search.length;
  plan.stats.search_rotation = search.rotation;
  const double round_cpu = thread_cpu_seconds() - cpu_start_;
  plan.stats.cpu_time_s = cpu_earlier_rounds_ + round_cpu;
  cpu_earlier_rounds_ += round_cpu;
  plan.stats.candidates_per_face = candidates_.mean_per_face();
  plan.stats.samples = samples_;
  plan.stats.iterations = iterations_;
  plan.stats.tree_nodes = static_cast<std::int64_t>(tree_.size());  // removed edges included
  plan.stats.step_checks = mover_.step_checks();
  plan.stats.lp_solves = stability_.lp_solves();
  plan.stats.step_check_s = mover_.step_check_seconds();
  plan.stats.step_outcomes = mover_.step_outcomes();
  plan.stats.candidate_cap_reached = candidate_cap_reached_;
  if (reached) simplify(plan, move_steps);
  return plan;
}

void Gmrrt::simplify(Plan& plan, std::span<const Eigen::Vector3d> move_steps) {
  const double cpu_start = thread_cpu_seconds();
  SimplifyOptions options;
  options.command_tolerance = kSimplifyCommandShare * scene_.fingers.max_normal_force;
  plan.path =
      simplify_path(plan.path, mover_, collision_, random_, params_, options, nullptr, move_steps);
  plan.stats.simplify_cpu_s = thread_cpu_seconds() - cpu_start;
  const PathMeasure simplified = measure_path(plan.path, params_.weights);
  plan.stats.path_regrasps = simplified.regrasps;
  plan.stats.path_length = simplified.length;
  plan.stats.rotation = simplified.rotation;
}

}  // namespace gmrrt

using gmrrt::Gmrrt;

bool planner_profile_known(std::string_view profile) {
  return std::find(kPlannerProfiles.begin(), kPlannerProfiles.end(), profile) !=
         kPlannerProfiles.end();
}

struct PlanSearch::Impl {
  Impl(const Scene& scene, const PlannerOptions& options) : search(scene, options) {}
  Gmrrt search;
};

PlanSearch::PlanSearch(const Scene& scene, const PlannerOptions& options) {
  const Scene effective = gmrrt::effective_scene(scene, options);
  if (!planner_profile_known(effective.planner.profile)) {
    throw InputError("profile '" + effective.planner.profile +
                     "' is not available (accepted: \"paper\", \"fast\")");
  }
  impl_ = std::make_unique<Impl>(effective, options);
}

PlanSearch::~PlanSearch() = default;
PlanSearch::PlanSearch(PlanSearch&&) noexcept = default;
PlanSearch& PlanSearch::operator=(PlanSearch&&) noexcept = default;

Plan PlanSearch::next() { return impl_->search.run(); }
void PlanSearch::reject(std::span<const StepBan> bans) { impl_->search.reject(bans); }
std::int64_t PlanSearch::iterations() const { return impl_->search.iterations(); }

Plan plan_manipulation(const Scene& scene, const PlannerOptions& options) {
  return PlanSearch(scene, options).next();
}

}  // namespace graspless::planner
