#include "graspless/validate/validate.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>

#include "graspless/motion/schedule.hpp"
#include "graspless/sim/replay.hpp"
#include "test_plans.hpp"

namespace graspless::validate {
namespace {

using motion::FingerPhase;
using motion::FingerSample;
using motion::Schedule;
using motion::SegmentKind;
using motion::Trace;
using motion::TraceSample;

const std::vector<FingerLocation> kPinch = {{0, 0.0, -2.0}, {1, 0.0, -2.0}};

Plan pinch_plan() {
  return test::straight_plan(test::reference_box_scene(), {30.0, 30.0, 0.0}, {0.0, 2.0, 0.0},
                             kPinch);
}

// The trace of a perfect replay: the object exactly on the plan, fingers in contact with their
// commanded forces. `edit` may spoil each sample.
Trace perfect_trace(const Plan& plan, const std::function<void(TraceSample&)>& edit = {}) {
  const motion::ScheduleOptions options;
  const Schedule schedule(plan, options);
  Trace trace;
  trace.plan_digest = plan_digest(plan);
  trace.schedule = options;
  trace.finger_count = schedule.slot_count();
  trace.segments = schedule.segments();
  trace.completed = true;
  const double period = 1.0 / trace.sample_rate;
  const int count = static_cast<int>(std::floor(schedule.duration() / period)) + 1;
  for (int i = 0; i < count; ++i) {
    TraceSample s;
    s.time = i * period;
    s.segment = schedule.segment_at(s.time);
    s.planned = motion::Pose6::planar(schedule.planned_pose(s.time));
    s.simulated = s.planned;
    for (int slot = 0; slot < schedule.slot_count(); ++slot) {
      const motion::FingerTarget target = schedule.finger_target(slot, s.time);
      FingerSample f;
      f.phase = target.phase;
      f.center = target.center;
      if (target.finger) f.mode = target.finger->control.mode;
      const bool engaged = target.phase == FingerPhase::kEngaged;
      f.in_contact = engaged;
      f.contact_fraction = engaged ? 1.0 : 0.0;
      if (target.force_controlled()) {
        f.commanded_force = target.normal_force;
        f.normal_force = target.normal_force;
      } else if (engaged) {
        f.normal_force = 37.0;
      }
      f.tangential_force = 0.1 * f.normal_force;
      s.fingers.push_back(f);
    }
    if (edit) edit(s);
    trace.samples.push_back(s);
  }
  trace.stats.sim_time_s = schedule.duration();
  trace.stats.wall_time_s = 0.1;
  trace.stats.ticks = static_cast<std::int64_t>(schedule.duration() * 1000);
  return trace;
}

const Check* find_check(const Validation& v, const std::string& name) {
  for (const Check& c : v.checks) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

std::vector<std::string> failed_names(const Validation& v) {
  std::vector<std::string> names;
  for (const Check& c : v.failed_checks()) names.push_back(c.name);
  return names;
}

bool has(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

const motion::Segment& move_segment(const Trace& trace) {
  for (const auto& s : trace.segments) {
    if (s.kind == SegmentKind::kMove) return s;
  }
  throw std::logic_error("no move segment");
}

TEST(Validate, PerfectTracePassesWithEveryMetric) {
  const Plan plan = pinch_plan();
  const Validation v = validate_trace(plan, perfect_trace(plan));
  EXPECT_TRUE(v.passed) << describe_failures(v);
  // Every metric is measured.
  for (int m = 0; m < kMetricCount; ++m) {
    EXPECT_TRUE(v.metrics.count(static_cast<Metric>(m))) << metric_name(static_cast<Metric>(m));
  }
  EXPECT_NEAR(v.metrics.at(Metric::kFinalPositionError), 0.0, 1e-9);
  EXPECT_NEAR(v.metrics.at(Metric::kMaxFrictionUse), 0.1 / 0.7, 1e-9);
  ASSERT_TRUE(find_check(v, "contact_loss_s_finger_0"));
  ASSERT_TRUE(find_check(v, "force_tracking_rms_finger_0"));
  EXPECT_FALSE(find_check(v, "force_tracking_rms_finger_1"));  // a position finger
}

TEST(Validate, ShiftedObjectFailsPositionChecks) {
  const Plan plan = pinch_plan();
  const Validation v =
      validate_trace(plan, perfect_trace(plan, [](TraceSample& s) { s.simulated.x += 2.0; }));
  EXPECT_FALSE(v.passed);
  const auto failed = failed_names(v);
  EXPECT_TRUE(has(failed, "max_position_error"));
  EXPECT_TRUE(has(failed, "final_position_error"));
  EXPECT_FALSE(has(failed, "max_heading_error_deg"));
  EXPECT_NEAR(v.metrics.at(Metric::kMaxPositionError), 2.0, 1e-9);
}

TEST(Validate, TiltLiftAndHeadingAreReportedWhereTheyHappen) {
  const Plan plan = pinch_plan();
  const Trace good = perfect_trace(plan);
  const double when = move_segment(good).start_time + 1.0;
  const Validation v = validate_trace(plan, perfect_trace(plan, [&](TraceSample& s) {
                                        if (std::abs(s.time - when) < 1e-9) {
                                          s.simulated.pitch = 2.0 * kPi / 180;
                                          s.simulated.z = 0.3;
                                          s.simulated.yaw += 4.0 * kPi / 180;
                                        }
                                      }));
  const Check* tilt = find_check(v, "max_tilt_deg");
  ASSERT_TRUE(tilt);
  EXPECT_FALSE(tilt->passed);
  EXPECT_NEAR(tilt->value, 2.0, 1e-9);
  EXPECT_NEAR(tilt->time, when, 1e-9);
  EXPECT_EQ(tilt->segment, move_segment(good).index);
  const auto failed = failed_names(v);
  EXPECT_TRUE(has(failed, "max_lift"));
  EXPECT_TRUE(has(failed, "max_heading_error_deg"));
  EXPECT_FALSE(has(failed, "final_heading_error_deg"));
}

TEST(Validate, ContactLossIsCountedPerFingerAndMove) {
  const Plan plan = pinch_plan();
  const Trace good = perfect_trace(plan);
  const auto& move = move_segment(good);
  // On the sample grid, with the window's ends half a sample off it (sample times are rounded).
  const double period = 1.0 / good.sample_rate;
  const double from = std::round((move.start_time + 0.5) / period) * period;
  const Validation v =
      validate_trace(plan, perfect_trace(plan, [&](TraceSample& s) {
                       if (s.time > from + period / 2 && s.time < from + 0.1 + period / 2)
                         s.fingers[1].contact_fraction = 0.0;
                     }));
  const Check* loss = find_check(v, "contact_loss_s_finger_1");
  ASSERT_TRUE(loss);
  EXPECT_FALSE(loss->passed);
  EXPECT_NEAR(loss->value, 0.1, 1e-6);
  EXPECT_EQ(loss->segment, move.index);
  EXPECT_NEAR(loss->time, from + 0.01, 1e-6);
  EXPECT_TRUE(find_check(v, "contact_loss_s_finger_0")->passed);
}

TEST(Validate, ForceTrackingIsRelativeToTheCommand) {
  const Plan plan = pinch_plan();
  const Validation close = validate_trace(plan, perfect_trace(plan, [](TraceSample& s) {
                                            if (s.fingers[0].commanded_force)
                                              s.fingers[0].normal_force *= 1.05;
                                          }));
  EXPECT_TRUE(find_check(close, "force_tracking_rms_finger_0")->passed);
  const Validation off = validate_trace(plan, perfect_trace(plan, [](TraceSample& s) {
                                          if (s.fingers[0].commanded_force)
                                            s.fingers[0].normal_force *= 0.8;
                                        }));
  const Check* tracking = find_check(off, "force_tracking_rms_finger_0");
  EXPECT_FALSE(tracking->passed);
  EXPECT_NEAR(tracking->value, 0.2, 1e-6);
}

TEST(Validate, PositionFingerForceAboveTheLimitFails) {
  const Plan plan = pinch_plan();
  const Validation v = validate_trace(plan, perfect_trace(plan, [](TraceSample& s) {
                                        if (s.fingers[1].normal_force > 0)
                                          s.fingers[1].normal_force = 55.0;
                                      }));
  const Check* limit = find_check(v, "max_position_finger_force");
  ASSERT_TRUE(limit);
  EXPECT_FALSE(limit->passed);
  EXPECT_DOUBLE_EQ(limit->threshold, 50.0);
}

TEST(Validate, BlowUpAndEarlyStopFail) {
  const Plan plan = pinch_plan();
  Trace trace = perfect_trace(plan);
  const double stop = move_segment(trace).start_time + 0.3;
  while (trace.samples.back().time > stop) trace.samples.pop_back();
  trace.completed = false;
  trace.stop_reason = "blow_up";
  trace.blow_up = motion::BlowUp{stop, move_segment(trace).index, "runaway object speed 30"};
  const Validation v = validate_trace(plan, trace);
  EXPECT_FALSE(v.passed);
  const Check* blow_up = find_check(v, "blow_up");
  ASSERT_TRUE(blow_up);
  EXPECT_FALSE(blow_up->passed);
  EXPECT_DOUBLE_EQ(blow_up->time, stop);
  EXPECT_EQ(blow_up->segment, move_segment(trace).index);
  EXPECT_TRUE(has(failed_names(v), "replay_incomplete"));
  EXPECT_TRUE(has(failed_names(v), "final_position_error"));
}

// The diagnosis names the check that failed first, the fingers then, and a class.
TEST(Diagnosis, ForceOutsideItsPredictedRangeIsAModelFailure) {
  const Plan plan = pinch_plan();
  ASSERT_TRUE(plan.path.back().fingers[1].force_range.has_value());
  EXPECT_TRUE(validate_trace(plan, perfect_trace(plan)).passed);
  EXPECT_FALSE(validate_trace(plan, perfect_trace(plan)).diagnosis.has_value());
  const Trace good = perfect_trace(plan);
  const auto& move = move_segment(good);
  const double from = move.start_time + 1.5;
  // The position finger unloads (physics picked another equilibrium), then loses contact.
  const Validation v = validate_trace(plan, perfect_trace(plan, [&](TraceSample& s) {
                                        if (s.time <= from) return;
                                        s.fingers[1].normal_force = 0.0;
                                        if (s.time > from + 0.5) {
                                          s.fingers[1].contact_fraction = 0;
                                          s.fingers[1].in_contact = false;
                                        }
                                      }));
  ASSERT_FALSE(v.passed);
  ASSERT_TRUE(v.diagnosis.has_value());
  EXPECT_EQ(v.diagnosis->check, "contact_loss_s_finger_1");
  EXPECT_EQ(v.diagnosis->segment, move.index);
  EXPECT_EQ(v.diagnosis->segment_kind, "move");
  EXPECT_EQ(v.diagnosis->classification, FailureClass::kModel);
  EXPECT_NE(v.diagnosis->evidence.find("finger 1"), std::string::npos) << v.diagnosis->evidence;
  ASSERT_EQ(v.diagnosis->fingers.size(), 2u);
  EXPECT_FALSE(v.diagnosis->fingers[1].in_contact);
  ASSERT_TRUE(v.diagnosis->fingers[1].predicted_range.has_value());
  EXPECT_GT((*v.diagnosis->fingers[1].predicted_range)[0], 1.0);
  // It survives the file.
  const Validation again = parse_validation(validation_to_json(v), "validation.json");
  ASSERT_TRUE(again.diagnosis.has_value());
  EXPECT_EQ(again.diagnosis->evidence, v.diagnosis->evidence);
  EXPECT_EQ(again.diagnosis->classification, FailureClass::kModel);
}

// A position finger that lets go while the move speeds up from rest, and is back in contact by
// cruise speed: the evidence names it from the moment of the failure.
TEST(Diagnosis, AFingerThatLetsGoBeforeCruiseSpeedIsNamed) {
  const Plan plan = pinch_plan();
  const Trace good = perfect_trace(plan);
  const auto& move = move_segment(good);
  const double from = move.start_time + 0.02;
  const double to = move.start_time + 0.15;
  const Validation v = validate_trace(plan, perfect_trace(plan, [&](TraceSample& s) {
                                        if (s.time <= from || s.time >= to) return;
                                        s.fingers[1].normal_force = 0.0;
                                        s.fingers[1].contact_fraction = 0;
                                        s.fingers[1].in_contact = false;
                                      }));
  ASSERT_TRUE(v.diagnosis.has_value());
  EXPECT_EQ(v.diagnosis->check, "contact_loss_s_finger_1");
  EXPECT_EQ(v.diagnosis->classification, FailureClass::kModel);
  const std::string& evidence = v.diagnosis->evidence;
  EXPECT_NE(evidence.find("finger 1 measured 0 N"), std::string::npos) << evidence;
  EXPECT_NE(evidence.find("below the move's cruise speed"), std::string::npos) << evidence;
}

TEST(Diagnosis, AStrikeAtTheStartOfAMoveIsExecution) {
  const Plan plan = pinch_plan();
  const Trace good = perfect_trace(plan);
  const auto& move = move_segment(good);
  const Validation v =
      validate_trace(plan, perfect_trace(plan, [&](TraceSample& s) {
                       if (s.time > move.start_time && s.time < move.start_time + 0.2)
                         s.fingers[1].normal_force = 400.0;
                     }));
  ASSERT_TRUE(v.diagnosis.has_value());
  EXPECT_EQ(v.diagnosis->check, "max_position_finger_force");
  EXPECT_EQ(v.diagnosis->classification, FailureClass::kExecution);
}

TEST(Diagnosis, ANearMissWithForcesAsPredictedIsAThreshold) {
  const Plan plan = pinch_plan();
  const double start = move_segment(perfect_trace(plan)).start_time;
  // The object drifts sideways during the move, by `drift` at most.
  const auto drifting = [&](double drift) {
    return perfect_trace(plan, [=](TraceSample& s) {
      s.simulated.x += drift * std::clamp((s.time - start) / 2.0, 0.0, 1.0);
    });
  };
  const Validation v = validate_trace(plan, drifting(1.1));
  ASSERT_TRUE(v.diagnosis.has_value());
  EXPECT_EQ(v.diagnosis->check, "max_position_error");
  EXPECT_EQ(v.diagnosis->classification, FailureClass::kThreshold);
  // Far over the threshold it is the model's.
  const Validation far = validate_trace(plan, drifting(3.0));
  ASSERT_TRUE(far.diagnosis.has_value());
  EXPECT_EQ(far.diagnosis->classification, FailureClass::kModel);
}

TEST(Validate, TraceOfAnotherPlanIsAnInputError) {
  const Plan plan = pinch_plan();
  const Plan longer =
      test::straight_plan(test::reference_box_scene(), {30.0, 30.0, 0.0}, {0.0, 3.0, 0.0}, kPinch);
  EXPECT_THROW(validate_trace(longer, perfect_trace(plan)), InputError);
  Trace empty = perfect_trace(plan);
  empty.samples.clear();
  EXPECT_THROW(validate_trace(plan, empty), InputError);
}

TEST(Validate, CustomThresholdsApply) {
  const Plan plan = pinch_plan();
  const Trace trace = perfect_trace(plan, [](TraceSample& s) { s.simulated.x += 0.3; });
  EXPECT_TRUE(validate_trace(plan, trace).passed);
  Thresholds strict;
  strict.max_position_error = 0.2;
  const Validation v = validate_trace(plan, trace, strict);
  EXPECT_EQ(failed_names(v), std::vector<std::string>{"max_position_error"});
}

TEST(ValidationFile, HasExactlyTheDocumentedKeysAndRoundTrips) {
  const Plan plan = pinch_plan();
  const Validation v =
      validate_trace(plan, perfect_trace(plan, [](TraceSample& s) { s.simulated.y += 0.7; }));
  const nlohmann::json j = validation_to_json(v);
  std::vector<std::string> keys;
  for (const auto& [key, value] : j.items()) keys.push_back(key);
  // A failed validation carries its diagnosis.
  EXPECT_EQ(keys, (std::vector<std::string>{"checks", "diagnosis", "format", "graspless_version",
                                            "metrics", "passed", "plan_digest", "trace_digest",
                                            "version"}));
  EXPECT_EQ(j["plan_digest"], plan_digest(plan));
  EXPECT_EQ(j["plan_digest"].get<std::string>().rfind("sha256:", 0), 0u);
  for (const auto& check : j["checks"]) {
    std::vector<std::string> check_keys;
    for (const auto& [key, value] : check.items()) check_keys.push_back(key);
    // A failed check also says where it first went over its threshold.
    std::vector<std::string> expected{"name", "passed", "segment", "threshold", "time", "value"};
    if (!check["passed"].get<bool>()) expected.insert(expected.begin(), "first_failure");
    EXPECT_EQ(check_keys, expected);
  }
  EXPECT_TRUE(j["metrics"]["max_slip"].is_number());

  const auto path = std::filesystem::temp_directory_path() / "graspless_validation_test.json";
  save_validation(v, path);
  const Validation loaded = load_validation(path);
  std::filesystem::remove(path);
  EXPECT_EQ(loaded.passed, v.passed);
  EXPECT_EQ(loaded.metrics, v.metrics);
  ASSERT_EQ(loaded.checks.size(), v.checks.size());
  EXPECT_EQ(loaded.checks[3].name, v.checks[3].name);
  EXPECT_EQ(loaded.checks[3].time, v.checks[3].time);

  nlohmann::json broken = j;
  broken["checks"][1]["passed"] = "yes";
  try {
    parse_validation(broken, "validation.json");
    FAIL();
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("validation.json"), std::string::npos);
    EXPECT_NE(std::string(error.what()).find("checks[1].passed"), std::string::npos);
  }

  // A metric no validation measures (here a misspelt one) is refused, naming it.
  nlohmann::json misspelt = j;
  misspelt["metrics"]["max_slipp"] = 0.1;
  try {
    parse_validation(misspelt, "validation.json");
    FAIL();
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("metrics.max_slipp"), std::string::npos)
        << error.what();
  }
}

// Files of the first version (no format, version or digests) are still read, so reports of old
// runs can be rendered again; a version newer than this build knows is refused, naming the key.
TEST(ValidationFile, TheFirstVersionIsReadAndANewerOneRefused) {
  const Plan plan = pinch_plan();
  const Validation v =
      validate_trace(plan, perfect_trace(plan, [](TraceSample& s) { s.simulated.y += 0.7; }));
  nlohmann::json first_version = validation_to_json(v);
  for (const char* key :
       {"format", "version", "plan_digest", "trace_digest", "graspless_version"}) {
    first_version.erase(key);
  }
  const Validation old = parse_validation(first_version, "old/validation.json");
  EXPECT_EQ(old.passed, v.passed);
  EXPECT_EQ(old.metrics, v.metrics);
  ASSERT_EQ(old.checks.size(), v.checks.size());
  EXPECT_TRUE(old.plan_digest.empty());
  EXPECT_TRUE(old.trace_digest.empty());

  nlohmann::json newer = validation_to_json(v);
  newer["version"] = newer["version"].get<int>() + 1;
  try {
    parse_validation(newer, "new/validation.json");
    FAIL() << "a newer validation file was read";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("new/validation.json"), std::string::npos);
    EXPECT_NE(std::string(error.what()).find("version"), std::string::npos);
  }
}

// A trace is checked before it is compared: what it claims must be what a replay of this plan
// can record.
TEST(TraceChecks, TraceOfAPlanWithTheSameStructureIsRefusedNamingBothDigests) {
  const Plan plan = pinch_plan();
  Plan other = plan;
  other.scene.friction.object_floor = 0.45;  // same segments and timing, another problem
  const Trace trace = perfect_trace(plan);
  try {
    validate_trace(other, trace);
    FAIL() << "a trace of another plan was accepted";
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find(plan_digest(plan)), std::string::npos) << message;
    EXPECT_NE(message.find(plan_digest(other)), std::string::npos) << message;
  }
}

