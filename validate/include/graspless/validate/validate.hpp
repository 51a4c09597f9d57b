#pragma once

#include <filesystem>
#include <functional>
#include <map>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "graspless/model/plan.hpp"
#include "graspless/motion/trace.hpp"
#include "graspless/validate/diagnosis_types.hpp"
#include "graspless/validate/metrics.hpp"

namespace graspless::validate {

// Pass thresholds. All defaults live here. Angles in degrees, lengths in scene units,
// forces relative as stated.
struct Thresholds {
  double final_position_error = 0.5;
  double final_heading_error_deg = 2.0;
  double max_position_error = 1.0;
  double max_heading_error_deg = 3.0;
  double max_tilt_deg = 1.0;
  // Lift has no published threshold; a tenth of a unit clears Bullet's
  // contact jitter by orders of magnitude and catches any real lift-off.
  double max_lift = 0.1;
  double max_slip = 0.25;
  double max_contact_loss_s = 0.05;      // per finger and move segment
  double max_force_tracking_rms = 0.10;  // RMS of (N - N_cmd) per move, relative to the command
  // Position-controlled fingers' normal force against the scene's max_normal_force times this.
  double position_force_factor = 1.0;
};

// Forces below this share of the scene's max_normal_force do not enter friction use (its ratio
// is meaningless for a finger that barely touches) and are the floor of the force-tracking
// denominator (a command of zero still has a meaningful absolute error).
inline constexpr double kSmallForceShare = 0.01;

struct Check {
  std::string name;
  double value = 0.0;
  double threshold = 0.0;
  bool passed = false;
  int segment = 0;  // where the value was reached (the worst sample)
  double time = 0.0;
  // A failed check: where its value first went over the threshold.
  std::optional<double> first_time;
  int first_segment = 0;
};

struct Validation {
  bool passed = false;
  // Of the plan and the trace compared (plan_digest(), trace_digest()); empty in files written
  // before digests were recorded.
  std::string plan_digest;
  std::string trace_digest;
  std::map<Metric, double> metrics;
  std::vector<Check> checks;
  std::optional<Diagnosis> diagnosis;  // of a failed validation: what failed first, and why

  std::vector<Check> failed_checks() const;
};

// Compares a trace with its plan at the same times. The planned motion is rebuilt from the plan
// with the trace's schedule options. A trace of another plan (its plan digest differs, or its
// segments do not match) or a malformed one (samples off the replay's clock or mislabelled)
// throws InputError. A well-formed trace that is incomplete or physically impossible (negative
// forces, modes other than the plan's), a blow-up, or a replay of an unchecked plan is a failed
// check: neither is ever a pass.
Validation validate_trace(const Plan& plan, const motion::Trace& trace,
                          const Thresholds& thresholds = {});
// The same with the trace's digest from `trace_digest`, called once after the checks: a caller
// that serialises the trace anyway (motion::serialize_trace) gives that file's digest instead of
// having it computed twice. It must return motion::trace_digest(trace).
Validation validate_trace(const Plan& plan, const motion::Trace& trace,
                          const std::function<std::string()>& trace_digest,
                          const Thresholds& thresholds = {});

// Throws InputError, naming both digests, unless `trace` was replayed from `plan`.
void require_trace_of_plan(const Plan& plan, const motion::Trace& trace);

// validation.json: the verdict, the metrics, every check, and the digests compared.
nlohmann::json validation_to_json(const Validation& validation);
Validation parse_validation(const nlohmann::json& json, std::string_view source);
Validation load_validation(const std::filesystem::path& path);
void save_validation(const Validation& validation, const std::filesystem::path& path);

// One line per failed check ("max_tilt_deg = 4.2 > 1 (segment 1, t = 3.21 s)"), for terminals.
std::string describe_failures(const Validation& validation);

}  // namespace graspless::validate
