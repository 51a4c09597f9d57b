#include "graspless/regress/suite.hpp"

#include <algorithm>
#include <charconv>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>

#include "graspless/model/json_reader.hpp"
#include "graspless/planner/gmrrt.hpp"

namespace graspless::regress {
namespace {

namespace fs = std::filesystem;

struct ThresholdKey {
  std::string_view name;
  double validate::Thresholds::*member;
};

// Every pass threshold of the project a suite may override, under its field name.
constexpr ThresholdKey kThresholdKeys[] = {
    {"final_position_error", &validate::Thresholds::final_position_error},
    {"final_heading_error_deg", &validate::Thresholds::final_heading_error_deg},
    {"max_position_error", &validate::Thresholds::max_position_error},
    {"max_heading_error_deg", &validate::Thresholds::max_heading_error_deg},
    {"max_tilt_deg", &validate::Thresholds::max_tilt_deg},
    {"max_lift", &validate::Thresholds::max_lift},
    {"max_slip", &validate::Thresholds::max_slip},
    {"max_contact_loss_s", &validate::Thresholds::max_contact_loss_s},
    {"max_force_tracking_rms", &validate::Thresholds::max_force_tracking_rms},
    {"position_force_factor", &validate::Thresholds::position_force_factor},
};

// Values a case inherits from the suite's "defaults" unless it sets them itself.
struct CaseSettings {
  std::optional<std::vector<std::uint64_t>> seeds;
  std::optional<std::string> profile;
  std::optional<std::int64_t> max_iterations;
  std::optional<double> time_limit_s;
  std::optional<double> replay_time_limit_s;
  validate::Thresholds thresholds;
};

void read_thresholds(const JsonNode& node, validate::Thresholds& thresholds) {
  if (!node.raw().is_object()) node.fail("an object of validation thresholds");
  for (const auto& [name, unused] : node.raw().items()) {
    const auto* key = std::find_if(std::begin(kThresholdKeys), std::end(kThresholdKeys),
                                   [&](const ThresholdKey& k) { return k.name == name; });
    if (key == std::end(kThresholdKeys)) {
      std::string accepted;
      for (const ThresholdKey& k : kThresholdKeys) {
        accepted += (accepted.empty() ? "" : ", ") + std::string(k.name);
      }
      throw InputError(node.source() + ": unknown key '" + node.key() + "." + name +
                       "' (accepted keys here: " + accepted + ")");
    }
    thresholds.*(key->member) = node.child(name).non_negative();
  }
}

std::vector<std::uint64_t> read_seeds(const JsonNode& node) {
  const std::size_t count = node.array_size();
  if (count == 0) node.fail("a non-empty array of seeds (non-negative integers)");
  std::vector<std::uint64_t> seeds;
  for (std::size_t i = 0; i < count; ++i) seeds.push_back(node.element(i).unsigned_integer());
  std::vector<std::uint64_t> sorted = seeds;
  std::sort(sorted.begin(), sorted.end());
  if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) {
    node.fail("distinct seeds (each seed has its own output folder)");
  }
  return seeds;
}

std::string read_profile(const JsonNode& node) {
  const std::string profile = node.string();
  if (!planner::planner_profile_known(profile))
    node.fail("a planner profile: \"fast\" or \"paper\"");
  return profile;
}

// Reads the keys a case shares with the suite's defaults, on top of `settings`.
void read_settings(const JsonNode& node, CaseSettings& settings) {
  if (auto v = node.optional_child("seeds")) settings.seeds = read_seeds(*v);
  if (auto v = node.optional_child("profile")) settings.profile = read_profile(*v);
  if (auto v = node.optional_child("max_iterations")) {
    settings.max_iterations = v->integer(1, INT64_MAX);
  }
  if (auto v = node.optional_child("time_limit_s")) settings.time_limit_s = v->positive();
  if (auto v = node.optional_child("replay_time_limit_s")) {
    settings.replay_time_limit_s = v->positive();
  }
  if (auto v = node.optional_child("thresholds")) read_thresholds(*v, settings.thresholds);
}

std::string read_case_name(const JsonNode& node) {
  const std::string name = node.string();
  const bool usable = !name.empty() && name.size() <= 64 && name.front() != '-' &&
                      std::all_of(name.begin(), name.end(), [](char c) {
                        return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
                               (c >= '0' && c <= '9') || c == '_' || c == '-';
                      });
  if (!usable) {
    node.fail("a case name of 1 to 64 letters, digits, '_' or '-' (it names a folder)");
  }
  return name;
}

Scene read_case_scene(const JsonNode& node, const fs::path& scene_path) {
  try {
    return load_scene(scene_path);
  } catch (const InputError& error) {
    throw InputError(node.source() + ": key '" + node.key() + "': the scene '" +
                     scene_path.string() + "' cannot be used: " + error.what());
  }
}

RegressCase read_case(const JsonNode& node, const fs::path& folder, CaseSettings settings) {
  node.require_object({"name", "scene", "seeds", "profile", "max_iterations", "time_limit_s",
                       "replay_time_limit_s", "thresholds", "expect", "note"});
  RegressCase result;
  result.name = read_case_name(node.child("name"));
  const JsonNode scene = node.child("scene");
  result.scene_path = (folder / scene.string()).lexically_normal();
  result.scene = read_case_scene(scene, result.scene_path);
  read_settings(node, settings);
  if (!settings.seeds) {
    throw InputError(node.source() + ": key '" + node.key() +
                     ".seeds' is missing (set it in the case or in 'defaults')");
  }
  result.seeds = *settings.seeds;
  result.profile = settings.profile.value_or(result.scene.planner.profile);
  result.max_iterations = settings.max_iterations.value_or(result.scene.planner.max_iterations);
  result.time_limit_s = settings.time_limit_s.value_or(result.scene.planner.time_limit_s);
  result.replay_time_limit_s = settings.replay_time_limit_s.value_or(kDefaultReplayTimeLimitS);
  result.thresholds = settings.thresholds;
  if (auto v = node.optional_child("expect")) {
    result.expect =
        v->one_of({"pass", "known-hard"}) == "pass" ? Expectation::kPass : Expectation::kKnownHard;
  }
  if (auto v = node.optional_child("note")) result.note = v->string();
  return result;
}

}  // namespace