TEST(TraceChecks, NegativeForcesFail) {
  const Plan plan = pinch_plan();
  const Trace trace = perfect_trace(plan, [](TraceSample& s) {
    if (s.time > 2.0 && s.time < 2.05) s.fingers[1].normal_force = -12.0;
  });
  const Validation v = validate_trace(plan, trace);
  EXPECT_FALSE(v.passed);
  EXPECT_EQ(failed_names(v), std::vector<std::string>{"max_negative_force"});
  EXPECT_DOUBLE_EQ(v.metrics.at(Metric::kMaxNegativeForce), 12.0);
  EXPECT_GT(find_check(v, "max_negative_force")->time, 2.0);
}

TEST(TraceChecks, SwappedModesFail) {
  const Plan plan = pinch_plan();
  const Trace trace = perfect_trace(plan, [](TraceSample& s) {
    for (FingerSample& f : s.fingers) {
      if (!f.mode) continue;
      f.mode = *f.mode == ControlMode::kForce ? ControlMode::kPosition : ControlMode::kForce;
    }
  });
  const Validation v = validate_trace(plan, trace);
  EXPECT_FALSE(v.passed);
  EXPECT_TRUE(has(failed_names(v), "mode_mismatches"));
  EXPECT_GT(v.metrics.at(Metric::kModeMismatches), 100.0);
}

