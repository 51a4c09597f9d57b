#include "report_fixtures.hpp"

#include <cmath>

#include "graspless/motion/schedule.hpp"
#include "test_plans.hpp"

namespace graspless::report::testing {

Plan push_regrasp_push_plan() {
  const Scene scene = test::reference_box_scene();
  Plan plan =
      test::straight_plan(scene, {20.0, 30.0, 0.0}, {3.0, 0.0, 0.0},
                          {{.face = 1, .u = -1.5, .v = -3.0}, {.face = 1, .u = 1.5, .v = -3.0}});
  test::append_regrasp_and_move(
      plan, {{.face = 3, .u = -1.5, .v = -3.0}, {.face = 3, .u = 1.5, .v = -3.0}}, {0.0, 2.0, 0.0});
  plan.seed = 7;
  plan.stats.cpu_time_s = 0.25;
  plan.stats.samples = 12;
  return plan;
}

motion::Trace synthetic_trace(const Plan& plan, double lag) {
  motion::Trace trace;
  trace.plan_digest = plan_digest(plan);
  const motion::Schedule schedule(plan, trace.schedule);
  trace.segments = schedule.segments();
  trace.finger_count = schedule.slot_count();
  const double duration = schedule.duration();
  const int count = static_cast<int>(std::floor(duration * trace.sample_rate)) + 1;
  for (int i = 0; i < count; ++i) {
    const double t = i / trace.sample_rate;
    motion::TraceSample sample;
    sample.time = t;
    sample.segment = schedule.segment_at(t);
    sample.planned = motion::Pose6::planar(schedule.planned_pose(t));
    sample.simulated = sample.planned;
    sample.simulated.x -= lag * t / duration;
    for (int slot = 0; slot < schedule.slot_count(); ++slot) {
      const motion::FingerTarget target = schedule.finger_target(slot, t);
      motion::FingerSample finger;
      finger.phase = target.phase;
      if (target.finger) finger.mode = target.finger->control.mode;
      finger.center = target.center;
      finger.in_contact = target.phase == motion::FingerPhase::kEngaged;
      finger.contact_fraction = finger.in_contact ? 1.0 : 0.0;
      if (target.force_controlled()) {
        finger.commanded_force = target.normal_force;
        finger.normal_force = target.normal_force;
      } else if (finger.in_contact) {
        finger.normal_force = 4.0;
      }
      sample.fingers.push_back(finger);
    }
    trace.samples.push_back(sample);
  }
  trace.completed = true;
  trace.stats.sim_time_s = trace.samples.back().time;
  trace.stats.wall_time_s = 1.0;
  trace.stats.ticks =
      static_cast<std::int64_t>(std::llround(trace.stats.sim_time_s / trace.time_step));
  return trace;
}

}  // namespace graspless::report::testing
