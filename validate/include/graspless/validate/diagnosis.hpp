#pragma once

#include <nlohmann/json_fwd.hpp>
#include <span>

#include "graspless/model/json_reader.hpp"
#include "graspless/model/plan.hpp"
#include "graspless/motion/schedule.hpp"
#include "graspless/motion/trace.hpp"
#include "graspless/validate/validate.hpp"

namespace graspless::validate {

// The first failed check (by when its value first went over), the state of every finger then
// against the step check's prediction, and a classification with its evidence:
// - execution: the failure falls outside a move (settling, a regrasp, the final hold), the
//   replay reports a jam, or a finger hit the object harder than its predicted range allows
//   within the first second of a move;
// - threshold: the value is within 20 % of its threshold and every engaged finger's force
//   stayed within its predicted range (with a tolerance of 5 % of the finger limit);
// - model: otherwise; the evidence names the finger whose force left its predicted range first,
//   or says that the forces stayed as predicted while the object drifted.
// `checks` must hold at least one failed check.
Diagnosis diagnose(const Plan& plan, const motion::Trace& trace, const motion::Schedule& schedule,
                   std::span<const Check> checks);

nlohmann::json diagnosis_to_json(const Diagnosis& diagnosis);
Diagnosis parse_diagnosis(const JsonNode& node);

}  // namespace graspless::validate
