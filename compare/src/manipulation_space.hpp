#pragma once

#include <ompl/base/MotionValidator.h>
#include <ompl/base/ProjectionEvaluator.h>
#include <ompl/base/StateSampler.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/spaces/DiscreteStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>

#include <span>
#include <vector>

#include "graspless/mechanics/stability.hpp"
#include "graspless/model/body.hpp"
#include "graspless/model/candidates.hpp"
#include "graspless/model/collision.hpp"
#include "graspless/model/scene.hpp"
#include "graspless/planner/move_checker.hpp"
#include "graspless/planner/random.hpp"

namespace graspless::compare {

namespace ob = ompl::base;

// The geometry, mechanics and finger sets of one planning problem, shared by the OMPL classes
// below (they hold it by pointer). One per run and per thread, like GMRRT's own members.
class ManipulationProblem {
 public:
  explicit ManipulationProblem(const Scene& scene);

  const Scene& scene() const { return scene_; }
  const std::vector<std::vector<FingerLocation>>& finger_sets() const { return finger_sets_; }
  std::span<const FingerLocation> fingers(int finger_set) const;
  const CandidateSet& candidates() const { return candidates_; }
  const CollisionChecker& collision() const { return collision_; }
  mechanics::StabilityEvaluator& stability() { return stability_; }
  planner::MoveChecker& mover() { return mover_; }

  bool configuration_free(const Pose& pose, int finger_set) const;
  // GMRRT's regrasp: the object stays at `pose`, the new set differs and is usable there.
  bool regrasp_legal(const Pose& pose, int from_set, int to_set) const;

 private:
  Scene scene_;
  Body body_;
  CollisionChecker collision_;
  mechanics::StabilityEvaluator stability_;
  planner::MoveChecker mover_;
  CandidateSet candidates_;
  std::vector<std::vector<FingerLocation>> finger_sets_;
};

// Object pose (SE2) plus the index of a finger set. A motion between states with different
// finger sets is a regrasp at the first state's pose followed by a move with the new fingers;
// `regrasp_distance` is what that regrasp adds to the distance.
class ManipulationStateSpace : public ob::CompoundStateSpace {
 public:
  ManipulationStateSpace(const Scene& scene, int finger_set_count, double regrasp_distance);

  static Pose pose(const ob::State* state);
  static int finger_set(const ob::State* state);
  static void assign(ob::State* state, const Pose& pose, int finger_set);

  double distance(const ob::State* a, const ob::State* b) const override;
  void interpolate(const ob::State* from, const ob::State* to, double t,
                   ob::State* state) const override;
  // The part of a motion's length spent on the regrasp.
  double regrasp_share(const ob::State* a, const ob::State* b) const;

 private:
  Eigen::Vector3d weights_;
  double regrasp_distance_;
};

// Uniform states whose object is inside the field and clear of obstacles, with a uniform finger
// set; near a state it proposes, with probability p_regrasp, a regrasp (same pose, other fingers),
// else a move (same fingers, nearby pose). OMPL's own samplers never repeat a pose, so they could
// not propose a regrasp. Draws from the run's Random, never from OMPL's generator.
class ManipulationSampler : public ob::StateSampler {
 public:
  ManipulationSampler(const ob::StateSpace* space, const ManipulationProblem& problem,
                      planner::Random& random, std::int64_t& samples);

  void sampleUniform(ob::State* state) override;
  void sampleUniformNear(ob::State* state, const ob::State* near, double distance) override;
  void sampleGaussian(ob::State* state, const ob::State* mean, double std_dev) override;

 private:
  void sample_around(ob::State* state, const ob::State* center, const Eigen::Vector3d& offset);
  int other_finger_set(int current);

  const ManipulationProblem* problem_;
  planner::Random* random_;
  std::int64_t* samples_;
};

// The step check of GMRRT (MoveChecker) as OMPL's motion validator.
class ManipulationMotionValidator : public ob::MotionValidator {
 public:
  ManipulationMotionValidator(const ob::SpaceInformationPtr& si, ManipulationProblem& problem,
                              std::int64_t& motion_checks);

  bool checkMotion(const ob::State* from, const ob::State* to) const override;
  bool checkMotion(const ob::State* from, const ob::State* to,
                   std::pair<ob::State*, double>& last_valid) const override;

 private:
  ManipulationProblem* problem_;
  std::int64_t* motion_checks_;
};

// The scene's goal pose with any finger set (within GMRRT's 1e-9 of the pose).
class ManipulationGoal : public ob::GoalSampleableRegion {
 public:
  ManipulationGoal(const ob::SpaceInformationPtr& si, const ManipulationProblem& problem,
                   planner::Random& random, std::int64_t& samples);

  double distanceGoal(const ob::State* state) const override;
  void sampleGoal(ob::State* state) const override;
  unsigned int maxSampleCount() const override;

 private:
  const ManipulationProblem* problem_;
  planner::Random* random_;
  std::int64_t* samples_;
  std::vector<int> usable_sets_;  // finger sets usable at the goal pose
};

// KPIECE1's grid: x, y and the weighted heading, so one cell spans similar distances each way.
class PoseProjection : public ob::ProjectionEvaluator {
 public:
  PoseProjection(const ob::StateSpace* space, const Eigen::Vector3d& weights, double cell_size);

  unsigned int getDimension() const override { return 3; }
  void defaultCellSizes() override;
  void project(const ob::State* state, Eigen::Ref<Eigen::VectorXd> projection) const override;

 private:
  double heading_scale_;
  double cell_size_;
};

}  // namespace graspless::compare
