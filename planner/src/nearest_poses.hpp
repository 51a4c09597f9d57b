#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

#include "graspless/model/pose.hpp"

// nanoflann copies trees whose bounding box is filled only when built, which GCC's optimiser
// reports as maybe uninitialised where the copies are inlined; the box is never read unbuilt.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <nanoflann.hpp>
#pragma GCC diagnostic pop
#else
#include <nanoflann.hpp>
#endif

namespace graspless::planner {

// The search tree's nearest-neighbour query over object poses, in the weighted pose distance.
//
// The answer is defined by a linear scan: every usable pose's distance, in index order, and the
// poses within 1e-12 of the nearest seen before them (the tie rule, for a random pick among
// them). Small sets are scanned so. Large ones are searched in a k-d tree (nanoflann) over the
// poses scaled by the square roots of the weights, where the weighted distance is Euclidean: the
// wrapped heading is the nearest of the target's three images a full turn apart. Poses join the
// tree in batches (one at a time, its rebuilds would cost more than the scan saves); the latest
// are scanned in the scaled coordinates alongside it. The search finds every pose within 1e-9
// times (1 + the coordinates' magnitude) of the nearest, far above the two distances' rounding
// differences, and those are measured with pose_distance itself. When they are one distance, exact
// ties or a single pose, that is the scan's answer; anything else near a tie is left to the scan.
// Without the tree every query cost the search tree's size: the longest plans spent a sixth of
// their time here.
//
// A query keeps the index up and uses scratch space: one object serves one thread.
class NearestPoses {
 public:
  // `index_from`: the number of poses from which the k-d tree is searched (the tests and the
  // benchmark move it to compare the two ways).
  explicit NearestPoses(const Eigen::Vector3d& weights, std::size_t index_from = kIndexFrom);

  void add(const Pose& pose);
  std::size_t size() const { return poses_.size(); }

  // `ties` gets the indices, in increasing order, of the poses accepted by `usable(index)` whose
  // distance to `target` is within 1e-12 of the nearest seen before them (the first pose more
  // than 1e-12 nearer starts the list again). Empty when `usable` accepts none.
  template <class Usable>
  void nearest(const Pose& target, Usable usable, std::vector<int>& ties) const;

  // Queries answered by the k-d tree's search (with the newest poses beside it), the others by
  // the scan.
  std::int64_t indexed_queries() const { return indexed_queries_; }

  // From this many poses on, the k-d tree is searched. Grown from none with a query per pose, the
  // two cost the same between 256 and 1,024 poses (bench/nearest_poses_benchmarks.cpp); by
  // 4,096 the tree is 2.4 times cheaper. Poses join it kBatch at a time.
  static constexpr std::size_t kIndexFrom = 1024;
  static constexpr std::size_t kBatch = 128;

 private:
  // The poses scaled so that the weighted distance is Euclidean, headings wrapped into
  // (-pi, pi]: nanoflann's view of them.
  struct ScaledPoses {
    std::vector<std::array<double, 3>> points;
    std::size_t kdtree_get_point_count() const { return points.size(); }
    double kdtree_get_pt(std::uint32_t index, std::size_t dimension) const {
      return points[index][dimension];
    }
    template <class Box>
    bool kdtree_get_bbox(Box& /*box*/) const {
      return false;
    }
  };
  using Tree =
      nanoflann::KDTreeSingleIndexDynamicAdaptor<nanoflann::L2_Simple_Adaptor<double, ScaledPoses>,
                                                 ScaledPoses, 3, std::uint32_t>;
  // Held apart so that the tree's reference to its points survives a move of this object.
  // `scaled` has every pose; the tree the first `indexed`.
  struct Index {
    ScaledPoses scaled;
    std::unique_ptr<Tree> tree;
    std::size_t indexed = 0;
  };

  // nanoflann's result set: every usable pose whose scaled squared distance is within the
  // slack of the nearest found so far (the reach shrinks as nearer poses are found).
  template <class Usable>
  class WithinReach {
   public:
    using DistanceType = double;
    using IndexType = std::uint32_t;
    WithinReach(Usable& usable, double slack, std::vector<std::uint32_t>& found)
        : usable_(&usable), slack_(slack), found_(&found) {}
    bool full() const { return true; }
    double worstDist() const { return reach_squared_; }
    bool addPoint(double distance_squared, std::uint32_t index) {
      if (!(*usable_)(static_cast<int>(index))) return true;
      found_->push_back(index);
      if (distance_squared < nearest_squared_) {
        nearest_squared_ = distance_squared;
        const double reach = std::sqrt(distance_squared) + slack_;
        reach_squared_ = reach * reach;
      }
      return true;
    }
    double reach() const { return std::sqrt(reach_squared_); }

   private:
    Usable* usable_;
    double slack_;
    std::vector<std::uint32_t>* found_;
    double nearest_squared_ = std::numeric_limits<double>::infinity();
    double reach_squared_ = std::numeric_limits<double>::infinity();
  };

