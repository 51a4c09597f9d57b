#include "command_search.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace graspless::mechanics {
namespace {

// Kelley's method ends in a few evaluations on these problems; running out means trouble.
constexpr int kMaxEvaluations = 60;
// Bound and best point this close (relative) are the optimum: far below the 1e-6 agreement
// with the reference, far above the simplex tolerances.
constexpr double kGapTolerance = 1e-8;
// closest() aims this far (relative) above z_min so rounding cannot drop the answer below it.
constexpr double kClosestMargin = 1e-9;
// Corners whose z is this close (relative) to the smallest also contribute a cut.
constexpr double kBindingBand = 1e-6;

double scale_of(double z) { return std::max(1.0, std::abs(z)); }

}  // namespace

void CommandSearch::start_search(std::span<const ControlMode> modes,
                                 std::span<const double> ceilings) {
  assert(ceilings.empty() || ceilings.size() == modes.size());
  modes_.assign(modes.begin(), modes.end());
  force_fingers_.clear();
  ceiling_.clear();
  for (std::size_t i = 0; i < modes.size(); ++i) {
    if (modes[i] != ControlMode::kForce) continue;
    force_fingers_.push_back(static_cast<int>(i));
    ceiling_.push_back(ceilings.empty() ? max_normal_force_
                                        : std::clamp(ceilings[i], 0.0, max_normal_force_));
  }
  cuts_.clear();
  for (auto& points : solved_at_) points.clear();
  lower_.assign(force_fingers_.size(), 0.0);
  upper_ = ceiling_;
}

// With one force finger, the commands with an undisturbed equilibrium are an interval that two
// small LPs find exactly; searching only inside it spares Kelley's walk in from infeasible ends
// (phase-1 cuts move like Newton steps on the infeasibility, several evaluations). The start
// point moves into the interval.
CornerSolver::CommandRange::Outcome CommandSearch::narrow_to_equilibrium_range(
    CornerSolver& corners, std::vector<double>& point) {
  using Outcome = CornerSolver::CommandRange::Outcome;
  if (force_fingers_.size() != 1) return Outcome::kRange;
  commands_ = full_commands(point);
  corners.set_controls(modes_, commands_);
  const CornerSolver::CommandRange range = corners.command_range(force_fingers_[0]);
  if (range.outcome != Outcome::kRange) return range.outcome;
  if (range.lo > ceiling_[0]) return Outcome::kEmpty;
  lower_[0] = std::max(0.0, range.lo);
  upper_[0] = std::min(ceiling_[0], std::max(lower_[0], range.hi));
  point[0] = std::clamp(point[0], lower_[0], upper_[0]);
  return Outcome::kRange;
}

std::vector<double> CommandSearch::full_commands(std::span<const double> point) const {
  std::vector<double> commands(modes_.size(), 0.0);
  for (std::size_t f = 0; f < force_fingers_.size(); ++f) {
    commands[static_cast<std::size_t>(force_fingers_[f])] = point[f];
  }
  return commands;
}

std::vector<double> CommandSearch::force_commands(std::span<const double> commands) const {
  std::vector<double> point;
  for (std::size_t f = 0; f < force_fingers_.size(); ++f) {
    const double command = commands[static_cast<std::size_t>(force_fingers_[f])];
    point.push_back(std::clamp(command, 0.0, ceiling_[f]));
  }
  return point;
}

const CornerEvaluation& CommandSearch::evaluate(CornerSolver& corners,
                                                std::span<const double> point, double stop_below) {
  commands_ = full_commands(point);
  corners.set_controls(modes_, commands_);
  ++evaluations_;
  const CornerEvaluation& evaluation = corners.evaluate(stop_below, chord_lower_bounds(point));
  remember_corners(evaluation, point);
  return evaluation;
}

