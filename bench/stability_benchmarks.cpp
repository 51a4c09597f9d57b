// Cost of the step checks the planner makes, on the fast path (StabilityEvaluator) and on the
// GLPK reference formulation (suffix _Glpk). Configurations are those of the reference table in
// docs/mechanics.md: the default box 5x5x10 of Scene{}.

#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include "graspless/mechanics/stability.hpp"
#include "graspless/model/body.hpp"
#include "graspless/model/scene.hpp"
#include "reference_stability.hpp"

namespace graspless {
namespace {

constexpr auto P = ControlMode::kPosition;
constexpr auto F = ControlMode::kForce;
constexpr double kZMin = 0.5;
constexpr int kMoveSteps = 50;

const Pose kPose{10.0, 10.0, 0.0};
// Two pushers behind the box (table row 2) and a pinch across x (table row 4).
const std::vector<FingerLocation> kPushers{{1, -1.5, -3}, {1, 1.5, -3}};
const std::vector<FingerLocation> kPinch{{0, 0, -2}, {1, 0, -2}};
const std::vector<FingerLocation> kCornerPushers{{1, -1.5, -3}, {3, 1.5, -3}};  // table row 7

// One scene, body and evaluator per benchmark run; the evaluator is the type under test.
template <typename Evaluator>
struct Fixture {
  Scene scene;
  Body body{scene.object};
  Evaluator evaluator{scene, body};
};

template <typename Evaluator>
void step_check_two_pushers(benchmark::State& state) {
  Fixture<Evaluator> f;
  for (auto _ : state) {
    benchmark::DoNotOptimize(f.evaluator.evaluate_step(kPose, {0.1, 0, 0}, kPushers, kZMin));
  }
}

template <typename Evaluator>
void step_check_pinch_with_mode_selection(benchmark::State& state) {
  Fixture<Evaluator> f;
  for (auto _ : state) {
    benchmark::DoNotOptimize(f.evaluator.evaluate_auto(kPose, {0, 0.1, 0}, kPinch));
  }
}

// A move of kMoveSteps steps with rotation, each step checked with the previous step's controls
// as the planner's EXTEND does; the first step has none. Reported per step. `z`: as the search
// asks (StepZ::kAtLeastZMin, the fast evaluator only) or exactly.
template <typename Evaluator>
void step_check_along_move(benchmark::State& state, const std::vector<FingerLocation>& fingers,
                           const Eigen::Vector3d& step,
                           mechanics::StepZ z = mechanics::StepZ::kExact) {
  Fixture<Evaluator> f;
  const auto check = [&](const Pose& pose, std::span<const FingerControl> previous) {
    if constexpr (std::is_same_v<Evaluator, mechanics::StabilityEvaluator>) {
      return f.evaluator.evaluate_step(pose, step, fingers, kZMin, previous, z);
    } else {
      return f.evaluator.evaluate_step(pose, step, fingers, kZMin, previous);
    }
  };
  for (auto _ : state) {
    std::vector<FingerControl> previous;
    Pose pose = kPose;
    for (int i = 0; i < kMoveSteps; ++i) {
      mechanics::StabilityResult result = check(pose, previous);
      if (!(result.z >= kZMin)) state.SkipWithError("the benchmark move must stay stable");
      previous = std::move(result.controls);
      pose = pose_plus(pose, step);
    }
    benchmark::DoNotOptimize(previous);
  }
  state.counters["per_step"] = benchmark::Counter(
      static_cast<double>(kMoveSteps),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

template <typename Evaluator>
void step_check_along_move_pinch(benchmark::State& state) {
  step_check_along_move<Evaluator>(state, kPinch, {0.05, 0.1, 0.004});
}

template <typename Evaluator>
void step_check_along_move_pushers(benchmark::State& state) {
  step_check_along_move<Evaluator>(state, kCornerPushers, {0.1, 0.05, 0.002});
}

void search_step_check_along_move_pinch(benchmark::State& state) {
  step_check_along_move<mechanics::StabilityEvaluator>(state, kPinch, {0.05, 0.1, 0.004},
                                                       mechanics::StepZ::kAtLeastZMin);
}

void search_step_check_along_move_pushers(benchmark::State& state) {
  step_check_along_move<mechanics::StabilityEvaluator>(state, kCornerPushers, {0.1, 0.05, 0.002},
                                                       mechanics::StepZ::kAtLeastZMin);
}

// Seeded random two-finger configurations on the default box: poses, steps with and without
// rotation, fingers on random usable faces (so pinches, top fingers and pushers mixed as the
// planner's RANDOM_FINGER draws them). The mean cost of a cold mode selection.
struct RandomConfiguration {
  Pose pose;
  Eigen::Vector3d step;
  std::vector<FingerLocation> fingers;
};

std::vector<RandomConfiguration> random_configurations(const Scene& scene, const Body& body,
                                                       int finger_count = 2) {
  std::mt19937_64 rng(7);
  const auto uniform = [&](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  std::vector<RandomConfiguration> configurations;
  for (int n = 0; n < 200; ++n) {
    RandomConfiguration c;
    c.pose = {uniform(0, 100), uniform(0, 100), uniform(-kPi, kPi)};
    const double heading = uniform(-kPi, kPi);
    c.step = {0.1 * std::cos(heading), 0.1 * std::sin(heading), n % 2 ? uniform(-0.03, 0.03) : 0.0};
    for (int i = 0; i < finger_count; ++i) {
      const int face = static_cast<int>(uniform(0, body.face_count() - 1));  // not the bottom
      const UvBox box = body.usable_box(face, scene.fingers);
      c.fingers.push_back({face, uniform(box.lo.x(), box.hi.x()), uniform(box.lo.y(), box.hi.y())});
    }
    configurations.push_back(std::move(c));
  }
  return configurations;
}

template <typename Evaluator>
void step_check_random_configurations(benchmark::State& state) {
  Fixture<Evaluator> f;
  const auto configurations = random_configurations(f.scene, f.body);
  std::size_t next = 0;
  for (auto _ : state) {
    const RandomConfiguration& c = configurations[next];
    next = (next + 1) % configurations.size();
    benchmark::DoNotOptimize(f.evaluator.evaluate_auto(c.pose, c.step, c.fingers));
  }
}

// The planner's whole step check (z, modes, commands and the step rules) without previous
// controls, on random configurations of state.range(0) fingers: how its cost grows with the
// fingers. Counters: LP solves and the share of steps accepted.
void step_check_fingers(benchmark::State& state) {
  Fixture<mechanics::StabilityEvaluator> f;
  const int finger_count = static_cast<int>(state.range(0));
  const auto configurations = random_configurations(f.scene, f.body, finger_count);
  std::size_t next = 0;
  std::int64_t accepted = 0;
  const std::int64_t solves_before = f.evaluator.lp_solves();
  for (auto _ : state) {
    const RandomConfiguration& c = configurations[next];
    next = (next + 1) % configurations.size();
    const auto result = f.evaluator.evaluate_step(c.pose, c.step, c.fingers, kZMin);
    accepted += result.z >= kZMin ? 1 : 0;
    benchmark::DoNotOptimize(result);
  }
  const auto checks = static_cast<double>(state.iterations());
  state.counters["lp_solves"] =
      static_cast<double>(f.evaluator.lp_solves() - solves_before) / checks;
  state.counters["accepted"] = static_cast<double>(accepted) / checks;
}

template <typename Evaluator>
void evaluate_fixed_pinch(benchmark::State& state) {
  Fixture<Evaluator> f;
  const std::vector<FingerControl> controls{{F, 37.57}, {P, 0.0}};
  for (auto _ : state) {
    benchmark::DoNotOptimize(f.evaluator.evaluate_fixed(kPose, {0, 0.1, 0}, kPinch, controls));
  }
}

template <typename Evaluator>
void evaluate_fixed_pushers(benchmark::State& state) {
  Fixture<Evaluator> f;
  const std::vector<FingerControl> controls{{P, 0.0}, {P, 0.0}};
  for (auto _ : state) {
    benchmark::DoNotOptimize(f.evaluator.evaluate_fixed(kPose, {0.1, 0, 0}, kPushers, controls));
  }
}

using BenchmarkFunction = void (*)(benchmark::State&);

void register_pair(const std::string& name, BenchmarkFunction fast, BenchmarkFunction glpk) {
  benchmark::RegisterBenchmark(name.c_str(), fast)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark((name + "_Glpk").c_str(), glpk)->Unit(benchmark::kMicrosecond);
}

using Fast = mechanics::StabilityEvaluator;
using Glpk = mechanics::ReferenceStabilityEvaluator;

void register_all() {
  register_pair("BM_StepCheckTwoPushers", step_check_two_pushers<Fast>,
                step_check_two_pushers<Glpk>);
  register_pair("BM_StepCheckPinchWithModeSelection", step_check_pinch_with_mode_selection<Fast>,
                step_check_pinch_with_mode_selection<Glpk>);
  register_pair("BM_StepCheckAlongMove", step_check_along_move_pinch<Fast>,
                step_check_along_move_pinch<Glpk>);
  register_pair("BM_StepCheckAlongMovePushers", step_check_along_move_pushers<Fast>,
                step_check_along_move_pushers<Glpk>);
  benchmark::RegisterBenchmark("BM_SearchStepCheckAlongMove", search_step_check_along_move_pinch)
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("BM_SearchStepCheckAlongMovePushers",
                               search_step_check_along_move_pushers)
      ->Unit(benchmark::kMicrosecond);
  register_pair("BM_StepCheckRandomConfigurations", step_check_random_configurations<Fast>,
                step_check_random_configurations<Glpk>);
  benchmark::RegisterBenchmark("BM_StepCheckFingers", step_check_fingers)
      ->DenseRange(1, 8)
      ->Unit(benchmark::kMicrosecond);
  register_pair("BM_EvaluateFixed", evaluate_fixed_pinch<Fast>, evaluate_fixed_pinch<Glpk>);
  register_pair("BM_EvaluateFixedPushers", evaluate_fixed_pushers<Fast>,
                evaluate_fixed_pushers<Glpk>);
}

}  // namespace
}  // namespace graspless

int main(int argc, char** argv) {
  graspless::register_all();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
