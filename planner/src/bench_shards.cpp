// Bench shards: what identifies a bench, reading a bench --json run back, and merging shards.
#include <algorithm>
#include <climits>
#include <nlohmann/json.hpp>

#include "graspless/model/digest.hpp"
#include "graspless/model/json_reader.hpp"
#include "graspless/planner/bench.hpp"

namespace graspless::planner {
namespace {

using nlohmann::json;

// The keys a trial row adds to its plan statistics.
constexpr const char* kTrialKeys[] = {"index",        "seed",           "reached",
                                      "reason",       "path_waypoints", "plan_valid",
                                      "check_reason", "check_cpu_s"};

TrialResult trial_from(const JsonNode& row) {
  TrialResult trial;
  trial.index = static_cast<int>(row.child("index").integer(0, INT_MAX));
  trial.seed = row.child("seed").unsigned_integer();
  trial.reached = row.child("reached").boolean();
  trial.reason = row.child("reason").string();
  trial.path_waypoints = static_cast<int>(row.child("path_waypoints").integer(0, INT_MAX));
  trial.plan_valid = row.child("plan_valid").boolean();
  trial.check_reason = row.child("check_reason").string();
  trial.check_cpu_s = row.child("check_cpu_s").non_negative();
  json stats = row.raw();
  for (const char* key : kTrialKeys) stats.erase(key);
  trial.stats = plan_stats_from_json(JsonNode(stats, row.source(), row.key()));
  return trial;
}

template <typename T>
json optional_json(const std::optional<T>& value) {
  return value ? json(*value) : json(nullptr);
}

}  // namespace

bool BenchIdentity::same_bench(const BenchIdentity& other) const {
  return problem == other.problem && planner == other.planner &&
         scene_digest == other.scene_digest && seed == other.seed && profile == other.profile &&
         time_limit_s == other.time_limit_s && max_iterations == other.max_iterations;
}

std::string scene_digest(const Scene& scene) { return sha256_digest(scene_to_json(scene).dump()); }

void add_identity(json& run, const BenchIdentity& identity) {
  run["planner"] = identity.planner;
  run["bench"] = {{"scene_digest", identity.scene_digest},
                  {"seed", identity.seed},
                  {"profile", optional_json(identity.profile)},
                  {"time_limit_s", optional_json(identity.time_limit_s)},
                  {"max_iterations", optional_json(identity.max_iterations)},
                  {"trial_range", {identity.first_trial, identity.end_trial}}};
}

BenchRun parse_bench_run(const json& document, std::string_view source) {
  const JsonNode root(document, std::string(source), "");
  root.require_object({"problem", "planner", "bench", "summary", "trials"});
  BenchRun run;
  BenchIdentity& id = run.identity;
  id.problem = root.child("problem").string();
  id.planner = root.child("planner").string();
  const JsonNode bench = root.child("bench");
  bench.require_object(
      {"scene_digest", "seed", "profile", "time_limit_s", "max_iterations", "trial_range"});
  id.scene_digest = bench.child("scene_digest").string();
  id.seed = bench.child("seed").unsigned_integer();
  if (const JsonNode v = bench.child("profile"); !v.raw().is_null()) id.profile = v.string();
  if (const JsonNode v = bench.child("time_limit_s"); !v.raw().is_null()) {
    id.time_limit_s = v.positive();
  }
  if (const JsonNode v = bench.child("max_iterations"); !v.raw().is_null()) {
    id.max_iterations = v.integer(1, INT64_MAX);
  }
  const JsonNode range = bench.child("trial_range");
  range.require_array_size(2);
  id.first_trial = static_cast<int>(range.element(0).integer(0, INT_MAX));
  id.end_trial = static_cast<int>(range.element(1).integer(id.first_trial, INT_MAX));
  const JsonNode trials = root.child("trials");
  for (std::size_t i = 0; i < trials.array_size(); ++i) {
    run.trials.push_back(trial_from(trials.element(i)));
  }
  return run;
}

BenchRun merge_bench_runs(std::vector<BenchRun> shards) {
  if (shards.empty()) throw InputError("bench-merge: no shards given");
  std::sort(shards.begin(), shards.end(), [](const BenchRun& a, const BenchRun& b) {
    return a.identity.first_trial < b.identity.first_trial;
  });
  BenchRun merged;
  merged.identity = shards.front().identity;
  for (const BenchRun& shard : shards) {
    const BenchIdentity& id = shard.identity;
    const std::string range =
        "trials " + std::to_string(id.first_trial) + ":" + std::to_string(id.end_trial);
    if (!id.same_bench(merged.identity)) {
      throw InputError("bench-merge: the shard of " + range +
                       " is of another bench (scene, planner, seed or budget differ)");
    }
    if (&shard != &shards.front() && id.first_trial != merged.identity.end_trial) {
      throw InputError(
          "bench-merge: the shard of " + range +
          (id.first_trial < merged.identity.end_trial ? " overlaps" : " leaves a gap after") +
          " trials up to " + std::to_string(merged.identity.end_trial));
    }
    if (static_cast<int>(shard.trials.size()) != id.end_trial - id.first_trial) {
      throw InputError("bench-merge: the shard of " + range + " holds " +
                       std::to_string(shard.trials.size()) + " trials (it was interrupted)");
    }
    merged.identity.end_trial = id.end_trial;
    merged.trials.insert(merged.trials.end(), shard.trials.begin(), shard.trials.end());
  }
  return merged;
}

}  // namespace graspless::planner
