#include "graspless/sim/replay.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "force_controller.hpp"
#include "graspless/model/body.hpp"
#include "graspless/model/thread_cpu_time.hpp"
#include "graspless/sim/bullet_world.hpp"
#include "replayer.hpp"

namespace graspless::sim {

Replayer::Replayer(const Plan& plan, const motion::CommandSource& commands,
                   const ReplayOptions& options, const ProgressCallback& progress)
    : plan_(plan),
      options_(options),
      progress_(progress),
      body_(plan.scene.object),
      schedule_(commands),
      world_(plan.scene, body_, plan.path.front().pose,
             WorldSettings{options.time_step, options.solver_iterations, options.finger_mass}),
      controller_(body_, plan.scene.fingers.radius, options.finger_mass, world_.gravity(),
                  options.gains, plan.scene.fingers.max_normal_force),
      slots_(static_cast<std::size_t>(schedule_.slot_count())) {
  if (!(options_.sample_rate > 0.0)) throw InputError("replay options: sample_rate must be > 0");
  for (int s = 0; s < schedule_.slot_count(); ++s) {
    Slot& slot = slots_[static_cast<std::size_t>(s)];
    slot.target = schedule_.finger_target(s, 0.0);
    world_.add_finger(slot.target.center, body_mode_for(slot.target));
  }
  world_.set_pre_tick_hook([this](BulletWorld&, double) { apply_forces(); });
}

namespace {

// The plan fixes x, y and yaw; the rigid model puts the object's base exactly on the floor, but
// Bullet's floor contact lets it ride some ten-thousandths above or below. Fingers that held the
// planned height against that would stretch their stiff friction ties vertically and press the
// object onto the floor (or lift it) with tens of newtons, an internal force the planner neither
// commands nor allows for. So the finger targets ride with the object's lowest base corner: that
// follows the contact's drift but not a tilt (where it stays on the floor), which the fingers
// must resist rather than follow.
Eigen::Vector3d height_offset(const ObjectState& object, const Body& body) {
  double lowest = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector2d& corner : body.footprint()) {
    lowest = std::min(lowest,
                      (object.object_to_world * Eigen::Vector3d(corner.x(), corner.y(), 0.0)).z());
  }
  return {0.0, 0.0, lowest};
}

}  // namespace

void Replayer::prepare_tick(double t_next) {
  const ObjectState object = world_.object_state();
  const Eigen::Vector3d offset = height_offset(object, body_);
  const Pose planned = schedule_.planned_pose(t_next);
  for (int s = 0; s < schedule_.slot_count(); ++s) {
    Slot& slot = slots_[static_cast<std::size_t>(s)];
    slot.target = schedule_.finger_target(s, t_next);
    slot.target.center += offset;
    if (options_.guarded_approach) guard_target(s, t_next, planned, object, offset);
    const FingerBodyMode mode = body_mode_for(slot.target);
    const FingerBodyMode previous = world_.finger_mode(s);
    if (mode != previous) {
      if (previous == FingerBodyMode::kDynamic && mode == FingerBodyMode::kKinematic &&
          slot.target.finger && options_.guarded_approach) {
        // Leaving force control, to hold a position or to lift off, a robot's finger starts from
        // where it is. Steered onto its planned path instead, it opened a gap as wide as the
        // object's drift, and the other fingers' rising press drove the object into it (a
        // triangular prism's position finger went from 0 to over 50 N in 0.1 s).
        hold_where_it_is(s, planned, offset);
        slot.target.center = slot.guard->stop_center;
        slot.handover_offset.setZero();
        slot.handover_start = t_next;
      } else if (previous == FingerBodyMode::kDynamic) {
        slot.handover_offset = world_.finger_state(s).center - slot.target.center;
        slot.handover_start = t_next;
      }
      world_.set_finger_mode(s, mode);
    }
    if (mode == FingerBodyMode::kDynamic) continue;
    const double blend_time = std::max(options_.schedule.lift_time, 0.05);
    const double remaining = 1.0 - motion::smoothstep((t_next - slot.handover_start) / blend_time);
    world_.set_finger_center(s, slot.target.center + remaining * slot.handover_offset);
  }
}