TEST(TraceChecks, ATraceCutShortIsIncompleteEvenWhenItClaimsToBeComplete) {
  const Plan plan = pinch_plan();
  Trace trace = perfect_trace(plan);
  while (trace.samples.back().time > 0.09 + 1e-9) trace.samples.pop_back();
  ASSERT_TRUE(trace.completed);
  const Validation v = validate_trace(plan, trace);
  EXPECT_FALSE(v.passed);
  const auto failed = failed_names(v);
  EXPECT_TRUE(has(failed, "trace_uncovered_s"));
  EXPECT_TRUE(has(failed, "segments_without_samples"));
  EXPECT_NEAR(v.metrics.at(Metric::kTraceUncoveredS), Schedule(plan, {}).duration() - 0.09, 1e-9);
}

TEST(TraceChecks, AReplayOfAnUncheckedPlanNeverPasses) {
  const Plan plan = pinch_plan();
  Trace trace = perfect_trace(plan);
  trace.unchecked = true;
  const Validation v = validate_trace(plan, trace);
  EXPECT_EQ(failed_names(v), std::vector<std::string>{"plan_unchecked"});
}

TEST(TraceChecks, MalformedSamplesAreInputErrors) {
  const Plan plan = pinch_plan();
  Trace mislabelled = perfect_trace(plan);
  mislabelled.samples[150].segment = (mislabelled.samples[150].segment + 1) % 3;
  EXPECT_THROW(validate_trace(plan, mislabelled), InputError);

  Trace gap = perfect_trace(plan);
  gap.samples.erase(gap.samples.begin() + 100, gap.samples.begin() + 120);
  EXPECT_THROW(validate_trace(plan, gap), InputError);

  Trace late_start = perfect_trace(plan);
  late_start.samples.erase(late_start.samples.begin());
  EXPECT_THROW(validate_trace(plan, late_start), InputError);

  Trace odd_rate = perfect_trace(plan);
  odd_rate.sample_rate = 300.0;  // not a whole number of 1 ms steps
  EXPECT_THROW(validate_trace(plan, odd_rate), InputError);

  Trace beyond = perfect_trace(plan);
  TraceSample extra = beyond.samples.back();
  extra.time += 1.0;
  beyond.samples.push_back(extra);
  EXPECT_THROW(validate_trace(plan, beyond), InputError);
}

