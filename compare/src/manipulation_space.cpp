#include "manipulation_space.hpp"

#include <ompl/base/SpaceInformation.h>

#include <algorithm>
#include <cmath>

#include "graspless/model/pose.hpp"

namespace graspless::compare {
namespace {

constexpr double kGoalTolerance = 1e-9;  // GMRRT's and check_plan's
constexpr int kStateDraws = 100000;      // as GMRRT's RANDOM_STATE
constexpr int kFingerSetDraws = 100;

using PoseState = ob::SE2StateSpace::StateType;
using SetState = ob::DiscreteStateSpace::StateType;

bool spheres_apart(const Body& body, double radius, std::span<const FingerLocation> fingers) {
  for (std::size_t i = 0; i < fingers.size(); ++i) {
    for (std::size_t j = i + 1; j < fingers.size(); ++j) {
      const double gap =
          (body.sphere_center(fingers[i], radius) - body.sphere_center(fingers[j], radius)).norm();
      if (gap < 2 * radius) return false;
    }
  }
  return true;
}

// Every set of `count` distinct candidates whose spheres do not overlap one another: the finger
// placements a state can hold. Unordered, since the fingers are identical spheres.
std::vector<std::vector<FingerLocation>> enumerate_finger_sets(const Body& body,
                                                               const FingerSpec& spec,
                                                               const CandidateSet& candidates) {
  const auto& all = candidates.all();
  const auto count = static_cast<std::size_t>(spec.count);
  std::vector<std::vector<FingerLocation>> sets;
  std::vector<FingerLocation> current;
  const auto extend = [&](auto&& self, std::size_t first) -> void {
    if (current.size() == count) {
      if (spheres_apart(body, spec.radius, current)) sets.push_back(current);
      return;
    }
    for (std::size_t i = first; i + (count - current.size()) <= all.size(); ++i) {
      current.push_back(all[i]);
      self(self, i + 1);
      current.pop_back();
    }
  };
  extend(extend, 0);
  return sets;
}

}  // namespace

ManipulationProblem::ManipulationProblem(const Scene& scene)
    : scene_(scene),
      body_(scene_.object),
      collision_(scene_, body_),
      stability_(scene_, body_),
      mover_(scene_, body_, collision_, stability_),
      candidates_(body_, scene_.fingers, scene_.planner.initial_candidates),
      finger_sets_(enumerate_finger_sets(body_, scene_.fingers, candidates_)) {}

std::span<const FingerLocation> ManipulationProblem::fingers(int finger_set) const {
  return finger_sets_.at(static_cast<std::size_t>(finger_set));
}

bool ManipulationProblem::configuration_free(const Pose& pose, int finger_set) const {
  return collision_.object_free(pose) && collision_.fingers_free(pose, fingers(finger_set));
}

bool ManipulationProblem::regrasp_legal(const Pose& pose, int from_set, int to_set) const {
  return from_set != to_set && collision_.fingers_free(pose, fingers(to_set));
}

ManipulationStateSpace::ManipulationStateSpace(const Scene& scene, int finger_set_count,
                                               double regrasp_distance)
    : weights_(scene.planner.weights), regrasp_distance_(regrasp_distance) {
  setName("Manipulation");
  auto poses = std::make_shared<ob::SE2StateSpace>();
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, 0.0);
  bounds.setHigh(0, scene.field.x());
  bounds.setLow(1, 0.0);
  bounds.setHigh(1, scene.field.y());
  poses->setBounds(bounds);
  addSubspace(poses, 1.0);
  addSubspace(std::make_shared<ob::DiscreteStateSpace>(0, finger_set_count - 1), 1.0);
  lock();
}

Pose ManipulationStateSpace::pose(const ob::State* state) {
  const auto* se2 = state->as<ob::CompoundState>()->as<PoseState>(0);
  return {se2->getX(), se2->getY(), se2->getYaw()};
}

int ManipulationStateSpace::finger_set(const ob::State* state) {
  return state->as<ob::CompoundState>()->as<SetState>(1)->value;
}

void ManipulationStateSpace::assign(ob::State* state, const Pose& pose, int finger_set) {
  auto* compound = state->as<ob::CompoundState>();
  auto* se2 = compound->as<PoseState>(0);
  se2->setXY(pose.x, pose.y);
  se2->setYaw(pose.theta);
  compound->as<SetState>(1)->value = finger_set;
}

