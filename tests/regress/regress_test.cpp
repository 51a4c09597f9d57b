#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <string>

#include "graspless/regress/baseline.hpp"
#include "graspless/regress/outputs.hpp"
#include "graspless/regress/runner.hpp"
#include "graspless/regress/suite.hpp"
#include "graspless/regress/summary.hpp"

namespace {

namespace fs = std::filesystem;
using namespace graspless;
using namespace graspless::regress;

const fs::path kRegression = fs::path(GRASPLESS_SOURCE_DIR) / "assets" / "regression";

// A fresh folder with a suite file in it and a copy of a small scene under scenes/.
class SuiteFolder {
 public:
  explicit SuiteFolder(const std::string& name) : folder_(fs::path(::testing::TempDir()) / name) {
    fs::remove_all(folder_);
    fs::create_directories(folder_ / "scenes");
    fs::copy_file(kRegression / "scenes" / "yaw_0.json", folder_ / "scenes" / "small.json");
  }
  fs::path write(const nlohmann::json& suite) const {
    std::ofstream(folder_ / "suite.json") << suite.dump(2);
    return folder_ / "suite.json";
  }
  const fs::path& folder() const { return folder_; }

 private:
  fs::path folder_;
};

nlohmann::json small_suite() {
  return {{"name", "tiny"},
          {"defaults", {{"seeds", {1, 2}}, {"max_iterations", 500}}},
          {"cases",
           {{{"name", "a"}, {"scene", "scenes/small.json"}},
            {{"name", "b"},
             {"scene", "scenes/small.json"},
             {"seeds", {7}},
             {"profile", "paper"},
             {"expect", "known-hard"},
             {"thresholds", {{"max_tilt_deg", 2.5}}}}}}};
}

// The InputError message of loading `suite`, or "" when it loads.
std::string load_error(const nlohmann::json& suite, const std::string& folder_name) {
  const SuiteFolder folder(folder_name);
  try {
    load_suite(folder.write(suite));
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

TEST(Suite, NightlySuiteCoversTheIssue) {
  const Suite suite = load_suite(kRegression / "nightly.json");
  std::set<std::string> names;
  for (const RegressCase& c : suite.cases) names.insert(c.name);
  for (const char* required :
       {"plan_a", "plan_b", "plan_a_lying", "plan_b_lying", "rotate_pi", "narrow_passage",
        "prism_hexagon", "three_fingers", "low_finger_friction", "high_floor_friction", "yaw_0",
        "yaw_30", "yaw_45", "yaw_60"}) {
    EXPECT_TRUE(names.count(required) == 1) << required;
  }
  const auto known_hard = std::count_if(suite.cases.begin(), suite.cases.end(), [](const auto& c) {
    return c.expect == Expectation::kKnownHard;
  });
  EXPECT_GE(known_hard, 1);
  EXPECT_EQ(suite.baseline_path, (kRegression / "baseline.json").lexically_normal());
  for (const RegressCase& c : suite.cases) {
    EXPECT_FALSE(c.seeds.empty()) << c.name;
    if (c.name == "prism_hexagon") {
      EXPECT_EQ(c.scene.object.shape, ShapeKind::kPrism);
    }
    if (c.name == "three_fingers") {
      EXPECT_EQ(c.scene.fingers.count, 3);
    }
    if (c.name == "low_finger_friction") {
      EXPECT_DOUBLE_EQ(c.scene.friction.object_finger, 0.3);
    }
    if (c.name == "rotate_pi") {
      EXPECT_NEAR(c.scene.goal.theta - c.scene.start.theta, kPi, 1e-12);
    }
  }
}

TEST(Suite, SmokeSuiteIsSmall) {
  const Suite suite = load_suite(kRegression / "smoke.json");
  EXPECT_LE(enumerate_runs(suite).size(), 3U);
  EXPECT_EQ(suite.baseline_path.filename(), "smoke-baseline.json");
}

TEST(Suite, CasesInheritDefaultsAndOverrideThem) {
  const SuiteFolder folder("regress_suite_defaults");
  const Suite suite = load_suite(folder.write(small_suite()));
  ASSERT_EQ(suite.cases.size(), 2U);
  const RegressCase& a = suite.cases[0];
  const RegressCase& b = suite.cases[1];
  EXPECT_EQ(a.seeds, (std::vector<std::uint64_t>{1, 2}));
  EXPECT_EQ(a.profile, "fast");  // the scene's planner profile
  EXPECT_EQ(a.max_iterations, 500);
  EXPECT_DOUBLE_EQ(a.time_limit_s, a.scene.planner.time_limit_s);
  EXPECT_EQ(a.scene_path, (folder.folder() / "scenes" / "small.json").lexically_normal());
  EXPECT_EQ(a.expect, Expectation::kPass);
  EXPECT_DOUBLE_EQ(a.thresholds.max_tilt_deg, validate::Thresholds{}.max_tilt_deg);
  EXPECT_EQ(b.seeds, (std::vector<std::uint64_t>{7}));
  EXPECT_EQ(b.profile, "paper");
  EXPECT_EQ(b.expect, Expectation::kKnownHard);
  EXPECT_DOUBLE_EQ(b.thresholds.max_tilt_deg, 2.5);
  EXPECT_EQ(suite.baseline_path, (folder.folder() / "baseline.json").lexically_normal());
}

TEST(Suite, BadInputNamesFileKeyAndWhatIsAccepted) {
  struct Bad {
    std::function<void(nlohmann::json&)> edit;
    std::vector<std::string> expected;  // substrings of the message
  };
  const std::vector<Bad> cases = {
      {[](auto& s) { s["colour"] = 1; }, {"suite.json", "unknown key 'colour'", "cases"}},
      {[](auto& s) { s["cases"][0]["sed"] = {1}; }, {"unknown key 'cases[0].sed'", "seeds"}},
      {[](auto& s) { s["cases"][0]["seeds"] = "1"; }, {"cases[0].seeds", "expected an array"}},
      {[](auto& s) { s["cases"][0]["seeds"] = nlohmann::json::array(); },
       {"cases[0].seeds", "non-empty"}},
      {[](auto& s) {
         s["cases"][0]["seeds"] = {3, 3};
       },
       {"cases[0].seeds", "distinct"}},
      {[](auto& s) { s["cases"][1]["name"] = "a"; }, {"cases[1].name", "not used by an earlier"}},
      {[](auto& s) { s["cases"][0]["name"] = "../up"; }, {"cases[0].name", "letters, digits"}},
      {[](auto& s) { s["cases"][0]["profile"] = "quick"; }, {"cases[0].profile", "\"paper\""}},
      {[](auto& s) { s["cases"][0]["expect"] = "hard"; }, {"cases[0].expect", "known-hard"}},
      {[](auto& s) { s["cases"][0]["scene"] = "scenes/none.json"; },
       {"cases[0].scene", "none.json"}},
      {[](auto& s) {
         s["defaults"]["thresholds"] = {{"tilt", 1}};
       },
       {"defaults.thresholds.tilt", "max_tilt_deg"}},
      {[](auto& s) { s["cases"][1]["thresholds"]["max_slip"] = -1; },
       {"cases[1].thresholds.max_slip", "a number >= 0"}},
      {[](auto& s) {
         s["defaults"].erase("seeds");
         s["cases"][0].erase("seeds");
       },
       {"cases[0].seeds' is missing"}},
      {[](auto& s) { s["cases"] = nlohmann::json::array(); }, {"'cases'", "non-empty"}},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    nlohmann::json suite = small_suite();
    cases[i].edit(suite);
    const std::string message = load_error(suite, "regress_bad_" + std::to_string(i));
    ASSERT_FALSE(message.empty()) << "case " << i << " loaded";
    for (const std::string& part : cases[i].expected) {
      EXPECT_NE(message.find(part), std::string::npos) << "case " << i << ": " << message;
    }
  }
}

TEST(Shard, ParsesOnlyKOverN) {
  EXPECT_EQ(parse_shard("2/4").index, 2);
  EXPECT_EQ(parse_shard("2/4").count, 4);
  EXPECT_EQ(parse_shard("1/1").text(), "1/1");
  for (const char* bad : {"0/2", "3/2", "1/0", "1", "a/b", "1/2/3", "-1/2", "1/ 2", ""}) {
    EXPECT_THROW(parse_shard(bad), InputError) << bad;
  }
}

TEST(Shard, ShardsPartitionTheRunsRoundRobin) {
  const Suite suite = load_suite(kRegression / "nightly.json");
  const std::vector<RunSpec> runs = enumerate_runs(suite);
  for (int count : {1, 2, 3, 7}) {
    std::vector<int> seen(runs.size(), 0);
    for (int k = 1; k <= count; ++k) {
      const std::vector<RunSpec> shard = select_shard(runs, {k, count});
      EXPECT_EQ(shard.size(), select_shard(runs, {k, count}).size());  // deterministic
      const std::size_t expected = (runs.size() + static_cast<std::size_t>(count - k)) / count;
      EXPECT_EQ(shard.size(), expected) << k << "/" << count;
      for (const RunSpec& run : shard) {
        EXPECT_EQ(run.index % count, k - 1);
        ++seen[static_cast<std::size_t>(run.index)];
      }
    }
    for (int times : seen) EXPECT_EQ(times, 1) << "count " << count;
  }
}

// A suite description with two cases of two seeds, and runs for them.
SuiteInfo two_case_suite() {
  SuiteInfo suite;
  suite.name = "unit";
  suite.path = "/suites/unit.json";
  suite.baseline = "/suites/baseline.json";
  suite.cases = {{"a", "a.json", "fast", {1, 2}, Expectation::kPass, ""},
                 {"b", "b.json", "fast", {1, 2}, Expectation::kKnownHard, "hard"}};
  return suite;
}

RunResult run_of(int index, const std::string& case_name, std::uint64_t seed, bool passes,
                 double final_error) {
  RunResult run;
  run.index = index;
  run.case_name = case_name;
  run.seed = seed;
  run.planned = true;
  run.cpu_time_s = 0.1 * (index + 1);
  run.regrasps = index;
  run.validated = true;
  run.validation_passed = passes;
  run.metrics = {{validate::Metric::kFinalPositionError, final_error},
                 {validate::Metric::kFinalHeadingErrorDeg, 0.5},
                 {validate::Metric::kMaxPositionError, 2 * final_error},
                 {validate::Metric::kMaxHeadingErrorDeg, 1.0}};
  if (!passes) run.failed_checks = {"max_tilt_deg = 4 > 1 (segment 2, t = 3.00 s)"};
  run.folder = case_name + "/seed-" + std::to_string(seed);
  run.report = run.folder + "/report.html";
  run.snapshot = run.folder + "/snapshot-02-goal-top.png";
  return run;
}

RegressSummary full_summary() {
  RegressSummary summary;
  summary.suite = two_case_suite();
  summary.shards = {"1/1"};
  summary.runs = {run_of(0, "a", 1, true, 0.1), run_of(1, "a", 2, true, 0.3),
                  run_of(2, "b", 1, false, 0.2), run_of(3, "b", 2, true, 0.2)};
  return summary;
}

TEST(Summary, CaseMetricsComeFromTheRuns) {
  const std::vector<CaseSummary> cases = summarize_cases(full_summary());
  ASSERT_EQ(cases.size(), 2U);
  const CaseSummary& a = cases[0];
  EXPECT_TRUE(a.all_passed());
  EXPECT_DOUBLE_EQ(a.metrics.at(CaseMetric::kPlanningSuccessRate), 1.0);
  EXPECT_DOUBLE_EQ(a.metrics.at(CaseMetric::kValidationPassRate), 1.0);
  EXPECT_NEAR(a.metrics.at(CaseMetric::kMeanFinalPositionError), 0.2, 1e-12);
  EXPECT_DOUBLE_EQ(a.metrics.at(CaseMetric::kWorstFinalPositionError), 0.3);
  EXPECT_DOUBLE_EQ(a.metrics.at(CaseMetric::kWorstPositionError), 0.6);
  EXPECT_NEAR(a.metrics.at(CaseMetric::kCpuTimeP50), 0.15, 1e-12);
  EXPECT_DOUBLE_EQ(a.metrics.at(CaseMetric::kMeanRegrasps), 0.5);
  const CaseSummary& b = cases[1];
  EXPECT_FALSE(b.all_passed());
  EXPECT_DOUBLE_EQ(b.metrics.at(CaseMetric::kValidationPassRate), 0.5);
  ASSERT_FALSE(b.failure_causes.empty());
  EXPECT_EQ(b.failure_causes.front(), "max_tilt_deg (1)");
}

TEST(Summary, NoPlanLeavesErrorMetricsUnmeasured) {
  RegressSummary summary = full_summary();
  for (RunResult& run : summary.runs) {
    if (run.case_name != "a") continue;
    RunResult unplanned;
    unplanned.index = run.index;
    unplanned.case_name = "a";
    unplanned.seed = run.seed;
    unplanned.plan_reason = "max_iterations";
    run = unplanned;
  }
  const CaseSummary a = summarize_cases(summary)[0];
  EXPECT_DOUBLE_EQ(a.metrics.at(CaseMetric::kPlanningSuccessRate), 0.0);
  EXPECT_EQ(a.metrics.count(CaseMetric::kValidationPassRate), 0U);
  EXPECT_EQ(a.metrics.count(CaseMetric::kWorstPositionError), 0U);
  EXPECT_EQ(a.failure_causes.front(), "no plan (max_iterations) (2)");
}

TEST(Summary, PhysicsCheckRunsAddFirstTryReplaysAndOverhead) {
  RegressSummary summary = full_summary();
  EXPECT_EQ(summarize_cases(summary)[0].metrics.count(CaseMetric::kFirstTryPassRate), 0U);
  // Case a: one first-try pass (1 replay, overhead 1.25) and one repaired run (3 replays, 6.0).
  summary.runs[0].replays = 1;
  summary.runs[0].first_try_passed = true;
  summary.runs[0].physics_check_cpu_s = 2.5;
  summary.runs[0].replay_cpu_s = 2.0;
  summary.runs[1].replays = 3;
  summary.runs[1].physics_check_cpu_s = 12.0;
  summary.runs[1].replay_cpu_s = 2.0;
  const CaseSummary a = summarize_cases(summary)[0];
  EXPECT_DOUBLE_EQ(a.metrics.at(CaseMetric::kFirstTryPassRate), 0.5);
  EXPECT_DOUBLE_EQ(a.metrics.at(CaseMetric::kMeanReplays), 2.0);
  EXPECT_DOUBLE_EQ(a.metrics.at(CaseMetric::kPhysicsCheckOverheadP50), 1.25);
  EXPECT_DOUBLE_EQ(a.metrics.at(CaseMetric::kPhysicsCheckOverheadMax), 6.0);
  const SuiteReport report = make_report(summary, nullptr, "unit test");
  const RegressSummary back = parse_summary(report_to_json(report), "summary.json");
  EXPECT_EQ(back.runs[1].replays, 3);
  EXPECT_TRUE(back.runs[0].first_try_passed);
  EXPECT_DOUBLE_EQ(back.runs[1].physics_check_cpu_s, 12.0);
}

TEST(Summary, JsonRoundTripKeepsEveryRun) {
  const RegressSummary summary = full_summary();
  const SuiteReport report = make_report(summary, nullptr, "unit test");
  const RegressSummary back = parse_summary(report_to_json(report), "summary.json");
  EXPECT_EQ(back.suite.cases, summary.suite.cases);
  ASSERT_EQ(back.runs.size(), summary.runs.size());
  for (std::size_t i = 0; i < back.runs.size(); ++i) {
    EXPECT_EQ(back.runs[i].case_name, summary.runs[i].case_name);
    EXPECT_EQ(back.runs[i].metrics, summary.runs[i].metrics);
    EXPECT_EQ(back.runs[i].failed_checks, summary.runs[i].failed_checks);
    EXPECT_EQ(back.runs[i].report, summary.runs[i].report);
  }
  nlohmann::json tampered = report_to_json(report);
  tampered["runs"][0]["case"] = "c";
  EXPECT_THROW(parse_summary(tampered, "summary.json"), InputError);
  tampered = report_to_json(report);
  tampered["runs"][0]["extra"] = 1;
  EXPECT_THROW(parse_summary(tampered, "summary.json"), InputError);
}

Baseline baseline_of(const RegressSummary& summary) {
  return make_baseline(summary.suite.name, summarize_cases(summary), nullptr);
}

TEST(Baseline, SameRunHasNoRegression) {
  const RegressSummary summary = full_summary();
  const Comparison comparison =
      compare_with_baseline(summarize_cases(summary), baseline_of(summary));
  EXPECT_FALSE(comparison.regressed());
  EXPECT_TRUE(comparison.improvements.empty());
}

TEST(Baseline, NamesWhatRegressedAndByHowMuch) {
  const RegressSummary reference = full_summary();
  RegressSummary now = full_summary();
  now.runs[1].validation_passed = false;                             // a: pass rate 1 -> 0.5
  now.runs[0].metrics[validate::Metric::kFinalPositionError] = 0.1;  // unchanged
  now.runs[1].metrics[validate::Metric::kMaxPositionError] =
      5.0;  // a: worst position error 0.6 -> 5
  const Comparison comparison = compare_with_baseline(summarize_cases(now), baseline_of(reference));
  ASSERT_TRUE(comparison.regressed());
  std::set<CaseMetric> metrics;
  for (const MetricChange& change : comparison.regressions) {
    EXPECT_EQ(change.case_name, "a");
    metrics.insert(change.metric);
    if (change.metric == CaseMetric::kValidationPassRate) {
      EXPECT_DOUBLE_EQ(change.by, 0.5);
      EXPECT_EQ(change.describe(),
                "a: validation_pass_rate fell from 1 to 0.5 by 0.5 (tolerance 0)");
    }
    if (change.metric == CaseMetric::kWorstPositionError) {
      EXPECT_NEAR(change.by, 4.4, 1e-12);
    }
  }
  EXPECT_EQ(metrics, (std::set<CaseMetric>{CaseMetric::kValidationPassRate,
                                           CaseMetric::kWorstPositionError}));
}

TEST(Baseline, TolerancesAndImprovements) {
  const RegressSummary reference = full_summary();
  RegressSummary now = full_summary();
  now.runs[1].metrics[validate::Metric::kFinalPositionError] =
      0.4;                               // worst 0.3 -> 0.4, allowed 0.05 + 0.15
  now.runs[2].validation_passed = true;  // b: pass rate 0.5 -> 1
  Baseline baseline = baseline_of(reference);
  Comparison comparison = compare_with_baseline(summarize_cases(now), baseline);
  EXPECT_TRUE(comparison.regressions.empty());
  ASSERT_EQ(comparison.improvements.size(), 1U);
  EXPECT_EQ(comparison.improvements[0].metric, CaseMetric::kValidationPassRate);
  baseline.cases["a"].tolerances[CaseMetric::kWorstFinalPositionError] = {0.01, 0.0};
  comparison = compare_with_baseline(summarize_cases(now), baseline);
  ASSERT_EQ(comparison.regressions.size(), 1U);
  EXPECT_EQ(comparison.regressions[0].metric, CaseMetric::kWorstFinalPositionError);
  EXPECT_DOUBLE_EQ(comparison.regressions[0].allowed, 0.01);
}

TEST(Baseline, MissingMeasurementsAndRunsAreRegressions) {
  const RegressSummary reference = full_summary();
  RegressSummary now = full_summary();
  now.runs.pop_back();  // b is incomplete
  for (RunResult& run : now.runs) {
    if (run.case_name == "a") run.planned = false;
  }
  const Comparison comparison = compare_with_baseline(summarize_cases(now), baseline_of(reference));
  EXPECT_EQ(comparison.incomplete_cases, (std::vector<std::string>{"b (1 of 2 runs)"}));
  bool missing_validation = false;
  for (const MetricChange& change : comparison.regressions) {
    if (change.metric == CaseMetric::kValidationPassRate)
      missing_validation = !change.current.has_value();
  }
  EXPECT_TRUE(missing_validation);
}

TEST(CaseMetrics, TheTableHasEveryMetricOnceInOrderWithADistinctName) {
  std::set<std::string_view> names;
  for (std::size_t i = 0; i < case_metrics().size(); ++i) {
    const MetricDefinition& entry = case_metrics()[i];
    EXPECT_EQ(static_cast<std::size_t>(entry.metric), i);
    EXPECT_TRUE(names.insert(entry.name).second) << entry.name;
    ASSERT_NE(find_metric(entry.name), nullptr);
    EXPECT_EQ(find_metric(entry.name)->metric, entry.metric);
  }
  EXPECT_EQ(case_metrics().size(),
            static_cast<std::size_t>(CaseMetric::kPhysicsCheckOverheadMax) + 1);
  EXPECT_EQ(find_metric("planning_sucess_rate"), nullptr);
}

TEST(Baseline, FileRoundTripAndStrictReading) {
  Baseline baseline = baseline_of(full_summary());
  baseline.tolerances[CaseMetric::kCpuTimeP50] = {2.0, 0.5};
  baseline.cases["a"].tolerances[CaseMetric::kMeanRegrasps] = {1.0, 0.0};
  const Baseline back = parse_baseline(baseline_to_json(baseline), "baseline.json");
  EXPECT_EQ(back.suite, "unit");
  EXPECT_EQ(back.cases.at("a").metrics, baseline.cases.at("a").metrics);
  EXPECT_EQ(back.tolerance("a", CaseMetric::kMeanRegrasps), (Tolerance{1.0, 0.0}));
  EXPECT_EQ(back.tolerance("b", CaseMetric::kCpuTimeP50), (Tolerance{2.0, 0.5}));
  EXPECT_EQ(back.tolerance("b", CaseMetric::kMeanRegrasps),
            definition_of(CaseMetric::kMeanRegrasps).tolerance);
  // A regenerated baseline keeps the hand-tuned tolerances.
  const Baseline regenerated = make_baseline("unit", summarize_cases(full_summary()), &back);
  EXPECT_EQ(regenerated.tolerance("a", CaseMetric::kMeanRegrasps), (Tolerance{1.0, 0.0}));
  nlohmann::json bad = baseline_to_json(baseline);
  bad["cases"]["a"]["metrics"]["speed"] = 1;
  try {
    parse_baseline(bad, "baseline.json");
    FAIL() << "an unknown metric was accepted";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("cases.a.metrics.speed"), std::string::npos);
  }
  bad = baseline_to_json(baseline);
  bad["tolerances"]["cpu_time_p50_s"]["absolute"] = "1";
  EXPECT_THROW(parse_baseline(bad, "baseline.json"), InputError);
}

TEST(Merge, ShardsMergeIntoTheWholeSummary) {
  const RegressSummary whole = full_summary();
  RegressSummary first = whole;
  RegressSummary second = whole;
  first.shards = {"1/2"};
  second.shards = {"2/2"};
  first.runs = {whole.runs[0], whole.runs[2]};
  second.runs = {whole.runs[1], whole.runs[3]};
  const fs::path root = "/tmp/regress-merge-test";
  const RegressSummary merged =
      merge_summaries({{second, root / "shard-2"}, {first, root / "shard-1"}}, root / "merged");
  EXPECT_TRUE(merged.complete());
  ASSERT_EQ(merged.runs.size(), 4U);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(merged.runs[static_cast<std::size_t>(i)].index, i);
  EXPECT_EQ(merged.runs[0].report, "../shard-1/a/seed-1/report.html");
  EXPECT_EQ(merged.runs[1].folder, "../shard-2/a/seed-2");
  const Comparison comparison = compare_with_baseline(summarize_cases(merged), baseline_of(whole));
  EXPECT_FALSE(comparison.regressed());
}

TEST(Merge, RefusesOverlapsAndOtherSuites) {
  const RegressSummary whole = full_summary();
  EXPECT_THROW(merge_summaries({{whole, "x"}, {whole, "y"}}, "out"), InputError);
  RegressSummary other = whole;
  other.suite.cases[0].seeds = {1, 2, 3};
  other.runs.clear();
  EXPECT_THROW(merge_summaries({{whole, "x"}, {other, "y"}}, "out"), InputError);
  EXPECT_THROW(merge_summaries({}, "out"), InputError);
}

TEST(Outputs, TablesShowEveryCaseAndLinkReports) {
  const RegressSummary summary = full_summary();
  const Baseline baseline = baseline_of(summary);
  const SuiteReport report = make_report(summary, &baseline);
  const std::string md = report_markdown(report);
  EXPECT_NE(md.find("No regression"), std::string::npos) << md;
  EXPECT_NE(md.find("| a | pass | 2/2 | 2/2 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| b | known-hard | 2/2 |"), std::string::npos) << md;
  EXPECT_NE(md.find("fails (known hard)"), std::string::npos) << md;
  EXPECT_NE(md.find("b seed 1: validation failed: max_tilt_deg = 4 > 1"), std::string::npos);
  const std::string html = report_index_html(report);
  EXPECT_NE(html.find("<a href=\"a/seed-1/report.html\"><img src=\"a/seed-1/snapshot-02-goal"),
            std::string::npos);
  // A failing case shows its first failed run.
  RegressSummary failing = summary;
  failing.runs[1].validation_passed = false;
  const std::string failing_html = report_index_html(make_report(failing, &baseline));
  EXPECT_NE(failing_html.find("<a href=\"a/seed-2/report.html\"><img src=\"a/seed-2/snapshot"),
            std::string::npos);
  EXPECT_NE(failing_html.find("class=\"regression\""), std::string::npos);
  EXPECT_NE(html.find("b/seed-2/report.html"), std::string::npos);
  const nlohmann::json json = report_to_json(report);
  EXPECT_FALSE(json["comparison"]["regressed"].get<bool>());
  EXPECT_EQ(json["cases"][1]["status"], "fails (known hard)");
}

}  // namespace

namespace {

// Real plan-replay-validate runs of a short scene: the same results with one job or two.
TEST(Runner, ResultsDoNotDependOnJobs) {
  const SuiteFolder folder("regress_runner_jobs");
  const Suite suite =
      load_suite(folder.write({{"name", "jobs"},
                               {"defaults", {{"seeds", {1, 2}}, {"max_iterations", 2000}}},
                               {"cases", {{{"name", "slide"}, {"scene", "scenes/small.json"}}}}}));
  const std::vector<RunSpec> runs = enumerate_runs(suite);
  RunOptions options;
  options.snapshots = false;
  const std::vector<RunResult> one = run_suite(suite, runs, folder.folder() / "one", options);
  options.jobs = 2;
  int reported = 0;
  options.on_run = [&](const RunProgress& progress) {
    ++reported;
    EXPECT_EQ(progress.total, 2);
    EXPECT_EQ(progress.finished, reported);
  };
  const std::vector<RunResult> two = run_suite(suite, runs, folder.folder() / "two", options);
  EXPECT_EQ(reported, 2);
  ASSERT_EQ(one.size(), 2U);
  ASSERT_EQ(two.size(), 2U);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(one[i].index, static_cast<int>(i));
    EXPECT_TRUE(one[i].planned) << one[i].plan_reason;
    EXPECT_TRUE(one[i].validated) << one[i].error;
    EXPECT_EQ(one[i].waypoints, two[i].waypoints);
    EXPECT_EQ(one[i].validation_passed, two[i].validation_passed);
    // Everything but the replay's speed, which measures the machine.
    auto physics_one = one[i].metrics;
    auto physics_two = two[i].metrics;
    EXPECT_EQ(physics_one.erase(validate::Metric::kReplaySpeed), 1U);
    physics_two.erase(validate::Metric::kReplaySpeed);
    EXPECT_EQ(physics_one, physics_two);
    EXPECT_EQ(one[i].folder, "slide/seed-" + std::to_string(i + 1));
    EXPECT_TRUE(fs::exists(folder.folder() / "two" / two[i].folder / "plan.json"));
    EXPECT_TRUE(fs::exists(folder.folder() / "two" / two[i].folder / "validation.json"));
  }
}

TEST(Runner, CancelledRunsAreLeftOut) {
  const SuiteFolder folder("regress_runner_cancel");
  const Suite suite =
      load_suite(folder.write({{"name", "cancel"},
                               {"defaults", {{"seeds", {1}}}},
                               {"cases", {{{"name", "slide"}, {"scene", "scenes/small.json"}}}}}));
  const std::atomic<bool> cancel{true};
  RunOptions options;
  options.cancel = &cancel;
  EXPECT_TRUE(run_suite(suite, enumerate_runs(suite), folder.folder() / "out", options).empty());
}

// Bench and regress share one worker pool: an exception in a run stops the pool and reaches the
// caller with its message (the command line then exits 3 with it).
TEST(Runner, AnExceptionInARunReachesTheCallerWithItsMessage) {
  const SuiteFolder folder("regress_runner_exception");
  const Suite suite =
      load_suite(folder.write({{"name", "exception"},
                               {"defaults", {{"seeds", {1, 2, 3}}, {"max_iterations", 50}}},
                               {"cases", {{{"name", "slide"}, {"scene", "scenes/small.json"}}}}}));
  RunOptions options;
  options.snapshots = false;
  options.jobs = 2;
  options.on_run = [](const RunProgress&) { throw std::runtime_error("run one broke"); };
  try {
    run_suite(suite, enumerate_runs(suite), folder.folder() / "out", options);
    ADD_FAILURE() << "run_suite returned although a run threw";
  } catch (const std::runtime_error& error) {
    EXPECT_STREQ(error.what(), "run one broke");
  }
}

TEST(Outputs, TheIndexShowsPassRatesAgainstTheBaselineAndLinksEveryFailedRun) {
  const RegressSummary summary = full_summary();
  const Baseline baseline = baseline_of(summary);
  RegressSummary now = summary;
  now.runs[1].validation_passed = false;  // a: validation pass rate 1 -> 0.5
  now.runs[1].failed_checks = {"max_slip = 0.4 > 0.25 (segment 1, t = 2.00 s)"};
  now.runs[2].validation_passed = true;  // b: 0.5 -> 1
  const std::string html = report_index_html(make_report(now, &baseline));
  const std::size_t trends = html.find("<h2>Pass rates against the baseline</h2>");
  ASSERT_NE(trends, std::string::npos);
  const std::string trend_table = html.substr(trends, html.find("<h2>Failed runs</h2>") - trends);
  EXPECT_NE(trend_table.find("0.5 (baseline 1, ▼ -0.5)"), std::string::npos) << trend_table;
  EXPECT_NE(trend_table.find("1 (baseline 0.5, ▲ +0.5)"), std::string::npos) << trend_table;
  EXPECT_NE(trend_table.find("1 (baseline 1, = )"), std::string::npos) << trend_table;
  const std::string failures = html.substr(html.find("<h2>Failed runs</h2>"));
  EXPECT_NE(failures.find("<a href=\"a/seed-2/report.html\">a seed 2</a>: validation failed: "
                          "max_slip = 0.4 &gt; 0.25"),
            std::string::npos)
      << failures;
  EXPECT_EQ(failures.find("b seed 1"), std::string::npos) << "a passing run listed as failed";
  // Without a baseline the index says why there are no trends.
  const std::string alone = report_index_html(make_report(now, nullptr, "a shard"));
  EXPECT_NE(alone.find("No baseline to compare with (a shard)"), std::string::npos);
}

}  // namespace
