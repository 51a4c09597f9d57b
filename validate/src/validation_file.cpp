// validation.json: writing and reading a Validation (docs/formats.md).
#include <climits>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "graspless/model/atomic_file.hpp"
#include "graspless/model/json_reader.hpp"
#include "graspless/model/version.hpp"
#include "graspless/validate/diagnosis.hpp"
#include "graspless/validate/validate.hpp"

namespace graspless::validate {

using nlohmann::json;

namespace {

constexpr const char* kValidationFormat = "graspless-validation";
// Version 2 added "format", "version", "graspless_version" and the plan and trace digests.
constexpr int kValidationVersion = 2;

// JSON has no NaN or infinity; such values are written as null and read back as NaN.
json number_or_null(double value) { return std::isfinite(value) ? json(value) : json(nullptr); }

double number_or_nan(const JsonNode& node) {
  if (node.raw().is_null()) return std::numeric_limits<double>::quiet_NaN();
  return node.number();
}

Check check_from(const JsonNode& node) {
  Check check;
  check.name = node.child("name").string();
  check.value = number_or_nan(node.child("value"));
  check.threshold = number_or_nan(node.child("threshold"));
  check.passed = node.child("passed").boolean();
  check.segment = static_cast<int>(node.child("segment").integer(INT_MIN, INT_MAX));
  check.time = node.child("time").number();
  if (auto first = node.optional_child("first_failure")) {
    check.first_segment = static_cast<int>(first->child("segment").integer(INT_MIN, INT_MAX));
    check.first_time = first->child("time").number();
  }
  return check;
}

}  // namespace

json metrics_to_json(const std::map<Metric, double>& metrics) {
  json out = json::object();
  for (const auto& [metric, value] : metrics) {
    out[std::string(metric_name(metric))] = number_or_null(value);
  }
  return out;
}

std::map<Metric, double> metrics_from_json(const JsonNode& node) {
  if (!node.raw().is_object()) node.fail("an object of name: number");
  std::map<Metric, double> metrics;
  for (const auto& [name, value] : node.raw().items()) {
    const std::optional<Metric> metric = metric_from_name(name);
    if (!metric) node.child(name).fail("the name of a validation metric (docs/formats.md)");
    metrics[*metric] = number_or_nan(node.child(name));
  }
  return metrics;
}

json validation_to_json(const Validation& validation) {
  const json metrics = metrics_to_json(validation.metrics);
  json checks = json::array();
  for (const Check& c : validation.checks) {
    checks.push_back({{"name", c.name},
                      {"value", number_or_null(c.value)},
                      {"threshold", number_or_null(c.threshold)},
                      {"passed", c.passed},
                      {"segment", c.segment},
                      {"time", c.time}});
    if (c.first_time) {
      checks.back()["first_failure"] = {{"segment", c.first_segment}, {"time", *c.first_time}};
    }
  }
  json out = {{"format", kValidationFormat},
              {"version", kValidationVersion},
              {"graspless_version", version_string()},
              {"plan_digest", validation.plan_digest},
              {"trace_digest", validation.trace_digest},
              {"passed", validation.passed},
              {"metrics", metrics},
              {"checks", checks}};
  if (validation.diagnosis) out["diagnosis"] = diagnosis_to_json(*validation.diagnosis);
  return out;
}

Validation parse_validation(const json& document, std::string_view source) {
  const JsonNode top(document, std::string(source), "");
  Validation validation;
  // Version 1 files have no "format" key (and no digests); they are still read.
  if (top.has("format")) {
    if (top.child("format").string() != kValidationFormat) {
      top.child("format").fail("\"graspless-validation\"");
    }
    top.child("version").integer(kValidationVersion, kValidationVersion);
    validation.plan_digest = top.child("plan_digest").string();
    validation.trace_digest = top.child("trace_digest").string();
  }
  validation.passed = top.child("passed").boolean();
  validation.metrics = metrics_from_json(top.child("metrics"));
  const JsonNode checks = top.child("checks");
  for (std::size_t i = 0; i < checks.array_size(); ++i) {
    validation.checks.push_back(check_from(checks.element(i)));
  }
  if (auto diagnosis = top.optional_child("diagnosis")) {
    validation.diagnosis = parse_diagnosis(*diagnosis);
  }
  return validation;
}

Validation load_validation(const std::filesystem::path& path) {
  return parse_validation(read_json_file(path), path.string());
}

void save_validation(const Validation& validation, const std::filesystem::path& path) {
  write_file_atomically(path, validation_to_json(validation).dump(2) + "\n");
}

}  // namespace graspless::validate
