#pragma once

#include "graspless/model/plan.hpp"
#include "graspless/motion/trace.hpp"
#include "graspless/validate/validate.hpp"

namespace graspless::physics_check {

struct CheckedTrace {
  motion::SerializedTrace file;
  validate::Validation validation;
};

// Validates a fresh replay and serialises it for its file at once, on two cores: the
// validation's digest is the file's.
CheckedTrace validate_and_serialize(const Plan& plan, const motion::Trace& trace,
                                    const validate::Thresholds& thresholds);

}  // namespace graspless::physics_check
