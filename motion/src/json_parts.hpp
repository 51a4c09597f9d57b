#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string_view>
#include <vector>

#include "graspless/model/json_reader.hpp"
#include "graspless/motion/schedule.hpp"

// The pieces the trace file and the command-trajectory file share (trace.cpp).
namespace graspless::motion {

nlohmann::json schedule_to_json(const ScheduleOptions& options);
ScheduleOptions schedule_from(const JsonNode& node);
nlohmann::json segment_to_json(const Segment& segment);
Segment segment_from(const JsonNode& node);
// Segments numbered 0, 1, ... in order; an index out of order is an error naming it.
std::vector<Segment> segments_from(const JsonNode& node);
std::optional<FingerPhase> phase_from_string(std::string_view text);
// null reads as no mode.
std::optional<ControlMode> mode_from(const JsonNode& node);

}  // namespace graspless::motion