  std::array<double, 3> scaled(const Pose& pose) const;
  template <class Usable>
  void scan(const Pose& target, Usable& usable, std::vector<int>& ties) const;
  // False when the poses near the nearest are not one distance: then the scan decides.
  template <class Usable>
  bool search_tree(const Pose& target, Usable& usable, std::vector<int>& ties) const;
  void grow_tree() const;

  Eigen::Vector3d weights_;
  std::size_t index_from_;
  std::array<double, 3> roots_;  // the weights' square roots
  double turn_;                  // a full turn of heading, scaled
  double coordinate_scale_ = 0.0;
  std::vector<Pose> poses_;
  std::unique_ptr<Index> index_;
  mutable std::vector<std::uint32_t> found_;     // search_tree's scratch: the poses near
  mutable std::vector<double> found_distances_;  // and their distances
  mutable std::int64_t indexed_queries_ = 0;
};

template <class Usable>
void NearestPoses::nearest(const Pose& target, Usable usable, std::vector<int>& ties) const {
  if (poses_.size() >= index_from_) {
    grow_tree();
    if (search_tree(target, usable, ties)) {
      ++indexed_queries_;
      return;
    }
  }
  scan(target, usable, ties);
}

// Most poses are ruled out by their planar distance alone, read from a contiguous copy of the
// poses (the tree's nodes are large), before the full distance with its wrapped angle is
// computed. The margin on that test (relative 1e-9, far above rounding) keeps the answer that
// of the full scan.
template <class Usable>
void NearestPoses::scan(const Pose& target, Usable& usable, std::vector<int>& ties) const {
  ties.clear();
  double best = std::numeric_limits<double>::infinity();
  double planar_cutoff = best;  // squared planar distance past which a pose cannot tie the best
  for (int i = 0; i < static_cast<int>(poses_.size()); ++i) {
    const auto at = static_cast<std::size_t>(i);
    const double ex = (target.x - poses_[at].x) * roots_[0];
    const double ey = (target.y - poses_[at].y) * roots_[1];
    if (ex * ex + ey * ey > planar_cutoff || !usable(i)) continue;
    const double d = pose_distance(weights_, poses_[at], target);
    if (d < best - 1e-12) {
      best = d;
      ties.assign(1, i);
      planar_cutoff = (best + 1e-12) * (best + 1e-12) * (1.0 + 1e-9);
    } else if (d <= best + 1e-12) {
      ties.push_back(i);
    }
  }
}

// Why one distance is the scan's answer: every other usable pose is more than 1e-10 farther
// than the nearest d. The scan's first pose at d is then more than 1e-12 nearer than any
// before it and starts the list; the poses at d after it join it, and no other pose does.
template <class Usable>
bool NearestPoses::search_tree(const Pose& target, Usable& usable, std::vector<int>& ties) const {
  constexpr double kSeparation = 1e-10;
  std::array<double, 3> query = scaled(target);
  const double slack =
      1e-9 * (1.0 + std::max(coordinate_scale_,
                             std::abs(query[0]) + std::abs(query[1]) + std::abs(query[2])));
  found_.clear();
  WithinReach<Usable> within(usable, slack, found_);
  const double heading = query[2];
  const double half_turn = 0.5 * turn_;
  const std::vector<std::array<double, 3>>& points = index_->scaled.points;
  for (std::size_t i = index_->indexed; i < points.size(); ++i) {
    const double ex = query[0] - points[i][0];
    const double ey = query[1] - points[i][1];
    double eh = std::abs(heading - points[i][2]);
    if (eh > half_turn) eh = turn_ - eh;
    const double squared = ex * ex + ey * ey + eh * eh;
    if (squared < within.worstDist()) within.addPoint(squared, static_cast<std::uint32_t>(i));
  }
  if (index_->indexed > 0) {
    const nanoflann::SearchParams params(0, 0.0F, false);
    index_->tree->findNeighbors(within, query.data(), params);
    // The images a turn away matter only when the reach crosses the heading's wrap (with no
    // heading weight there is none).
    if (turn_ > 0.0 && heading + half_turn < within.reach()) {  // from near -pi, those near +pi
      query[2] = heading + turn_;
      index_->tree->findNeighbors(within, query.data(), params);
    }
    if (turn_ > 0.0 && half_turn - heading < within.reach()) {
      query[2] = heading - turn_;
      index_->tree->findNeighbors(within, query.data(), params);
    }
  }
  ties.clear();
  // No pose is usable. (Or every usable pose is infinitely far, where the scan would list them
  // all: the planner's poses are finite.)
  if (found_.empty()) return true;
  std::sort(found_.begin(), found_.end());
  found_.erase(std::unique(found_.begin(), found_.end()), found_.end());
  found_distances_.clear();
  for (const std::uint32_t i : found_) {
    found_distances_.push_back(pose_distance(weights_, poses_[i], target));
  }
  const double nearest = *std::min_element(found_distances_.begin(), found_distances_.end());
  for (std::size_t k = 0; k < found_.size(); ++k) {
    if (found_distances_[k] == nearest) {
      ties.push_back(static_cast<int>(found_[k]));
    } else if (found_distances_[k] <= nearest + kSeparation) {
      return false;
    }
  }
  return true;
}

}  // namespace graspless::planner
