#include "graspless/planner/path_simplifier.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

namespace graspless::planner {
namespace {

// Lengths within this are equal: a shortcut along a straight stretch of the path gains nothing.
constexpr double kLengthTolerance = 1e-9;
// A shortcut's ends are drawn at least this many waypoints apart when the path allows it.
constexpr int kMinRange = 4;
// A shortcut that keeps the regrasps must save this share of its own length: checking it costs
// a step check per Delta, and nearly straight stretches are not worth that.
constexpr double kMinGain = 0.01;

using Fingers = std::vector<FingerLocation>;

// One Delta-step of a move: the pose it reaches and the fingers, controls and z of the step.
struct Stride {
  Pose pose;
  Fingers fingers;
  std::vector<FingerControl> controls;
  std::optional<double> z;  // unset: computed from `step` if the stride stays in the path
  Eigen::Vector3d step = Eigen::Vector3d::Zero();
  // What the step check found beside z (the determinate-forces rule), carried into the plan.
  std::vector<std::optional<std::array<double, 2>>> force_ranges;
  std::optional<double> force_margin;
};

// The stride's fingers, with their force ranges when `with_ranges` (a move's, not a rest's).
std::vector<PlannedFinger> planned(const Stride& stride, bool with_ranges) {
  std::vector<PlannedFinger> fingers;
  for (std::size_t i = 0; i < stride.fingers.size(); ++i) {
    fingers.push_back({stride.fingers[i], stride.controls[i],
                       with_ranges ? stride.force_ranges[i] : std::nullopt});
  }
  return fingers;
}

Stride stride_of(const Waypoint& move, const Eigen::Vector3d& step = Eigen::Vector3d::Zero()) {
  Stride stride{move.pose, locations_of(move), controls_of(move), move.z, step,
                {},        move.force_margin};
  for (const PlannedFinger& finger : move.fingers)
    stride.force_ranges.push_back(finger.force_range);
  return stride;
}

Stride stride_of(const MoveStep& step, const Eigen::Vector3d& move_step, const Fingers& fingers) {
  return stride_of(move_waypoint(fingers, step), move_step);
}

// The simplifier, like the search, needs only whether each step reaches z_min; the z of the
// steps that stay in the path is computed at the end (waypoints()).
constexpr mechanics::StepZ kCheckZ = mechanics::StepZ::kAtLeastZMin;

// Same modes, and commands within `tolerance` of each other.
bool same_controls(std::span<const FingerControl> a, std::span<const FingerControl> b,
                   double tolerance) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].mode != b[i].mode) return false;
    if (a[i].mode == ControlMode::kForce &&
        std::abs(a[i].normal_force - b[i].normal_force) > tolerance) {
      return false;
    }
  }
  return true;
}

// The path as the start pose and its steps; a regrasp is wherever the fingers of two consecutive
// steps differ. Vertex k is the start (k = 0) or the pose step k reaches; strides[k] leaves
// vertex k.
class Simplifier {
 public:
  Simplifier(std::span<const Waypoint> path, std::span<const Eigen::Vector3d> move_steps,
             MoveChecker& mover, const CollisionChecker& collision, Random& random,
             const PlannerParams& params, const SimplifyOptions& options)
      : mover_(mover),
        collision_(collision),
        random_(random),
        weights_(params.weights),
        step_(params.step),
        options_(options),
        start_(path.front().pose),
        first_checks_(mover.step_checks()) {
    for (std::size_t i = 0; i < path.size(); ++i) {
      if (path[i].action != WaypointAction::kMove) continue;
      if (!path[i].z && move_steps.size() != path.size()) {
        throw std::invalid_argument("simplify_path: move waypoint " + std::to_string(i) +
                                    " has no z and no step vector to compute it from");
      }
      strides_.push_back(stride_of(path[i], path[i].z ? Eigen::Vector3d::Zero() : move_steps[i]));
    }
    const double searched = length_between(0, vertex_count() - 1);
    budget_ =
        static_cast<std::int64_t>(options.step_budget * std::max(1.0, std::ceil(searched / step_)));
  }

  std::vector<Waypoint> run(SimplifyReport& report);

