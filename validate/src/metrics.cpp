#include "graspless/validate/metrics.hpp"

#include <array>
#include <cassert>

namespace graspless::validate {
namespace {

constexpr std::array<std::string_view, kMetricCount> kNames = {
    "max_position_error",
    "max_heading_error_deg",
    "max_tilt_deg",
    "max_roll_deg",
    "max_pitch_deg",
    "max_lift",
    "final_position_error",
    "final_heading_error_deg",
    "max_slip",
    "max_friction_use",
    "max_position_finger_force",
    "max_force_finger_force",
    "max_contact_loss_s",
    "max_force_tracking_rms",
    "blow_up",
    "replay_incomplete",
    "sim_time_s",
    "replay_speed",
    "trace_uncovered_s",
    "segments_without_samples",
    "max_negative_force",
    "mode_mismatches",
    "plan_unchecked",
};

}  // namespace

std::string_view metric_name(Metric metric) {
  const auto index = static_cast<std::size_t>(metric);
  assert(index < kNames.size());
  return kNames[index];
}

std::optional<Metric> metric_from_name(std::string_view name) {
  for (std::size_t i = 0; i < kNames.size(); ++i) {
    if (kNames[i] == name) return static_cast<Metric>(i);
  }
  return std::nullopt;
}

}  // namespace graspless::validate