double ManipulationStateSpace::distance(const ob::State* a, const ob::State* b) const {
  const double regrasp = finger_set(a) == finger_set(b) ? 0.0 : regrasp_distance_;
  return regrasp + pose_distance(weights_, pose(a), pose(b));
}

double ManipulationStateSpace::regrasp_share(const ob::State* a, const ob::State* b) const {
  if (finger_set(a) == finger_set(b)) return 0.0;
  return regrasp_distance_ / distance(a, b);
}

// Along the motion: first the regrasp (the fingers change at once, the pose stays), then the
// straight move in pose_plus coordinates, the same line MoveChecker steps along.
void ManipulationStateSpace::interpolate(const ob::State* from, const ob::State* to, double t,
                                         ob::State* state) const {
  if (t >= 1.0) {
    copyState(state, to);
    return;
  }
  if (t <= 0.0) {
    copyState(state, from);
    return;
  }
  const Pose start = pose(from);
  const Eigen::Vector3d delta = pose_difference(start, pose(to));
  const double share = regrasp_share(from, to);
  const double move_fraction = share >= 1.0 ? 0.0 : std::max(0.0, (t - share) / (1.0 - share));
  assign(state, pose_plus(start, delta * move_fraction), finger_set(to));
}

ManipulationSampler::ManipulationSampler(const ob::StateSpace* space,
                                         const ManipulationProblem& problem,
                                         planner::Random& random, std::int64_t& samples)
    : ob::StateSampler(space), problem_(&problem), random_(&random), samples_(&samples) {}

int ManipulationSampler::other_finger_set(int current) {
  const auto count = problem_->finger_sets().size();
  if (count < 2) return current;
  // Uniform over the other sets: draw among count - 1 and skip the current one.
  const auto drawn = static_cast<int>(random_->below(count - 1));
  return drawn >= current ? drawn + 1 : drawn;
}

void ManipulationSampler::sampleUniform(ob::State* state) {
  ++*samples_;
  const Scene& scene = problem_->scene();
  const auto finger_set = static_cast<int>(random_->below(problem_->finger_sets().size()));
  for (int draw = 0; draw < kStateDraws; ++draw) {
    const Pose pose{random_->uniform(0.0, scene.field.x()), random_->uniform(0.0, scene.field.y()),
                    random_->uniform(-kPi, kPi)};
    if (problem_->collision().object_free(pose)) {
      ManipulationStateSpace::assign(state, pose, finger_set);
      return;
    }
  }
  ManipulationStateSpace::assign(state, scene.goal, finger_set);  // the goal is free by validation
}

void ManipulationSampler::sample_around(ob::State* state, const ob::State* center,
                                        const Eigen::Vector3d& offset) {
  ++*samples_;
  const Pose base = ManipulationStateSpace::pose(center);
  const int finger_set = ManipulationStateSpace::finger_set(center);
  if (random_->chance(problem_->scene().planner.p_regrasp)) {
    ManipulationStateSpace::assign(state, base, other_finger_set(finger_set));
    return;
  }
  Pose moved = pose_plus(base, offset);
  moved.x = std::clamp(moved.x, 0.0, problem_->scene().field.x());
  moved.y = std::clamp(moved.y, 0.0, problem_->scene().field.y());
  ManipulationStateSpace::assign(state, moved, finger_set);
}

// `distance` is in the weighted metric d, so the heading spread is distance / sqrt(w_theta).
void ManipulationSampler::sampleUniformNear(ob::State* state, const ob::State* near,
                                            double distance) {
  const Eigen::Vector3d scale = problem_->scene().planner.weights.cwiseSqrt().cwiseInverse();
  const Eigen::Vector3d unit{random_->uniform(-1.0, 1.0), random_->uniform(-1.0, 1.0),
                             random_->uniform(-1.0, 1.0)};
  sample_around(state, near, distance * unit.cwiseProduct(scale));
}

void ManipulationSampler::sampleGaussian(ob::State* state, const ob::State* mean, double std_dev) {
  const auto normal = [this] {
    // Box-Muller with 1 - u in (0, 1], so the logarithm is finite.
    const double u = 1.0 - random_->uniform();
    return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * kPi * random_->uniform());
  };
  const Eigen::Vector3d scale = problem_->scene().planner.weights.cwiseSqrt().cwiseInverse();
  const Eigen::Vector3d unit{normal(), normal(), normal()};
  sample_around(state, mean, std_dev * unit.cwiseProduct(scale));
}