 private:
  int vertex_count() const { return static_cast<int>(strides_.size()) + 1; }
  const Pose& vertex(int k) const {
    return k == 0 ? start_ : strides_[static_cast<std::size_t>(k - 1)].pose;
  }
  const Fingers& leaving(int k) const { return strides_[static_cast<std::size_t>(k)].fingers; }
  bool regrasp_at(int k) const {
    return k >= 1 && k < vertex_count() - 1 && leaving(k) != leaving(k - 1);
  }
  int regrasps_between(int first, int last) const;
  double length_between(int first, int last) const;
  bool close_commands(std::span<const FingerControl> a, std::span<const FingerControl> b) const {
    return same_controls(a, b, options_.command_tolerance);
  }
  bool within_budget() const { return mover_.step_checks() - first_checks_ <= budget_; }
  bool improves(int regrasps, double length) const;
  bool known_free(int k, const Fingers& fingers) const;
  std::optional<std::vector<Stride>> checked_move(const Pose& from, const Pose& to,
                                                  const Fingers& fingers,
                                                  std::vector<FingerControl> previous);
  std::vector<FingerControl> controls_before(int k, const Fingers& fingers) const;
  int regrasps_with(int first, int last, const Fingers& fingers) const;
  std::optional<int> reconcile(int last, const Fingers& fingers, std::vector<Stride>& replacement);
  void splice(int first, int last, std::vector<Stride> replacement);
  bool step_alone(const Pose& from, const Pose& to, const Fingers& fingers);
  bool spot_check_move(const Pose& from, const Pose& to, const Fingers& fingers);
  bool spot_check_carry(int first, int last, const Fingers& fingers);
  bool try_shortcut(int first, int last, const Fingers& fingers);
  bool try_carry(int first, int last, const Fingers& fingers);
  bool remove_regrasp(int k);
  void remove_regrasps();
  bool random_shortcut();
  void straight_through();
  std::vector<Waypoint> waypoints();

  MoveChecker& mover_;
  const CollisionChecker& collision_;
  Random& random_;
  Eigen::Vector3d weights_;
  double step_ = 0.0;  // Delta
  SimplifyOptions options_;
  Pose start_;
  std::vector<Stride> strides_;
  std::int64_t first_checks_ = 0;
  std::int64_t budget_ = 0;
  int regrasps_ = 0;
  double length_ = 0.0;
  SimplifyReport report_;
};

// Regrasps at vertices first..last (those inside the path only).
int Simplifier::regrasps_between(int first, int last) const {
  int count = 0;
  for (int k = std::max(first, 1); k <= last; ++k) count += regrasp_at(k) ? 1 : 0;
  return count;
}

double Simplifier::length_between(int first, int last) const {
  double length = 0.0;
  for (int k = first; k < last; ++k) length += pose_distance(weights_, vertex(k), vertex(k + 1));
  return length;
}

bool Simplifier::improves(int regrasps, double length) const {
  if (regrasps > regrasps_ || length > length_ + kLengthTolerance) return false;
  return regrasps < regrasps_ || length < length_ - kLengthTolerance;
}

// Whether the fingers are already known to be usable at vertex k: they leave it or reach it.
bool Simplifier::known_free(int k, const Fingers& fingers) const {
  return (k < vertex_count() - 1 && leaving(k) == fingers) || (k > 0 && leaving(k - 1) == fingers);
}

// Controls in force before a move that leaves vertex k with these fingers: those of the step that
// reached it with the same fingers, none after a regrasp.
std::vector<FingerControl> Simplifier::controls_before(int k, const Fingers& fingers) const {
  if (k > 0 && leaving(k - 1) == fingers) {
    return strides_[static_cast<std::size_t>(k - 1)].controls;
  }
  return {};
}

// Regrasps of the path if the steps from vertex first to vertex last used `fingers`.
int Simplifier::regrasps_with(int first, int last, const Fingers& fingers) const {
  const int n = vertex_count() - 1;  // steps
  int count = regrasps_between(1, first - 1) + regrasps_between(last + 1, n - 1);
  if (first > 0 && leaving(first - 1) != fingers) ++count;
  if (last < n && leaving(last) != fingers) ++count;
  return count;
}

std::optional<std::vector<Stride>> Simplifier::checked_move(const Pose& from, const Pose& to,
                                                            const Fingers& fingers,
                                                            std::vector<FingerControl> previous) {
  MoveResult move = mover_.check(from, to, fingers, previous, kCheckZ);
  if (move.stop != MoveStop::kReached || move.steps.empty()) return std::nullopt;
  std::vector<Stride> strides;
  for (const MoveStep& step : move.steps) strides.push_back(stride_of(step, move.step, fingers));
  return strides;
}

