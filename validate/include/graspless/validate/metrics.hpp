#pragma once

#include <map>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string_view>

#include "graspless/model/json_reader.hpp"

namespace graspless::validate {

// Every number a validation measures. validation.json writes each under its name
// (metric_name); nothing reads a metric by a spelled-out string, so a misspelt one cannot
// silently read as missing.
enum class Metric {
  kMaxPositionError,
  kMaxHeadingErrorDeg,
  kMaxTiltDeg,
  kMaxRollDeg,
  kMaxPitchDeg,
  kMaxLift,
  kFinalPositionError,
  kFinalHeadingErrorDeg,
  kMaxSlip,
  kMaxFrictionUse,
  kMaxPositionFingerForce,
  kMaxForceFingerForce,
  kMaxContactLossS,
  kMaxForceTrackingRms,
  kBlowUp,
  kReplayIncomplete,
  kSimTimeS,
  kReplaySpeed,
  kTraceUncoveredS,
  kSegmentsWithoutSamples,
  kMaxNegativeForce,
  kModeMismatches,
  kPlanUnchecked,
};
inline constexpr int kMetricCount = static_cast<int>(Metric::kPlanUnchecked) + 1;

// The name in validation.json and in the regression summaries, e.g. "max_slip".
std::string_view metric_name(Metric metric);
// The metric of a name; nothing for a name no metric has.
std::optional<Metric> metric_from_name(std::string_view name);

// {name: value, ...}, a value that is not finite as null.
nlohmann::json metrics_to_json(const std::map<Metric, double>& metrics);
// The inverse (null reads as NaN). Throws InputError naming the key for a name no metric has.
std::map<Metric, double> metrics_from_json(const JsonNode& node);

}  // namespace graspless::validate
