#include "trace_samples.hpp"

#include <charconv>
#include <cmath>
#include <initializer_list>
#include <string_view>

namespace graspless::motion {
namespace {

// Shortest text that reads back as `value`. A negative zero keeps its sign only with a decimal
// point (JSON readers take "-0" for the integer 0); a non-finite value is null, as in any JSON.
void append_number(std::string& out, double value) {
  if (!std::isfinite(value)) {
    out += "null";
    return;
  }
  if (value == 0.0) {
    out += std::signbit(value) ? "-0.0" : "0";
    return;
  }
  char buffer[32];
  const auto written = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, written.ptr);
}

void append_integer(std::string& out, int value) {
  char buffer[16];
  const auto written = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, written.ptr);
}

void append_compact_array(std::string& out, std::initializer_list<double> values) {
  out += '[';
  bool first = true;
  for (const double v : values) {
    if (!first) out += ',';
    first = false;
    append_number(out, compact(v));
  }
  out += ']';
}

// Keys are fixed identifiers, and so are the phase and mode names: nothing to escape.
void append_key(std::string& out, std::string_view key) {
  out += '"';
  out += key;
  out += "\":";
}

void append_name(std::string& out, std::string_view name) {
  out += '"';
  out += name;
  out += '"';
}

void append_pose(std::string& out, const Pose6& p) {
  append_compact_array(out, {p.x, p.y, p.z, p.roll, p.pitch, p.yaw});
}

void append_finger(std::string& out, const FingerSample& f) {
  out += '{';
  append_key(out, "center");
  append_compact_array(out, {f.center.x(), f.center.y(), f.center.z()});
  out += ',';
  append_key(out, "commanded_force");
  if (f.commanded_force) {
    append_number(out, compact(*f.commanded_force));
  } else {
    out += "null";
  }
  out += ',';
  append_key(out, "contact_fraction");
  append_number(out, compact(f.contact_fraction));
  out += ',';
  append_key(out, "friction");
  append_compact_array(out, {f.friction.x(), f.friction.y(), f.friction.z()});
  out += ',';
  append_key(out, "in_contact");
  out += f.in_contact ? "true" : "false";
  out += ',';
  append_key(out, "mode");
  if (f.mode) {
    append_name(out, to_string(*f.mode));
  } else {
    out += "null";
  }
  out += ',';
  append_key(out, "normal_force");
  append_number(out, compact(f.normal_force));
  out += ',';
  append_key(out, "phase");
  append_name(out, to_string(f.phase));
  out += ',';
  append_key(out, "slip");
  append_compact_array(out, {f.slip.x(), f.slip.y()});
  out += ',';
  append_key(out, "tangential_force");
  append_number(out, compact(f.tangential_force));
  out += '}';
}

}  // namespace

// to_chars and from_chars round correctly, as printf("%.9g") and strtod do, at a fraction of
// their cost.
double compact(double value) {
  if (value == 0.0 || !std::isfinite(value)) return value;
  char buffer[32];
  const auto written =
      std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::general, 9);
  double rounded = value;
  std::from_chars(buffer, written.ptr, rounded);
  return rounded;
}

void append_samples_text(const std::vector<TraceSample>& samples, std::string& out) {
  // About 330 bytes per finger and 150 per sample besides.
  if (!samples.empty())
    out.reserve(out.size() + samples.size() * (150 + 330 * samples[0].fingers.size()));
  bool first = true;
  for (const TraceSample& s : samples) {
    if (!first) out += ',';
    first = false;
    out += "{\"fingers\":[";
    for (std::size_t i = 0; i < s.fingers.size(); ++i) {
      if (i > 0) out += ',';
      append_finger(out, s.fingers[i]);
    }
    out += "],";
    append_key(out, "planned");
    append_pose(out, s.planned);
    out += ',';
    append_key(out, "segment");
    append_integer(out, s.segment);
    out += ',';
    append_key(out, "simulated");
    append_pose(out, s.simulated);
    out += ',';
    append_key(out, "time");
    append_number(out, s.time);
    out += '}';
  }
}

}  // namespace graspless::motion
