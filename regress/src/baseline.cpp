#include "graspless/regress/baseline.hpp"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "graspless/model/atomic_file.hpp"
#include "graspless/model/json_reader.hpp"
#include "graspless/model/scene.hpp"

namespace graspless::regress {
namespace {

constexpr std::string_view kBaselineFormat = "graspless-regress-baseline";

// Comparisons of values that went through JSON and back must not flag rounding noise.
constexpr double kComparisonSlack = 1e-9;

CaseMetric known_metric(const JsonNode& node, const std::string& name) {
  if (const MetricDefinition* metric = find_metric(name)) return metric->metric;
  std::string accepted;
  for (const MetricDefinition& metric : case_metrics()) {
    accepted += (accepted.empty() ? "" : ", ") + std::string(metric.name);
  }
  throw InputError(node.source() + ": unknown key '" + node.key() + "." + name +
                   "' (accepted metrics: " + accepted + ")");
}

std::map<CaseMetric, Tolerance> parse_tolerances(const JsonNode& node) {
  if (!node.raw().is_object()) node.fail("an object of tolerances by metric");
  std::map<CaseMetric, Tolerance> tolerances;
  for (const auto& [name, unused] : node.raw().items()) {
    const CaseMetric metric = known_metric(node, name);
    const JsonNode entry = node.child(name);
    entry.require_object({"absolute", "relative"});
    Tolerance tolerance;
    if (auto v = entry.optional_child("absolute")) tolerance.absolute = v->non_negative();
    if (auto v = entry.optional_child("relative")) tolerance.relative = v->non_negative();
    tolerances[metric] = tolerance;
  }
  return tolerances;
}

Baseline::Case parse_case(const JsonNode& node) {
  node.require_object({"metrics", "tolerances"});
  Baseline::Case result;
  const JsonNode metrics = node.child("metrics");
  if (!metrics.raw().is_object()) metrics.fail("an object of metric values");
  for (const auto& [name, unused] : metrics.raw().items()) {
    result.metrics[known_metric(metrics, name)] = metrics.child(name).number();
  }
  if (auto v = node.optional_child("tolerances")) result.tolerances = parse_tolerances(*v);
  return result;
}

nlohmann::json tolerances_to_json(const std::map<CaseMetric, Tolerance>& tolerances) {
  nlohmann::json json = nlohmann::json::object();
  for (const auto& [metric, t] : tolerances) {
    json[std::string(case_metric_name(metric))] = {{"absolute", t.absolute},
                                                   {"relative", t.relative}};
  }
  return json;
}

std::string format_value(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", value);
  return text;
}

}  // namespace

Tolerance Baseline::tolerance(const std::string& case_name, CaseMetric metric) const {
  if (const auto c = cases.find(case_name); c != cases.end()) {
    if (const auto t = c->second.tolerances.find(metric); t != c->second.tolerances.end()) {
      return t->second;
    }
  }
  if (const auto t = tolerances.find(metric); t != tolerances.end()) return t->second;
  return definition_of(metric).tolerance;
}

Baseline parse_baseline(const nlohmann::json& json, std::string_view source) {
  const JsonNode root(json, std::string(source), "");
  root.require_object({"format", "version", "suite", "tolerances", "cases"});
  root.child("format").one_of({kBaselineFormat});
  root.child("version").integer(1, 1);
  Baseline baseline;
  baseline.suite = root.child("suite").string();
  if (auto v = root.optional_child("tolerances")) baseline.tolerances = parse_tolerances(*v);
  const JsonNode cases = root.child("cases");
  if (!cases.raw().is_object()) cases.fail("an object of cases by name");
  for (const auto& [name, unused] : cases.raw().items()) {
    baseline.cases[name] = parse_case(cases.child(name));
  }
  return baseline;
}

Baseline load_baseline(const std::filesystem::path& path) {
  return parse_baseline(read_json_file(path), path.string());
}

nlohmann::json baseline_to_json(const Baseline& baseline) {
  nlohmann::json cases = nlohmann::json::object();
  for (const auto& [name, c] : baseline.cases) {
    nlohmann::json entry = {{"metrics", case_metrics_to_json(c.metrics)}};
    if (!c.tolerances.empty()) entry["tolerances"] = tolerances_to_json(c.tolerances);
    cases[name] = entry;
  }
  return {{"format", kBaselineFormat},
          {"version", 1},
          {"suite", baseline.suite},
          {"tolerances", tolerances_to_json(baseline.tolerances)},
          {"cases", cases}};
}

void save_baseline(const Baseline& baseline, const std::filesystem::path& path) {
  write_file_atomically(path, baseline_to_json(baseline).dump(2) + "\n");
}

Baseline make_baseline(const std::string& suite, const std::vector<CaseSummary>& cases,
                       const Baseline* previous) {
  Baseline baseline;
  if (previous != nullptr) {
    baseline = *previous;
  } else {
    // A first baseline spells the default tolerances out, so they can be tuned in the file.
    for (const MetricDefinition& metric : case_metrics()) {
      baseline.tolerances[metric.metric] = metric.tolerance;
    }
  }
  baseline.suite = suite;
  for (const CaseSummary& c : cases) {
    Baseline::Case& entry = baseline.cases[c.info.name];
    entry.metrics = c.metrics;
  }
  return baseline;
}

std::string MetricChange::describe() const {
  if (!current) {
    return case_name + ": " + std::string(case_metric_name(metric)) + " was " +
           format_value(baseline) + ", now there is nothing to measure (no run got that far)";
  }
  return case_name + ": " + std::string(case_metric_name(metric)) +
         (*current > baseline ? " rose" : " fell") + " from " + format_value(baseline) + " to " +
         format_value(*current) + " by " + format_value(by) + " (tolerance " +
         format_value(allowed) + ")";
}

Comparison compare_with_baseline(const std::vector<CaseSummary>& cases, const Baseline& baseline) {
  Comparison comparison;
  for (const CaseSummary& c : cases) {
    if (!c.complete()) {
      comparison.incomplete_cases.push_back(c.info.name + " (" + std::to_string(c.runs) + " of " +
                                            std::to_string(c.runs_expected) + " runs)");
      continue;
    }
    const auto reference = baseline.cases.find(c.info.name);
    if (reference == baseline.cases.end()) {
      comparison.cases_without_baseline.push_back(c.info.name);
      continue;
    }
    for (const MetricDefinition& metric : case_metrics()) {
      const CaseMetric name = metric.metric;
      const auto base = reference->second.metrics.find(name);
      if (base == reference->second.metrics.end()) continue;
      MetricChange change;
      change.case_name = c.info.name;
      change.metric = name;
      change.baseline = base->second;
      change.tolerance = baseline.tolerance(c.info.name, name);
      change.allowed = change.tolerance.allowed(base->second);
      const auto now = c.metrics.find(name);
      if (now == c.metrics.end()) {
        comparison.regressions.push_back(change);
        continue;
      }
      change.current = now->second;
      const double worse = metric.better == Better::kHigher ? base->second - now->second
                                                            : now->second - base->second;
      change.by = std::abs(worse);
      if (worse > change.allowed + kComparisonSlack) comparison.regressions.push_back(change);
      if (-worse > change.allowed + kComparisonSlack) comparison.improvements.push_back(change);
    }
  }
  return comparison;
}

}  // namespace graspless::regress
