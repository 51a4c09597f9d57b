#pragma once

// The GMRRT search behind PlanSearch: its tree, its sampling (gmrrt_sampling.cpp) and its growth
// (gmrrt.cpp). Internal to the planner.
#include <chrono>
#include <optional>
#include <span>
#include <vector>

#include "graspless/mechanics/stability.hpp"
#include "graspless/model/body.hpp"
#include "graspless/model/candidates.hpp"
#include "graspless/model/collision.hpp"
#include "graspless/model/thread_cpu_time.hpp"
#include "graspless/planner/gmrrt.hpp"
#include "graspless/planner/move_checker.hpp"
#include "graspless/planner/path_simplifier.hpp"
#include "graspless/planner/random.hpp"
#include "nearest_poses.hpp"
#include "packed_steps.hpp"

namespace graspless::planner::gmrrt {

constexpr double kGoalTolerance = 1e-9;
constexpr int kFingerDraws = 100;
constexpr int kStateDraws = 100000;
constexpr double kProgressPeriodS = 0.25;

// The fast profile's knobs (the model allows profiles beyond the paper's).
constexpr double kFastPinchProbability = 0.8;  // RANDOM_FINGER draws an opposed pair
constexpr double kFastGoalBias = 0.2;
constexpr int kFastRegraspCandidates = 6;  // finger sets compared by their first step
// Where a shortcut joins the path, its force commands may jump by this share of the force limit
// (2.5 of the default 50) without the steps after the junction being checked again.
constexpr double kSimplifyCommandShare = 0.05;

struct Node {
  Pose pose;
  std::vector<FingerLocation> fingers;
  std::vector<FingerControl> controls;  // of the step that reached it; empty after start/regrasp
  int parent = -1;
  WaypointAction action = WaypointAction::kStart;
  PackedSteps steps;  // a move's steps from the parent's pose
  // The move's step vector s (MoveResult::step): the steps whose z the search left unset get it
  // from the pose before them and s when they are on the path returned.
  Eigen::Vector3d step = Eigen::Vector3d::Zero();
  // Cleared when a replay failed on the node's edge or on one it grew from: the search no longer
  // extends it, and no path goes through it.
  bool alive = true;
};

// Running average A of the connection failure rates C_k since the last candidate addition.
class FailureAverage {
 public:
  void add(double failure_rate) {
    sum_ += failure_rate;
    ++count_;
  }
  void restart() { *this = {}; }
  int count() const { return count_; }
  double mean() const { return count_ == 0 ? 0.0 : sum_ / count_; }

 private:
  double sum_ = 0.0;
  int count_ = 0;
};

class Gmrrt {
 public:
  Gmrrt(const Scene& scene, PlannerOptions options)
      : scene_(scene),
        params_(scene_.planner),
        options_(std::move(options)),
        body_(scene_.object),
        collision_(scene_, body_),
        stability_(scene_, body_),
        mover_(scene_, body_, collision_, stability_),
        candidates_(body_, scene_.fingers, params_.initial_candidates),
        random_(params_.seed),
        tree_poses_(params_.weights),
        fast_(params_.profile == "fast") {
    for (int i = 0; i < body_.face_count(); ++i) {
      int opposite = -1;
      for (int j = 0; j < body_.face_count() && opposite < 0; ++j) {
        if (faces_pinch(body_.face(i), body_.face(j)) && !body_.face(j).is_bottom) {
          opposite = j;
        }
      }
      opposite_face_.push_back(
          body_.face(i).is_bottom || presses_from_above(body_.face(i)) ? -1 : opposite);
    }
  }

  // Searches until a path reaches the goal or this round's budget is spent.
  Plan run();
  void reject(std::span<const StepBan> bans);
  std::int64_t iterations() const { return iterations_; }

 private:
  bool cancelled() const;
  bool edge_banned(const Node& node) const;
  bool start_tree();
  Pose random_state();
  std::optional<std::vector<FingerLocation>> random_fingers(const Pose& pose,
                                                            std::span<const FingerLocation> avoid);
  std::vector<FingerLocation> draw_uniform_fingers();
  std::vector<FingerLocation> draw_pinch_fingers();
  std::optional<std::vector<FingerLocation>> best_regrasp_fingers(int near, const Pose& target);
  int nearest_neighbor(const Pose& target);
  void connect_to_goal(int node);
  void grow_candidates();
  int add_move_node(int parent, MoveResult move);
  double extend(const Pose& target);
  double extend_by_move(int near, const Pose& target);
  double extend_by_regrasp(int near, const Pose& target);
  void report_progress(std::chrono::steady_clock::time_point start);
  Plan finish(bool reached, std::string reason);
  // `move_steps` as read_path() gives them.
  void simplify(Plan& plan, std::span<const Eigen::Vector3d> move_steps);
  // The path to `goal_node`; per waypoint, `move_steps` gets the step vector its move was checked
  // with (zero off moves), from which simplify_path() computes the z the search left unset.
  std::vector<Waypoint> read_path(int goal_node, std::vector<Eigen::Vector3d>& move_steps) const;
  std::vector<FingerControl> default_controls(std::span<const FingerLocation> fingers) const;

  Scene scene_;
  const PlannerParams& params_;
  PlannerOptions options_;
  Body body_;
  CollisionChecker collision_;
  mechanics::StabilityEvaluator stability_;
  MoveChecker mover_;
  CandidateSet candidates_;
  Random random_;
  std::vector<Node> tree_;
  NearestPoses tree_poses_;  // tree_'s poses, in the same order (kept up by nearest_neighbor)
  std::vector<int> ties_;    // nearest_neighbor's scratch
  FailureAverage average_;
  std::int64_t samples_ = 0;
  std::int64_t iterations_ = 0;
  int goal_node_ = -1;
  bool candidate_cap_reached_ = false;
  bool fast_ = false;
  std::vector<int> opposite_face_;   // per face: a face whose normal opposes it, or -1
  double cpu_start_ = 0.0;           // of this round
  double cpu_earlier_rounds_ = 0.0;  // searching before this round
  std::chrono::steady_clock::time_point last_progress_{};
};

}  // namespace graspless::planner::gmrrt
