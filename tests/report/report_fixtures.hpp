#pragma once

#include "graspless/model/plan.hpp"
#include "graspless/motion/trace.hpp"

namespace graspless::report::testing {

// The reference box pushed 3 units along +x by two fingers on its -x face, a regrasp to two
// fingers on its -y face and a push of 2 units along +y. About 13 s at the replay's timing.
Plan push_regrasp_push_plan();

// A trace as a replay would record it at 100 Hz, made from the plan's schedule without physics:
// the simulated object trails the plan by `lag` in x (growing linearly to it by the end) and
// every finger presses with the commanded force (force control) or 4 (position control).
motion::Trace synthetic_trace(const Plan& plan, double lag = 0.2);

}  // namespace graspless::report::testing