ManipulationMotionValidator::ManipulationMotionValidator(const ob::SpaceInformationPtr& si,
                                                         ManipulationProblem& problem,
                                                         std::int64_t& motion_checks)
    : ob::MotionValidator(si), problem_(&problem), motion_checks_(&motion_checks) {}

bool ManipulationMotionValidator::checkMotion(const ob::State* from, const ob::State* to) const {
  std::pair<ob::State*, double> unused{nullptr, 0.0};
  return checkMotion(from, to, unused);
}

// The regrasp must be legal, then every Delta-step of the move connectable. On failure
// `last_valid` is the last configuration reached (the regrasped fingers at the start pose, or
// the last connectable step) and the fraction of the motion's length up to it.
bool ManipulationMotionValidator::checkMotion(const ob::State* from, const ob::State* to,
                                              std::pair<ob::State*, double>& last_valid) const {
  ++*motion_checks_;
  const auto* space = si_->getStateSpace()->as<ManipulationStateSpace>();
  const Pose start = ManipulationStateSpace::pose(from);
  const int old_set = ManipulationStateSpace::finger_set(from);
  const int new_set = ManipulationStateSpace::finger_set(to);
  const auto fail = [&](const Pose& pose, int finger_set, double fraction) {
    if (last_valid.first != nullptr) {
      ManipulationStateSpace::assign(last_valid.first, pose, finger_set);
      last_valid.second = fraction;
    }
    ++invalid_;
    return false;
  };
  if (old_set != new_set && !problem_->regrasp_legal(start, old_set, new_set)) {
    return fail(start, old_set, 0.0);
  }
  const planner::MoveResult move = problem_->mover().check(start, ManipulationStateSpace::pose(to),
                                                           problem_->fingers(new_set), {});
  if (move.stop != planner::MoveStop::kReached) {
    const double share = space->regrasp_share(from, to);
    const double done = static_cast<double>(move.steps_done()) / move.steps_planned;
    const Pose reached = move.steps.empty() ? start : move.steps.back().pose;
    return fail(reached, new_set, share + (1.0 - share) * done);
  }
  ++valid_;
  return true;
}

ManipulationGoal::ManipulationGoal(const ob::SpaceInformationPtr& si,
                                   const ManipulationProblem& problem, planner::Random& random,
                                   std::int64_t& samples)
    : ob::GoalSampleableRegion(si), problem_(&problem), random_(&random), samples_(&samples) {
  setThreshold(kGoalTolerance);
  const Pose goal = problem.scene().goal;
  for (int i = 0; i < static_cast<int>(problem.finger_sets().size()); ++i) {
    if (problem.configuration_free(goal, i)) usable_sets_.push_back(i);
  }
}

double ManipulationGoal::distanceGoal(const ob::State* state) const {
  const Scene& scene = problem_->scene();
  return pose_distance(scene.planner.weights, ManipulationStateSpace::pose(state), scene.goal);
}

void ManipulationGoal::sampleGoal(ob::State* state) const {
  ++*samples_;
  const int finger_set =
      usable_sets_.empty() ? 0 : usable_sets_[random_->below(usable_sets_.size())];
  ManipulationStateSpace::assign(state, problem_->scene().goal, finger_set);
}

unsigned int ManipulationGoal::maxSampleCount() const {
  return static_cast<unsigned int>(usable_sets_.size());
}

PoseProjection::PoseProjection(const ob::StateSpace* space, const Eigen::Vector3d& weights,
                               double cell_size)
    : ob::ProjectionEvaluator(space),
      heading_scale_(std::sqrt(weights.z())),
      cell_size_(cell_size) {}

void PoseProjection::defaultCellSizes() { cellSizes_.assign(3, cell_size_); }

void PoseProjection::project(const ob::State* state, Eigen::Ref<Eigen::VectorXd> projection) const {
  const Pose pose = ManipulationStateSpace::pose(state);
  projection << pose.x, pose.y, heading_scale_ * pose.theta;
}

}  // namespace graspless::compare