void CommandSearch::remember_corners(const CornerEvaluation& evaluation,
                                     std::span<const double> point) {
  if (force_fingers_.size() != 1 || evaluation.outcome != CornerEvaluation::Outcome::kSolved)
    return;
  for (std::size_t k = 0; k < evaluation.corners.size(); ++k) {
    solved_at_[static_cast<std::size_t>(evaluation.corners[k])].emplace_back(
        point[0], evaluation.corner_z[k]);
  }
}

// With one force finger each z_k is concave in N, so between two commands it was solved at it
// lies above the chord. Elsewhere nothing is known (-inf).
std::span<const double> CommandSearch::chord_lower_bounds(std::span<const double> point) {
  if (force_fingers_.size() != 1) return {};
  const double n = point[0];
  constexpr double kUnknown = -DenseSimplex::kInfinity;
  for (std::size_t k = 0; k < solved_at_.size(); ++k) {
    std::pair<double, double> left{kUnknown, 0.0};
    std::pair<double, double> right{DenseSimplex::kInfinity, 0.0};
    for (const auto& solved : solved_at_[k]) {
      if (solved.first <= n && solved.first > left.first) left = solved;
      if (solved.first >= n && solved.first < right.first) right = solved;
    }
    double bound = kUnknown;
    if (std::isfinite(left.first) && std::isfinite(right.first)) {
      const double span = right.first - left.first;
      bound = span > 0.0 ? left.second + (right.second - left.second) * (n - left.first) / span
                         : std::min(left.second, right.second);
    }
    lower_bounds_[k] = bound;
  }
  return lower_bounds_;
}

// Cuts from one evaluation at `point`: the phase-1 cut when it has no equilibrium, else one cut
// per solved corner whose z is at most `below`.
void CommandSearch::add_cuts(const CornerEvaluation& evaluation, std::span<const double> point,
                             double below) {
  const std::size_t fingers = modes_.size();
  if (evaluation.outcome == CornerEvaluation::Outcome::kInfeasible) {
    Cut cut{0.0, {}, -evaluation.infeasibility};
    for (std::size_t f = 0; f < force_fingers_.size(); ++f) {
      const double slope =
          evaluation.infeasibility_slopes[static_cast<std::size_t>(force_fingers_[f])];
      cut.n.push_back(slope);
      cut.rhs += slope * point[f];
    }
    cuts_.push_back(std::move(cut));
    return;
  }
  for (std::size_t k = 0; k < evaluation.corners.size(); ++k) {
    if (evaluation.corner_z[k] > below) continue;
    Cut cut{1.0, {}, evaluation.corner_z[k]};
    for (std::size_t f = 0; f < force_fingers_.size(); ++f) {
      const double slope =
          evaluation.slopes[k * fingers + static_cast<std::size_t>(force_fingers_[f])];
      cut.n.push_back(-slope);
      cut.rhs -= slope * point[f];
    }
    cuts_.push_back(std::move(cut));
  }
}

// max t over the cuts, t <= kZCap, N in [0, Nmax]: columns [t, N..., one slack per cut].
DenseSimplex::Status CommandSearch::solve_max_master(double& bound, std::vector<double>& next) {
  const int n = static_cast<int>(force_fingers_.size());
  const int rows = static_cast<int>(cuts_.size());
  master_.reset(rows, 1 + n + rows);
  master_.set_bounds(0, -DenseSimplex::kInfinity, kZCap);
  for (int i = 0; i < n; ++i) {
    master_.set_bounds(1 + i, lower_[static_cast<std::size_t>(i)],
                       upper_[static_cast<std::size_t>(i)]);
  }
  for (int c = 0; c < rows; ++c) {
    const Cut& cut = cuts_[static_cast<std::size_t>(c)];
    if (cut.t_coefficient != 0.0) master_.set_coefficient(c, 0, cut.t_coefficient);
    for (int i = 0; i < n; ++i)
      master_.set_coefficient(c, 1 + i, cut.n[static_cast<std::size_t>(i)]);
    master_.set_coefficient(c, 1 + n + c, 1.0);
    master_.set_rhs(c, cut.rhs);
  }
  master_.set_objective(0, 1.0);
  ++master_solves_;
  const DenseSimplex::Status status = master_.maximize();
  if (status != DenseSimplex::Status::kOptimal) return status;
  bound = master_.value(0);
  next.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const auto f = static_cast<std::size_t>(i);
    next[f] = std::clamp(master_.value(1 + i), lower_[f], upper_[f]);
  }
  return status;
}

