// The search tree's nearest-neighbour query (planner/src/nearest_poses.hpp): the k-d tree
// against the linear scan. As in the planner, poses join one at a time with a query after each,
// from none to range(0) poses, uniformly random over the paper's 100 x 100 field and weights;
// `per_query` is the mean cost of a query with its pose's share of keeping the index up. The
// tree here serves from the first pose on; where the two cross sets NearestPoses::kIndexFrom.

#include <benchmark/benchmark.h>

#include <cstddef>
#include <limits>
#include <random>
#include <vector>

#include "nearest_poses.hpp"

namespace graspless {
namespace {

void grow_and_query(benchmark::State& state, std::size_t index_from) {
  const auto count = static_cast<std::size_t>(state.range(0));
  const Eigen::Vector3d weights(1.0, 1.0, (50.0 / kPi) * (50.0 / kPi));
  std::mt19937_64 random(5);
  std::uniform_real_distribution<double> field(0.0, 100.0);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  std::vector<int> ties;
  for (auto _ : state) {
    planner::NearestPoses index(weights, index_from);
    for (std::size_t i = 0; i < count; ++i) {
      index.add({field(random), field(random), angle(random)});
      index.nearest(
          {field(random), field(random), angle(random)}, [](int) { return true; }, ties);
      benchmark::DoNotOptimize(ties.data());
    }
  }
  state.counters["per_query"] =
      benchmark::Counter(static_cast<double>(count), benchmark::Counter::kIsIterationInvariantRate |
                                                         benchmark::Counter::kInvert);
}

void with_tree(benchmark::State& state) { grow_and_query(state, 1); }
void with_scan(benchmark::State& state) {
  grow_and_query(state, std::numeric_limits<std::size_t>::max());
}

BENCHMARK(with_tree)->Name("BM_NearestPoseTree")->RangeMultiplier(4)->Range(64, 65536);
BENCHMARK(with_scan)->Name("BM_NearestPoseScan")->RangeMultiplier(4)->Range(64, 65536);

}  // namespace
}  // namespace graspless