// The steps after a replacement that ends at vertex `last` with the same fingers were checked
// from other controls; when the commands would jump there by more than the tolerance, checks
// them again from the replacement's (appending them to it) until the controls they started from
// are close again, so that commands stay as smooth as the search keeps them. Returns how many of
// the old steps the appended ones replace.
std::optional<int> Simplifier::reconcile(int last, const Fingers& fingers,
                                         std::vector<Stride>& replacement) {
  const int steps = vertex_count() - 1;
  int k = last;
  for (; k < steps && leaving(k) == fingers; ++k) {
    const std::vector<FingerControl>& previous = replacement.back().controls;
    if (close_commands(previous, strides_[static_cast<std::size_t>(k - 1)].controls)) break;
    auto step = checked_move(vertex(k), vertex(k + 1), fingers, previous);
    if (!step) return std::nullopt;
    std::move(step->begin(), step->end(), std::back_inserter(replacement));
  }
  return k - last;
}

// Replaces the steps from vertex first to vertex last.
void Simplifier::splice(int first, int last, std::vector<Stride> replacement) {
  strides_.erase(strides_.begin() + first, strides_.begin() + last);
  strides_.insert(strides_.begin() + first, std::make_move_iterator(replacement.begin()),
                  std::make_move_iterator(replacement.end()));
  regrasps_ = regrasps_between(1, vertex_count() - 2);
  length_ = length_between(0, vertex_count() - 1);
}

// One step checked on its own, free to choose any controls: when it fails, no sequence of
// steps through it can pass.
bool Simplifier::step_alone(const Pose& from, const Pose& to, const Fingers& fingers) {
  return mover_.check(from, to, fingers, {}, kCheckZ).stop == MoveStop::kReached;
}

// Most shortcuts fail; a few steps spread over the move (its end first, then its middle and
// quarters) find that out at a fraction of the cost of checking the steps in order.
bool Simplifier::spot_check_move(const Pose& from, const Pose& to, const Fingers& fingers) {
  const double distance = pose_distance(weights_, from, to);
  const int n = static_cast<int>(std::ceil(distance / step_ - 1e-12));
  if (n < 4) return true;
  const Eigen::Vector3d step = pose_difference(from, to) / n;
  for (const int k : {n, (n + 1) / 2, (n + 3) / 4, (3 * n + 3) / 4}) {
    const Pose before = pose_plus(from, step * (k - 1));
    const Pose after = k == n ? to : pose_plus(from, step * k);
    if (!step_alone(before, after, fingers)) return false;
  }
  return true;
}

bool Simplifier::spot_check_carry(int first, int last, const Fingers& fingers) {
  if (last - first < 4) return true;
  for (const int k : {last - 1, (first + last) / 2}) {
    if (!step_alone(vertex(k), vertex(k + 1), fingers)) return false;
  }
  return true;
}

// A straight move from vertex first to vertex last with one finger set.
bool Simplifier::try_shortcut(int first, int last, const Fingers& fingers) {
  const double direct = pose_distance(weights_, vertex(first), vertex(last));
  const double gain = length_between(first, last) - direct;
  const int regrasps = regrasps_with(first, last, fingers);
  if (!improves(regrasps, length_ - gain)) return false;
  if (regrasps == regrasps_ && gain < kMinGain * direct) return false;
  if (!known_free(first, fingers) && !collision_.fingers_free(vertex(first), fingers)) {
    return false;
  }
  if (!spot_check_move(vertex(first), vertex(last), fingers)) return false;
  auto move = checked_move(vertex(first), vertex(last), fingers, controls_before(first, fingers));
  if (!move) return false;
  const auto reconciled = reconcile(last, fingers, *move);
  if (!reconciled) return false;
  splice(first, last + *reconciled, std::move(*move));
  ++report_.shortcuts;
  return true;
}

// The steps from vertex first to vertex last along the same poses, with other fingers.
bool Simplifier::try_carry(int first, int last, const Fingers& fingers) {
  if (!improves(regrasps_with(first, last, fingers), length_)) return false;
  if (!known_free(first, fingers) && !collision_.fingers_free(vertex(first), fingers)) {
    return false;
  }
  if (!spot_check_carry(first, last, fingers)) return false;
  std::vector<Stride> carried;
  std::vector<FingerControl> previous = controls_before(first, fingers);
  for (int k = first; k < last; ++k) {
    auto step = checked_move(vertex(k), vertex(k + 1), fingers, previous);
    if (!step) return false;
    previous = step->back().controls;
    std::move(step->begin(), step->end(), std::back_inserter(carried));
  }
  const auto reconciled = reconcile(last, fingers, carried);
  if (!reconciled) return false;
  splice(first, last + *reconciled, std::move(carried));
  ++report_.regrasps_removed;
  return true;
}

