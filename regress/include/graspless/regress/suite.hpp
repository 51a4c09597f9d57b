#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "graspless/model/scene.hpp"
#include "graspless/validate/validate.hpp"

// The nightly physics regression suite: which scenes to plan, replay and validate, with which
// seeds, planner profile and pass thresholds.
namespace graspless::regress {

// What a case is expected to do today. A known-hard case is still compared with the baseline (it
// must not get worse); its failures are reported as expected rather than as news.
enum class Expectation { kPass, kKnownHard };
const char* to_string(Expectation expectation);

// One case with every value resolved: the suite's defaults and the scene's planner values fill in
// whatever the case leaves out.
struct RegressCase {
  std::string name;  // also the name of its output folder: letters, digits, '_' and '-'
  std::filesystem::path scene_path;
  Scene scene;
  std::vector<std::uint64_t> seeds;
  std::string profile;
  std::int64_t max_iterations = 0;
  double time_limit_s = 0.0;
  // A replay running longer than this stops and fails validation, so one runaway replay cannot
  // hold up the night.
  double replay_time_limit_s = 0.0;
  validate::Thresholds thresholds;
  Expectation expect = Expectation::kPass;
  std::string note;  // why the case is there, or why it is known to be hard
};

struct Suite {
  std::string name;
  std::string description;
  std::filesystem::path path;           // the suite file
  std::filesystem::path baseline_path;  // resolved against the suite file's folder
  std::vector<RegressCase> cases;
};

inline constexpr double kDefaultReplayTimeLimitS = 300.0;

// Reads a suite (strictly: unknown keys, wrong types and duplicate case names are InputErrors
// naming the file, the key and what is accepted). Scene paths are relative to the suite file;
// every scene is loaded and validated here, so a bad scene fails before any run starts.
Suite parse_suite(const nlohmann::json& json, const std::filesystem::path& path);
Suite load_suite(const std::filesystem::path& path);

// One plan-replay-validate run: a case and one of its seeds. Runs are numbered in file order,
// case by case and seed by seed; the number is what sharding splits on.
struct RunSpec {
  int index = 0;
  int case_index = 0;
  std::uint64_t seed = 0;
};
std::vector<RunSpec> enumerate_runs(const Suite& suite);

// Shard K of N (1-based): the runs whose index is K-1 modulo N. Round robin spreads the
// expensive cases, which sit next to each other in a suite, over all shards.
struct Shard {
  int index = 1;
  int count = 1;
  std::string text() const;  // "K/N"
  bool whole() const { return count == 1; }
};
Shard parse_shard(std::string_view text);  // throws InputError unless "K/N" with 1 <= K <= N
std::vector<RunSpec> select_shard(const std::vector<RunSpec>& runs, const Shard& shard);

}  // namespace graspless::regress