// min sum |N - target| subject to every cut at t = z_required: columns [N..., p..., q...,
// one slack per cut]; rows [N - p + q = target per force finger, cuts].
DenseSimplex::Status CommandSearch::solve_closest_master(std::span<const double> target,
                                                         double z_required,
                                                         std::vector<double>& next) {
  const int n = static_cast<int>(force_fingers_.size());
  const int cut_count = static_cast<int>(cuts_.size());
  master_.reset(n + cut_count, 3 * n + cut_count);
  for (int i = 0; i < n; ++i) {
    master_.set_bounds(i, 0.0, ceiling_[static_cast<std::size_t>(i)]);
    master_.set_coefficient(i, i, 1.0);
    master_.set_coefficient(i, n + i, -1.0);
    master_.set_coefficient(i, 2 * n + i, 1.0);
    master_.set_rhs(i, target[static_cast<std::size_t>(i)]);
    master_.set_objective(n + i, -1.0);
    master_.set_objective(2 * n + i, -1.0);
  }
  for (int c = 0; c < cut_count; ++c) {
    const Cut& cut = cuts_[static_cast<std::size_t>(c)];
    const int row = n + c;
    for (int i = 0; i < n; ++i) master_.set_coefficient(row, i, cut.n[static_cast<std::size_t>(i)]);
    master_.set_coefficient(row, 3 * n + c, 1.0);
    master_.set_rhs(row, cut.rhs - cut.t_coefficient * z_required);
  }
  ++master_solves_;
  const DenseSimplex::Status status = master_.maximize();
  if (status != DenseSimplex::Status::kOptimal) return status;
  next.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const auto f = static_cast<std::size_t>(i);
    next[f] = std::clamp(master_.value(i), 0.0, ceiling_[f]);
  }
  return status;
}

// Kelley's first step from a single cut goes to the far end of the box, which for a falling z is
// N = 0: usually a grip too weak for any equilibrium, and a few evaluations to walk back from.
// Halfway is a better second point.
std::vector<double> CommandSearch::halfway_if_far(std::span<const double> from,
                                                  std::vector<double> to) const {
  double distance = 0.0;
  double range = 0.0;
  for (std::size_t i = 0; i < to.size(); ++i) {
    distance = std::max(distance, std::abs(to[i] - from[i]));
    range = std::max(range, upper_[i] - lower_[i]);
  }
  if (distance <= 0.5 * range) return to;
  for (std::size_t i = 0; i < to.size(); ++i) to[i] = 0.5 * (to[i] + from[i]);
  return to;
}

// A point matters only if all its corners beat the best so far and `give_up_at`; once one does
// not, its cut alone excludes the point from the master, because the master's bound there
// exceeds both (the best by more than half the gap, else the search would have ended).
double CommandSearch::stop_threshold(const Incumbent& best, double give_up_at) {
  const double beat = best.found() ? best.z + 0.5 * kGapTolerance * scale_of(best.z) : -1.0;
  return std::max(beat, give_up_at);
}

void CommandSearch::learn(const CornerEvaluation& evaluation, std::span<const double> point,
                          Incumbent& best) {
  if (evaluation.outcome == CornerEvaluation::Outcome::kInfeasible) {
    add_cuts(evaluation, point, 0.0);
    return;
  }
  if (evaluation.complete && (!best.found() || evaluation.z > best.z)) {
    best.z = evaluation.z;
    best.point.assign(point.begin(), point.end());
  }
  add_cuts(evaluation, point, evaluation.z + kBindingBand * scale_of(evaluation.z));
}

