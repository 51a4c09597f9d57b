#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <limits>
#include <vector>

#include "graspless/model/pose.hpp"

namespace graspless::planner {

// The search tree's nearest-neighbour query over object poses, in the weighted pose distance.
//
// A linear scan: the tie rule (every pose within 1e-12 of the nearest, for a random pick among
// them) needs every pose looked at. Most are ruled out by their planar distance alone, read from
// a contiguous copy of the poses (the tree's nodes are large), before the full distance with its
// wrapped angle is computed. The margin on that test (relative 1e-9, far above rounding) keeps
// the answer that of the full scan, which a test checks.
class NearestPoses {
 public:
  explicit NearestPoses(const Eigen::Vector3d& weights);

  void add(const Pose& pose);
  std::size_t size() const { return poses_.size(); }

  // `ties` gets the indices, in increasing order, of the poses accepted by `usable(index)` whose
  // distance to `target` is within 1e-12 of the nearest seen before them (the first pose more
  // than 1e-12 nearer starts the list again). Empty when `usable` accepts none.
  template <class Usable>
  void nearest(const Pose& target, Usable usable, std::vector<int>& ties) const;

 private:
  Eigen::Vector3d weights_;
  double root_wx_;
  double root_wy_;
  std::vector<Pose> poses_;
};

template <class Usable>
void NearestPoses::nearest(const Pose& target, Usable usable, std::vector<int>& ties) const {
  ties.clear();
  double best = std::numeric_limits<double>::infinity();
  double planar_cutoff = best;  // squared planar distance past which a pose cannot tie the best
  for (int i = 0; i < static_cast<int>(poses_.size()); ++i) {
    const auto at = static_cast<std::size_t>(i);
    const double ex = (target.x - poses_[at].x) * root_wx_;
    const double ey = (target.y - poses_[at].y) * root_wy_;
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

}  // namespace graspless::planner
