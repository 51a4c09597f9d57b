#include <algorithm>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "graspless/model/json_reader.hpp"
#include "graspless/model/scene.hpp"
#include "graspless/regress/summary.hpp"

// summary.json: writing, strict reading and merging the summaries of shards.
namespace graspless::regress {
namespace {

namespace fs = std::filesystem;

constexpr std::string_view kSummaryFormat = "graspless-regress-summary";

nlohmann::json case_info_to_json(const CaseInfo& info) {
  return {{"name", info.name},
          {"scene", info.scene},
          {"profile", info.profile},
          {"seeds", info.seeds},
          {"expect", to_string(info.expect)},
          {"note", info.note}};
}

CaseInfo parse_case_info(const JsonNode& node) {
  node.require_object({"name", "scene", "profile", "seeds", "expect", "note"});
  CaseInfo info;
  info.name = node.child("name").string();
  info.scene = node.child("scene").string();
  info.profile = node.child("profile").string();
  const JsonNode seeds = node.child("seeds");
  for (std::size_t i = 0; i < seeds.array_size(); ++i) {
    info.seeds.push_back(seeds.element(i).unsigned_integer());
  }
  info.expect = node.child("expect").one_of({"pass", "known-hard"}) == "pass"
                    ? Expectation::kPass
                    : Expectation::kKnownHard;
  info.note = node.child("note").string();
  return info;
}

nlohmann::json run_to_json(const RunResult& run) {
  return {{"index", run.index},
          {"case", run.case_name},
          {"seed", run.seed},
          {"planned", run.planned},
          {"plan_reason", run.plan_reason},
          {"cpu_time_s", run.cpu_time_s},
          {"regrasps", run.regrasps},
          {"waypoints", run.waypoints},
          {"plan_valid", run.plan_valid},
          {"check_reason", run.check_reason},
          {"validated", run.validated},
          {"validation_passed", run.validation_passed},
          {"metrics", validate::metrics_to_json(run.metrics)},
          {"failed_checks", run.failed_checks},
          {"first_failure", run.first_failure},
          {"failure_class", run.failure_class},
          {"failure_evidence", run.failure_evidence},
          {"error", run.error},
          {"replays", run.replays},
          {"first_try_passed", run.first_try_passed},
          {"physics_check_cpu_s", run.physics_check_cpu_s},
          {"replay_cpu_s", run.replay_cpu_s},
          {"wall_time_s", run.wall_time_s},
          {"folder", run.folder},
          {"report", run.report},
          {"snapshot", run.snapshot}};
}

RunResult parse_run(const JsonNode& node) {
  node.require_object({"index",
                       "case",
                       "seed",
                       "planned",
                       "plan_reason",
                       "cpu_time_s",
                       "regrasps",
                       "waypoints",
                       "plan_valid",
                       "check_reason",
                       "validated",
                       "validation_passed",
                       "metrics",
                       "failed_checks",
                       "first_failure",
                       "failure_class",
                       "failure_evidence",
                       "error",
                       "replays",
                       "first_try_passed",
                       "physics_check_cpu_s",
                       "replay_cpu_s",
                       "wall_time_s",
                       "folder",
                       "report",
                       "snapshot"});
  RunResult run;
  run.index = static_cast<int>(node.child("index").integer(0, INT32_MAX));
  run.case_name = node.child("case").string();
  run.seed = node.child("seed").unsigned_integer();
  run.planned = node.child("planned").boolean();
  run.plan_reason = node.child("plan_reason").string();
  run.cpu_time_s = node.child("cpu_time_s").non_negative();
  run.regrasps = static_cast<int>(node.child("regrasps").integer(0, INT32_MAX));
  run.waypoints = static_cast<int>(node.child("waypoints").integer(0, INT32_MAX));
  run.plan_valid = node.child("plan_valid").boolean();
  run.check_reason = node.child("check_reason").string();
  run.validated = node.child("validated").boolean();
  run.validation_passed = node.child("validation_passed").boolean();
  run.metrics = validate::metrics_from_json(node.child("metrics"));
  const JsonNode failed = node.child("failed_checks");
  for (std::size_t i = 0; i < failed.array_size(); ++i) {
    run.failed_checks.push_back(failed.element(i).string());
  }
  if (auto v = node.optional_child("first_failure")) run.first_failure = v->string();
  if (auto v = node.optional_child("failure_class")) run.failure_class = v->string();
  if (auto v = node.optional_child("failure_evidence")) run.failure_evidence = v->string();
  run.error = node.child("error").string();
  // Absent from summaries written before the physics check.
  if (auto v = node.optional_child("replays"))
    run.replays = static_cast<int>(v->integer(0, INT32_MAX));
  if (auto v = node.optional_child("first_try_passed")) run.first_try_passed = v->boolean();
  if (auto v = node.optional_child("physics_check_cpu_s"))
    run.physics_check_cpu_s = v->non_negative();
  if (auto v = node.optional_child("replay_cpu_s")) run.replay_cpu_s = v->non_negative();
  run.wall_time_s = node.child("wall_time_s").non_negative();
  run.folder = node.child("folder").string();
  run.report = node.child("report").string();
  run.snapshot = node.child("snapshot").string();
  return run;
}

void check_same_suite(const RegressSummary& first, const RegressSummary& other,
                      const std::string& source) {
  if (other.suite.name != first.suite.name || other.suite.cases != first.suite.cases) {
    throw InputError(source + ": key 'suite': expected the suite '" + first.suite.name +
                     "' with the same cases and seeds as the first shard, got the suite '" +
                     other.suite.name + "'");
  }
}

// A path written relative to a shard's folder, rewritten relative to the merged output.
std::string rebase(const std::string& relative, const fs::path& shard, const fs::path& out) {
  if (relative.empty()) return relative;
  const fs::path absolute = fs::absolute(shard / relative).lexically_normal();
  return absolute.lexically_relative(fs::absolute(out).lexically_normal()).generic_string();
}

}  // namespace

nlohmann::json runs_to_json(const RegressSummary& summary) {
  nlohmann::json cases = nlohmann::json::array();
  for (const CaseInfo& info : summary.suite.cases) cases.push_back(case_info_to_json(info));
  nlohmann::json runs = nlohmann::json::array();
  for (const RunResult& run : summary.runs) runs.push_back(run_to_json(run));
  return {{"format", kSummaryFormat},
          {"version", 1},
          {"suite",
           {{"name", summary.suite.name},
            {"path", summary.suite.path},
            {"baseline", summary.suite.baseline},
            {"cases", cases}}},
          {"shards", summary.shards},
          {"interrupted", summary.interrupted},
          {"complete", summary.complete()},
          {"runs_total", summary.suite.total_runs()},
          {"runs_finished", summary.runs.size()},
          {"wall_time_s", summary.wall_time_s},
          {"jobs", summary.jobs},
          {"runs", runs}};
}

RegressSummary parse_summary(const nlohmann::json& json, std::string_view source) {
  const JsonNode root(json, std::string(source), "");
  // The derived keys (case summaries, comparison) are recomputed from the runs, never trusted.
  root.require_object({"format", "version", "suite", "shards", "interrupted", "complete",
                       "runs_total", "runs_finished", "wall_time_s", "jobs", "runs", "cases",
                       "comparison"});
  root.child("format").one_of({kSummaryFormat});
  root.child("version").integer(1, 1);
  RegressSummary summary;
  const JsonNode suite = root.child("suite");
  suite.require_object({"name", "path", "baseline", "cases"});
  summary.suite.name = suite.child("name").string();
  summary.suite.path = suite.child("path").string();
  summary.suite.baseline = suite.child("baseline").string();
  const JsonNode cases = suite.child("cases");
  for (std::size_t i = 0; i < cases.array_size(); ++i) {
    summary.suite.cases.push_back(parse_case_info(cases.element(i)));
  }
  const JsonNode shards = root.child("shards");
  for (std::size_t i = 0; i < shards.array_size(); ++i) {
    summary.shards.push_back(shards.element(i).string());
  }
  summary.interrupted = root.child("interrupted").boolean();
  summary.wall_time_s = root.child("wall_time_s").non_negative();
  summary.jobs = static_cast<int>(root.child("jobs").integer(1, 4096));
  const JsonNode runs = root.child("runs");
  for (std::size_t i = 0; i < runs.array_size(); ++i) {
    RunResult run = parse_run(runs.element(i));
    const bool known = std::any_of(summary.suite.cases.begin(), summary.suite.cases.end(),
                                   [&](const CaseInfo& c) { return c.name == run.case_name; });
    if (!known) runs.element(i).child("case").fail("the name of a case of this suite");
    summary.runs.push_back(std::move(run));
  }
  return summary;
}

RegressSummary load_summary(const fs::path& path) {
  return parse_summary(read_json_file(path), path.string());
}

RegressSummary merge_summaries(const std::vector<std::pair<RegressSummary, fs::path>>& shards,
                               const fs::path& out) {
  if (shards.empty()) throw InputError("regress-merge: expected at least one shard folder");
  RegressSummary merged;
  merged.suite = shards.front().first.suite;
  std::map<int, std::string> owner;  // run index -> the shard folder it came from
  for (const auto& [shard, folder] : shards) {
    const std::string source = (folder / "summary.json").string();
    check_same_suite(shards.front().first, shard, source);
    merged.shards.insert(merged.shards.end(), shard.shards.begin(), shard.shards.end());
    merged.interrupted = merged.interrupted || shard.interrupted;
    merged.wall_time_s += shard.wall_time_s;
    merged.jobs = std::max(merged.jobs, shard.jobs);
    for (RunResult run : shard.runs) {
      const auto [existing, inserted] = owner.emplace(run.index, folder.string());
      if (!inserted) {
        throw InputError(source + ": run " + std::to_string(run.index) + " (" + run.case_name +
                         ", seed " + std::to_string(run.seed) + ") is also in " + existing->second +
                         "; expected shards that do not overlap");
      }
      run.folder = rebase(run.folder, folder, out);
      run.report = rebase(run.report, folder, out);
      run.snapshot = rebase(run.snapshot, folder, out);
      merged.runs.push_back(std::move(run));
    }
  }
  std::sort(merged.runs.begin(), merged.runs.end(),
            [](const RunResult& a, const RunResult& b) { return a.index < b.index; });
  return merged;
}

}  // namespace graspless::regress