CommandChoice CommandSearch::conclusion(CommandChoice::Outcome outcome, double z, double bound,
                                        std::span<const double> point) const {
  return {outcome, z, bound, full_commands(point)};
}

CommandChoice CommandSearch::maximize(CornerSolver& corners, std::span<const ControlMode> modes,
                                      std::span<const double> start, double give_up_at,
                                      std::span<const double> ceilings, double enough) {
  using Outcome = CommandChoice::Outcome;
  using Status = DenseSimplex::Status;
  start_search(modes, ceilings);
  std::vector<double> point = force_commands(start);
  switch (narrow_to_equilibrium_range(corners, point)) {
    case CornerSolver::CommandRange::Outcome::kRange:
      break;
    case CornerSolver::CommandRange::Outcome::kEmpty:
      return conclusion(Outcome::kInfeasible, kInfeasibleZ, kInfeasibleZ, point);
    case CornerSolver::CommandRange::Outcome::kFailed:
      return {};
  }
  Incumbent best;
  for (int evaluation = 0; evaluation < kMaxEvaluations; ++evaluation) {
    const CornerEvaluation& e = evaluate(corners, point, stop_threshold(best, give_up_at));
    if (e.outcome == CornerEvaluation::Outcome::kFailed) return {};
    learn(e, point, best);
    if (best.found() && (best.z >= kZCap || best.z >= enough)) {
      return conclusion(Outcome::kFound, best.z, kZCap, best.point);
    }
    double bound = kZCap;
    std::vector<double> next;
    const Status status = solve_max_master(bound, next);
    if (status == Status::kInfeasible && !best.found()) {
      return conclusion(Outcome::kInfeasible, kInfeasibleZ, kInfeasibleZ, point);
    }
    if (status != Status::kOptimal) return {};
    if (best.found() && bound - best.z <= kGapTolerance * scale_of(best.z)) {
      return conclusion(Outcome::kFound, best.z, bound, best.point);
    }
    if (bound <= give_up_at) return conclusion(Outcome::kGaveUp, best.z, bound, point);
    point = evaluation == 0 ? halfway_if_far(point, std::move(next)) : std::move(next);
  }
  return {};
}

CommandChoice CommandSearch::closest(CornerSolver& corners, std::span<const ControlMode> modes,
                                     std::span<const double> target, double z_min,
                                     const CornerEvaluation* seed,
                                     std::span<const double> ceilings) {
  start_search(modes, ceilings);
  const double z_required = z_min + kClosestMargin * scale_of(z_min);
  const std::vector<double> goal = force_commands(target);
  std::vector<double> point = goal;
  CommandChoice choice;
  // The cuts are valid inequalities, so a master without a solution shows that no commands
  // reach z_required.
  const auto next_point = [&] {
    const DenseSimplex::Status status = solve_closest_master(goal, z_required, point);
    if (status == DenseSimplex::Status::kInfeasible) {
      choice.outcome = CommandChoice::Outcome::kInfeasible;
    }
    return status == DenseSimplex::Status::kOptimal;
  };
  if (seed != nullptr) {
    add_cuts(*seed, goal, z_required);
    if (!next_point()) return choice;
  }
  for (int evaluation = 0; evaluation < kMaxEvaluations; ++evaluation) {
    const CornerEvaluation& e = evaluate(corners, point, z_min);
    if (e.outcome == CornerEvaluation::Outcome::kFailed) return choice;
    if (e.outcome == CornerEvaluation::Outcome::kSolved && e.complete && e.z >= z_min) {
      choice.outcome = CommandChoice::Outcome::kFound;
      choice.z = e.z;
      choice.commands = full_commands(point);
      return choice;
    }
    add_cuts(e, point, z_required);
    if (!next_point()) return choice;
  }
  return choice;
}

}  // namespace graspless::mechanics