void Replayer::apply_forces() {
  const ObjectState object = world_.object_state();
  for (int s = 0; s < schedule_.slot_count(); ++s) {
    if (world_.finger_mode(s) != FingerBodyMode::kDynamic) continue;
    const Slot& slot = slots_[static_cast<std::size_t>(s)];
    world_.apply_finger_force(s, controller_.force(slot.target, world_.finger_state(s), object));
  }
}

void Replayer::measure_contacts() {
  for (int s = 0; s < schedule_.slot_count(); ++s) {
    Slot& slot = slots_[static_cast<std::size_t>(s)];
    const FingerContact contact = world_.finger_contact(s);
    slot.in_contact = contact.points > 0 && contact.min_distance <= options_.contact_tolerance;
    slot.last_normal_force = contact.normal_force;
    slot.contact_points = contact.points;
    slot.contact_distance = contact.min_distance;
    slot.normal_sum += contact.normal_force;
    slot.tangential_sum += contact.tangential_force;
    slot.friction_sum += contact.friction_on_object;
    slot.contact_ticks += slot.in_contact ? 1 : 0;
    slot.ticks += 1;
  }
}

std::optional<std::string> Replayer::blow_up_reason() const {
  const ObjectState object = world_.object_state();
  const Eigen::Vector3d origin = object.object_to_world.translation();
  if (!finite(origin) || !object.object_to_world.linear().allFinite() ||
      !finite(object.linear_velocity) || !finite(object.angular_velocity)) {
    return "non-finite object state";
  }
  const BlowUpLimits& limits = options_.limits;
  if (object.linear_velocity.norm() > limits.max_object_speed) {
    return "runaway object speed " + std::to_string(object.linear_velocity.norm());
  }
  if (object.angular_velocity.norm() > limits.max_object_angular_speed) {
    return "runaway object angular speed " + std::to_string(object.angular_velocity.norm());
  }
  const double margin = limits.field_margin * body_.footprint_radius();
  const Eigen::Vector2d& field = plan_.scene.field;
  if (origin.x() < -margin || origin.y() < -margin || origin.x() > field.x() + margin ||
      origin.y() > field.y() + margin) {
    return "object left the field";
  }
  const double height = body_.height();
  if (object.center_of_mass.z() < -height / 2 || object.center_of_mass.z() > 3 * height) {
    return "object left the floor (centre of mass at height " +
           std::to_string(object.center_of_mass.z()) + ")";
  }
  const double radius = plan_.scene.fingers.radius;
  const Eigen::Isometry3d world_to_object = object.object_to_world.inverse();
  for (int s = 0; s < schedule_.slot_count(); ++s) {
    const Eigen::Vector3d center = world_.finger_state(s).center;
    if (!finite(center)) return "non-finite state of finger " + std::to_string(s);
    if (world_.finger_mode(s) == FingerBodyMode::kGhost) continue;
    const double force = slots_[static_cast<std::size_t>(s)].last_normal_force;
    if (force > limits.max_finger_force_factor * plan_.scene.fingers.max_normal_force) {
      return "finger " + std::to_string(s) + " jammed (normal force " + std::to_string(force) + ")";
    }
    // Distance of the centre outside the convex object (exact on faces, a lower bound near edges,
    // where the chosen limit of half a radius stays clear of touching spheres).
    const Eigen::Vector3d p = world_to_object * center;
    double outside = -1e300;
    for (const Face& face : body_.faces()) {
      outside = std::max(outside, (p - face.center).dot(face.normal));
    }
    if (outside < radius * (1.0 - limits.max_finger_penetration)) {
      return "finger " + std::to_string(s) + " deep inside the object (" +
             std::to_string(radius - outside) + " of radius " + std::to_string(radius) + ")";
    }
  }
  return std::nullopt;
}

