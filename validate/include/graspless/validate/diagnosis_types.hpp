#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "graspless/model/control.hpp"

namespace graspless::validate {

// Why a validation failed, as far as the trace and the plan can tell.
enum class FailureClass {
  kModel,      // the step was accepted but physics moved or loaded the fingers differently
  kExecution,  // an impact on approach, a jam, a regrasp or the controller
  kThreshold,  // a near miss: the forces stayed as predicted and the value is just over
};
const char* to_string(FailureClass failure);
std::optional<FailureClass> failure_class_from_string(std::string_view text);

// One finger slot at the moment of the first failure.
struct FingerAtFailure {
  std::string phase;  // absent, lift, travel, approach, engaged
  std::optional<ControlMode> mode;
  bool in_contact = false;
  double measured_normal_force = 0.0;
  std::optional<double> commanded_force;
  // The step check's range for this finger at that step (see PlannedFinger::force_range).
  std::optional<std::array<double, 2>> predicted_range;
};

struct Diagnosis {
  std::string check;  // the failed check that went over first
  double time = 0.0;
  int segment = 0;
  std::string segment_kind;  // settle, move, regrasp, hold
  int waypoint = -1;         // the plan waypoint of the step at that time (moves)
  std::vector<FingerAtFailure> fingers;
  FailureClass classification = FailureClass::kModel;
  std::string evidence;  // one sentence a person can check against the trace
};

}  // namespace graspless::validate