const char* to_string(Expectation expectation) {
  return expectation == Expectation::kPass ? "pass" : "known-hard";
}

Suite parse_suite(const nlohmann::json& json, const fs::path& path) {
  const JsonNode root(json, path.string(), "");
  root.require_object(
      {"format", "version", "name", "description", "baseline", "defaults", "cases"});
  if (auto v = root.optional_child("format")) v->one_of({"graspless-regress-suite"});
  if (auto v = root.optional_child("version")) v->integer(1, 1);
  Suite suite;
  suite.path = path;
  suite.name = root.child("name").string();
  if (auto v = root.optional_child("description")) suite.description = v->string();
  const fs::path folder = path.parent_path();
  suite.baseline_path =
      (folder / (root.has("baseline") ? root.child("baseline").string() : "baseline.json"))
          .lexically_normal();
  CaseSettings defaults;
  if (auto v = root.optional_child("defaults")) {
    v->require_object({"seeds", "profile", "max_iterations", "time_limit_s", "replay_time_limit_s",
                       "thresholds"});
    read_settings(*v, defaults);
  }
  const JsonNode cases = root.child("cases");
  if (cases.array_size() == 0) cases.fail("a non-empty array of cases");
  std::set<std::string> names;
  for (std::size_t i = 0; i < cases.array_size(); ++i) {
    RegressCase next = read_case(cases.element(i), folder, defaults);
    if (!names.insert(next.name).second) {
      cases.element(i).child("name").fail("a case name not used by an earlier case");
    }
    suite.cases.push_back(std::move(next));
  }
  return suite;
}

Suite load_suite(const fs::path& path) { return parse_suite(read_json_file(path), path); }

std::vector<RunSpec> enumerate_runs(const Suite& suite) {
  std::vector<RunSpec> runs;
  for (std::size_t c = 0; c < suite.cases.size(); ++c) {
    for (const std::uint64_t seed : suite.cases[c].seeds) {
      runs.push_back({static_cast<int>(runs.size()), static_cast<int>(c), seed});
    }
  }
  return runs;
}

std::string Shard::text() const { return std::to_string(index) + "/" + std::to_string(count); }

Shard parse_shard(std::string_view text) {
  const auto slash = text.find('/');
  Shard shard;
  const auto parse = [](std::string_view part, int& value) {
    const auto [end, error] = std::from_chars(part.data(), part.data() + part.size(), value);
    return error == std::errc() && end == part.data() + part.size() && !part.empty();
  };
  const bool ok = slash != std::string_view::npos && parse(text.substr(0, slash), shard.index) &&
                  parse(text.substr(slash + 1), shard.count) && shard.count >= 1 &&
                  shard.index >= 1 && shard.index <= shard.count;
  if (!ok) {
    throw InputError("option --shard: expected K/N with 1 <= K <= N (e.g. 2/4), got '" +
                     std::string(text) + "'");
  }
  return shard;
}

std::vector<RunSpec> select_shard(const std::vector<RunSpec>& runs, const Shard& shard) {
  std::vector<RunSpec> selected;
  for (const RunSpec& run : runs) {
    if (run.index % shard.count == shard.index - 1) selected.push_back(run);
  }
  return selected;
}

}  // namespace graspless::regress