motion::FingerSample Replayer::sample_finger(int s, int segment, const ObjectState& object) {
  Slot& slot = slots_[static_cast<std::size_t>(s)];
  motion::FingerSample sample;
  sample.phase = slot.target.phase;
  sample.center = world_.finger_state(s).center;
  sample.in_contact = slot.in_contact;
  if (slot.ticks > 0) {
    sample.contact_fraction = static_cast<double>(slot.contact_ticks) / slot.ticks;
    sample.normal_force = slot.normal_sum / slot.ticks;
    sample.tangential_force = slot.tangential_sum / slot.ticks;
    sample.friction = slot.friction_sum / static_cast<double>(slot.ticks);
  }
  slot.normal_sum = slot.tangential_sum = 0.0;
  slot.friction_sum.setZero();
  slot.contact_ticks = slot.ticks = 0;
  if (!slot.target.finger) return sample;

  const PlannedFinger& finger = *slot.target.finger;
  sample.mode = finger.control.mode;
  if (finger.control.mode == ControlMode::kForce) sample.commanded_force = slot.target.normal_force;
  if (slot.reference_segment != segment || !(slot.reference_location == finger.location)) {
    slot.reference_segment = segment;
    slot.reference_location = finger.location;
    slot.reference_uv.reset();
  }
  if (slot.target.phase != motion::FingerPhase::kEngaged || !slot.in_contact) return sample;
  const Face& face = body_.face(finger.location.face);
  const Eigen::Vector3d p = object.object_to_world.inverse() * sample.center - face.center;
  const Eigen::Vector2d uv(p.dot(face.t1), p.dot(face.t2));
  if (!slot.reference_uv) slot.reference_uv = uv;
  sample.slip = uv - *slot.reference_uv;
  return sample;
}

motion::TraceSample Replayer::take_sample(double t) {
  motion::TraceSample sample;
  sample.time = t;
  sample.segment = schedule_.segment_at(t);
  sample.planned = motion::Pose6::planar(schedule_.planned_pose(t));
  const ObjectState object = world_.object_state();
  sample.simulated = pose6_of(object.object_to_world);
  for (int s = 0; s < schedule_.slot_count(); ++s) {
    sample.fingers.push_back(sample_finger(s, sample.segment, object));
  }
  return sample;
}

void Replayer::report_progress(double t, Clock::time_point started) {
  if (!progress_) return;
  ReplayProgress report;
  report.sim_time = t;
  report.duration = schedule_.duration();
  report.segment = schedule_.segment_at(t);
  report.segment_count = static_cast<int>(schedule_.segments().size());
  report.wall_time_s = std::chrono::duration<double>(Clock::now() - started).count();
  progress_(report);
}