// The regrasp at vertex k goes when the fingers before it can carry the moves after it up to the
// next regrasp, or the fingers after it the moves before it back to the previous one.
bool Simplifier::remove_regrasp(int k) {
  int first = k - 1;
  while (first > 0 && !regrasp_at(first)) --first;
  int last = k + 1;
  while (last < vertex_count() - 1 && !regrasp_at(last)) ++last;
  const Fingers before = leaving(k - 1);
  const Fingers after = leaving(k);
  return try_carry(k, last, before) || try_carry(first, k, after);
}

void Simplifier::remove_regrasps() {
  for (int k = 1; k < vertex_count() - 1 && within_budget();) {
    if (!regrasp_at(k) || !remove_regrasp(k)) ++k;
  }
}

// One draw: two vertices and the finger set leaving the first or reaching the second.
bool Simplifier::random_shortcut() {
  const int n = vertex_count();
  const auto range = std::max(kMinRange, static_cast<int>(options_.range_ratio * n));
  const int a = static_cast<int>(random_.below(static_cast<std::uint64_t>(n)));
  const int low = std::max(0, a - range);
  const int high = std::min(n - 1, a + range);
  const int b = low + static_cast<int>(random_.below(static_cast<std::uint64_t>(high - low + 1)));
  const int first = std::min(a, b);
  const int last = std::max(a, b);
  if (last - first < 2) return false;
  Fingers sets[2] = {leaving(first), leaving(last - 1)};
  if (random_.chance(0.5)) std::swap(sets[0], sets[1]);
  if (try_shortcut(first, last, sets[0])) return true;
  return sets[1] != sets[0] && within_budget() && try_shortcut(first, last, sets[1]);
}

std::vector<Waypoint> Simplifier::waypoints() {
  for (std::size_t k = 0; k < strides_.size(); ++k) {
    Stride& stride = strides_[k];
    if (!stride.z) {
      stride.z =
          mover_.exact_z(vertex(static_cast<int>(k)), stride.step, stride.fingers, stride.controls);
    }
  }
  std::vector<Waypoint> path;
  path.push_back({WaypointAction::kStart, start_, planned(strides_.front(), false), std::nullopt});
  for (std::size_t k = 0; k < strides_.size(); ++k) {
    if (k > 0 && strides_[k].fingers != strides_[k - 1].fingers) {
      path.push_back({WaypointAction::kRegrasp, strides_[k - 1].pose, planned(strides_[k], false),
                      std::nullopt});
    }
    path.push_back({WaypointAction::kMove, strides_[k].pose, planned(strides_[k], true),
                    strides_[k].z, strides_[k].force_margin});
  }
  return path;
}

// The whole path as one move, with each of its finger sets: when one carries it, nothing is left
// to shorten.
void Simplifier::straight_through() {
  std::vector<Fingers> sets;
  for (const Stride& stride : strides_) {
    if (std::find(sets.begin(), sets.end(), stride.fingers) == sets.end()) {
      sets.push_back(stride.fingers);
    }
  }
  for (const Fingers& fingers : sets) {
    if (!within_budget() || vertex_count() < 3) return;
    if (try_shortcut(0, vertex_count() - 1, fingers)) return;
  }
}

std::vector<Waypoint> Simplifier::run(SimplifyReport& report) {
  regrasps_ = regrasps_between(1, vertex_count() - 2);
  length_ = length_between(0, vertex_count() - 1);
  straight_through();
  remove_regrasps();
  int failures = 0;
  for (int attempt = 0; attempt < options_.max_attempts && failures < options_.max_failures &&
                        within_budget() && vertex_count() > 2;
       ++attempt) {
    failures = random_shortcut() ? 0 : failures + 1;
  }
  remove_regrasps();
  report_.step_checks = mover_.step_checks() - first_checks_;
  report = report_;
  return waypoints();
}

}  // namespace

std::vector<Waypoint> simplify_path(std::span<const Waypoint> path, MoveChecker& mover,
                                    const CollisionChecker& collision, Random& random,
                                    const PlannerParams& params, const SimplifyOptions& options,
                                    SimplifyReport* report,
                                    std::span<const Eigen::Vector3d> move_steps) {
  SimplifyReport ignored;
  SimplifyReport& out = report != nullptr ? *report : ignored;
  const bool has_moves = std::any_of(path.begin(), path.end(), [](const Waypoint& waypoint) {
    return waypoint.action == WaypointAction::kMove;
  });
  if (path.empty() || path.front().action != WaypointAction::kStart || !has_moves) {
    out = {};
    return {path.begin(), path.end()};
  }
  Simplifier simplifier(path, move_steps, mover, collision, random, params, options);
  return simplifier.run(out);
}

}  // namespace graspless::planner
