// GMRRT's sampling: random object poses, and finger sets for regrasps (uniform, pinching, or the
// most stable of a few).
#include <algorithm>
#include <cmath>

#include "gmrrt_search.hpp"

namespace graspless::planner::gmrrt {

Pose Gmrrt::random_state() {
  ++samples_;
  if (random_.chance(fast_ ? kFastGoalBias : params_.goal_bias)) return scene_.goal;
  for (int draw = 0; draw < kStateDraws; ++draw) {
    const Pose pose{random_.uniform(0.0, scene_.field.x()), random_.uniform(0.0, scene_.field.y()),
                    random_.uniform(-kPi, kPi)};
    if (collision_.object_free(pose)) return pose;
  }
  return scene_.goal;  // a field almost filled by obstacles; the goal is free by validation
}

std::vector<FingerLocation> Gmrrt::draw_uniform_fingers() {
  // `count` distinct candidates, uniformly: redraw duplicates (count is tiny, the set is not).
  const auto& all = candidates_.all();
  const auto count = static_cast<std::size_t>(scene_.fingers.count);
  std::vector<std::size_t> chosen;
  while (chosen.size() < count) {
    const std::size_t index = random_.below(all.size());
    if (std::find(chosen.begin(), chosen.end(), index) == chosen.end()) chosen.push_back(index);
  }
  std::vector<FingerLocation> fingers;
  for (std::size_t index : chosen) fingers.push_back(all[index]);
  return fingers;
}

// The paper's proposal for less variance: opposed locations that pinch. The first finger is a
// random side-face candidate, the second the candidate on the opposite face most directly across
// from it; any further fingers are uniform.
std::vector<FingerLocation> Gmrrt::draw_pinch_fingers() {
  std::vector<FingerLocation> fingers = draw_uniform_fingers();
  const FingerLocation first = fingers.front();
  const int opposite = opposite_face_[static_cast<std::size_t>(first.face)];
  if (opposite < 0 || fingers.size() < 2) return fingers;
  const Eigen::Vector3d normal = body_.face(first.face).normal;
  const Eigen::Vector3d point = body_.location_point(first);
  double best_offset = std::numeric_limits<double>::infinity();
  for (const FingerLocation& candidate : candidates_.on_face(opposite)) {
    const Eigen::Vector3d across = body_.location_point(candidate) - point;
    const double offset = (across - across.dot(normal) * normal).norm();
    if (offset < best_offset) {
      best_offset = offset;
      fingers[1] = candidate;
    }
  }
  for (std::size_t i = 2; i < fingers.size(); ++i) {
    if (fingers[i] == fingers[1]) fingers[i] = first;  // keep the set distinct
  }
  return fingers;
}

std::optional<std::vector<FingerLocation>> Gmrrt::random_fingers(
    const Pose& pose, std::span<const FingerLocation> avoid) {
  if (candidates_.all().size() < static_cast<std::size_t>(scene_.fingers.count)) {
    return std::nullopt;
  }
  for (int draw = 0; draw < kFingerDraws; ++draw) {
    const bool pinch = fast_ && random_.chance(kFastPinchProbability);
    std::vector<FingerLocation> fingers = pinch ? draw_pinch_fingers() : draw_uniform_fingers();
    bool distinct = true;
    for (std::size_t i = 0; i < fingers.size(); ++i) {
      distinct = distinct && std::find(fingers.begin() + static_cast<std::ptrdiff_t>(i) + 1,
                                       fingers.end(), fingers[i]) == fingers.end();
    }
    const bool same = std::equal(fingers.begin(), fingers.end(), avoid.begin(), avoid.end());
    if (distinct && !same && collision_.fingers_free(pose, fingers)) return fingers;
  }
  return std::nullopt;
}

// Fast profile: of a few drawn finger sets, the one whose first step towards the target is the
// most stable.
std::optional<std::vector<FingerLocation>> Gmrrt::best_regrasp_fingers(int near,
                                                                       const Pose& target) {
  const Node& from = tree_[static_cast<std::size_t>(near)];
  std::optional<std::vector<FingerLocation>> best;
  double best_z = -std::numeric_limits<double>::infinity();
  for (int k = 0; k < kFastRegraspCandidates; ++k) {
    auto fingers = random_fingers(from.pose, from.fingers);
    if (!fingers) continue;
    const Eigen::Vector3d direction = pose_difference(from.pose, target);
    const double z =
        direction.norm() == 0.0 ? 0.0 : stability_.evaluate_auto(from.pose, direction, *fingers).z;
    if (z > best_z) {
      best_z = z;
      best = std::move(fingers);
    }
  }
  return best;
}

}  // namespace graspless::planner::gmrrt