motion::Trace Replayer::run() {
  const auto started = Clock::now();
  const double cpu_started = thread_cpu_seconds();
  const double dt = options_.time_step;
  const auto total_ticks = static_cast<std::int64_t>(std::ceil(schedule_.duration() / dt - 1e-9));
  const auto ticks_per_sample = std::max<std::int64_t>(
      1, static_cast<std::int64_t>(std::llround(1.0 / (options_.sample_rate * dt))));
  const auto ticks_per_report = std::max<std::int64_t>(
      1, static_cast<std::int64_t>(std::llround(options_.progress_interval_s / dt)));

  motion::Trace trace;
  trace.time_step = dt;
  trace.sample_rate = 1.0 / (static_cast<double>(ticks_per_sample) * dt);
  trace.solver_iterations = options_.solver_iterations;
  trace.contact_tolerance = options_.contact_tolerance;
  trace.schedule = options_.schedule;
  trace.finger_count = schedule_.slot_count();
  trace.segments = schedule_.segments();
  trace.samples.push_back(take_sample(0.0));

  std::int64_t tick = 0;
  while (tick < total_ticks) {
    const double t_next = static_cast<double>(tick + 1) * dt;
    prepare_tick(t_next);
    world_.step();
    ++tick;
    measure_contacts();
    if (const auto reason = blow_up_reason()) {
      trace.blow_up = motion::BlowUp{t_next, schedule_.segment_at(t_next), *reason};
      trace.stop_reason = "blow_up";
      break;
    }
    if (tick % ticks_per_sample == 0 || tick == total_ticks) {
      trace.samples.push_back(take_sample(t_next));
    }
    if (tick % ticks_per_report == 0) report_progress(t_next, started);
    if (options_.max_wall_time_s > 0.0 &&
        std::chrono::duration<double>(Clock::now() - started).count() > options_.max_wall_time_s) {
      trace.stop_reason = "wall_time_limit";
      break;
    }
  }
  trace.guarded_stops = std::move(guarded_stops_);
  trace.completed = tick == total_ticks && !trace.blow_up;
  if (trace.completed) trace.stop_reason.clear();
  trace.stats.ticks = tick;
  trace.stats.sim_time_s = static_cast<double>(tick) * dt;
  trace.stats.wall_time_s = std::chrono::duration<double>(Clock::now() - started).count();
  trace.stats.cpu_time_s = thread_cpu_seconds() - cpu_started;
  report_progress(trace.stats.sim_time_s, started);
  return trace;
}

namespace {

void require_replayable(const Plan& plan) {
  if (plan.path.empty()) throw InputError("plan: \"path\" is empty; nothing to replay");
  // A force controller limited to max_normal_force would press with less than the command and
  // replay some other plan; such a command is refused, never clamped.
  const double max_force = plan.scene.fingers.max_normal_force;
  for (std::size_t w = 0; w < plan.path.size(); ++w) {
    for (std::size_t f = 0; f < plan.path[w].fingers.size(); ++f) {
      const FingerControl& control = plan.path[w].fingers[f].control;
      if (control.mode != ControlMode::kForce) continue;
      if (!(control.normal_force >= 0.0 && control.normal_force <= max_force)) {
        throw InputError("key 'path[" + std::to_string(w) + "].fingers[" + std::to_string(f) +
                         "].normal_force': expected a command in [0, " + std::to_string(max_force) +
                         "] (the scene's max_normal_force), got " +
                         std::to_string(control.normal_force));
      }
    }
  }
}

}  // namespace

motion::Trace replay_plan(const Plan& plan, const ReplayOptions& options,
                          const ProgressCallback& progress) {
  require_replayable(plan);
  const motion::Schedule schedule(plan, options.schedule);
  Replayer replayer(plan, schedule, options, progress);
  motion::Trace trace = replayer.run();
  trace.plan_digest = plan_digest(plan);
  return trace;
}

motion::Trace replay_commands(const Plan& plan, const motion::CommandTrajectory& commands,
                              ReplayOptions options, const ProgressCallback& progress) {
  require_replayable(plan);
  if (commands.plan_digest() != plan_digest(plan)) {
    throw InputError("commands: key 'plan_digest': expected the plan's digest " +
                     plan_digest(plan) + ", got " + commands.plan_digest() +
                     " (the trajectory was exported from another plan)");
  }
  const double tick_rate = 1.0 / options.time_step;
  if (std::fabs(commands.rate_hz() - tick_rate) > 1e-9 * tick_rate) {
    throw InputError("commands: key 'rate_hz': expected the replay's tick rate " +
                     std::to_string(tick_rate) + " Hz, got " + std::to_string(commands.rate_hz()) +
                     " (export with --rate at the tick rate to replay the file)");
  }
  // The trace records the timing the commands were made with.
  options.schedule = commands.options();
  Replayer replayer(plan, commands, options, progress);
  motion::Trace trace = replayer.run();
  trace.plan_digest = plan_digest(plan);
  return trace;
}

}  // namespace graspless::sim
