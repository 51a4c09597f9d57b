#pragma once

#include <filesystem>
#include <map>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "graspless/model/plan.hpp"
#include "graspless/sim/trace.hpp"
#include "graspless/validate/diagnosis_types.hpp"

namespace graspless::validate {

// Pass thresholds of SPEC 7. All defaults live here. Angles in degrees, lengths in scene units,
// forces relative as stated.
struct Thresholds {
  double final_position_error = 0.5;
  double final_heading_error_deg = 2.0;
  double max_position_error = 1.0;
  double max_heading_error_deg = 3.0;
  double max_tilt_deg = 1.0;
  // SPEC 7 lists lift among the comparisons without a number; a tenth of a unit clears Bullet's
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
  std::map<std::string, double> metrics;
  std::vector<Check> checks;
  std::optional<Diagnosis> diagnosis;  // of a failed validation: what failed first, and why

  std::vector<Check> failed_checks() const;
};

// Compares a trace with its plan at the same times (SPEC 7). The planned motion is rebuilt from
// the plan with the trace's schedule options; a trace whose segments do not match the plan throws
// InputError. A blow-up or an incomplete replay is a failed check.
Validation validate_trace(const Plan& plan, const sim::Trace& trace,
                          const Thresholds& thresholds = {});

// validation.json of SPEC 7.
nlohmann::json validation_to_json(const Validation& validation);
Validation parse_validation(const nlohmann::json& json, std::string_view source);
Validation load_validation(const std::filesystem::path& path);
void save_validation(const Validation& validation, const std::filesystem::path& path);

// One line per failed check ("max_tilt_deg = 4.2 > 1 (segment 1, t = 3.21 s)"), for terminals.
std::string describe_failures(const Validation& validation);

}  // namespace graspless::validate