// The deliberately wrong plan of the cheap kind: a real replay checked against the same path
// shifted by 2 units.
TEST(Validate, ReplayAgainstAShiftedPathFails) {
  const Plan plan = test::straight_plan(test::reference_box_scene(), {30.0, 30.0, 0.0},
                                        {2.0, 0.0, 0.0}, {{1, -1.5, -3.0}, {1, 1.5, -3.0}});
  const Trace trace = sim::replay_plan(plan);
  const Validation good = validate_trace(plan, trace);
  EXPECT_TRUE(good.passed) << describe_failures(good);
  Plan shifted = plan;
  for (Waypoint& w : shifted.path) w.pose.y += 2.0;
  // The digest tells the two plans apart; relabelled, the comparison itself must fail.
  EXPECT_THROW(validate_trace(shifted, trace), InputError);
  Trace relabelled = trace;
  relabelled.plan_digest = plan_digest(shifted);
  const Validation v = validate_trace(shifted, relabelled);
  EXPECT_FALSE(v.passed);
  const auto failed = failed_names(v);
  EXPECT_TRUE(has(failed, "max_position_error"));
  EXPECT_TRUE(has(failed, "final_position_error"));
  EXPECT_NEAR(v.metrics.at(Metric::kFinalPositionError), 2.0, 0.01);
}

}  // namespace
}  // namespace graspless::validate
