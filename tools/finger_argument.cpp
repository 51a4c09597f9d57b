#include "finger_argument.hpp"

#include <charconv>
#include <cmath>
#include <string>
#include <vector>

namespace graspless::cli {
namespace {

// Keeps empty fields, so "1,0,-3," is four fields (the last one empty) rather than three.
std::vector<std::string_view> split_fields(std::string_view text) {
  std::vector<std::string_view> fields;
  std::size_t begin = 0;
  while (true) {
    const std::size_t comma = text.find(',', begin);
    fields.push_back(text.substr(begin, comma == std::string_view::npos ? comma : comma - begin));
    if (comma == std::string_view::npos) return fields;
    begin = comma + 1;
  }
}

// std::from_chars accepts no blanks, no leading '+' and reports overflow (1e999), unlike stod.
template <typename Number>
bool parse_whole_field(std::string_view field, Number& value) {
  const char* end = field.data() + field.size();
  const auto [stop, error] = std::from_chars(field.data(), end, value);
  return error == std::errc() && stop == end;
}

// The value as the message shows it: control characters (a NUL would end the message) escaped.
std::string printable(std::string_view text) {
  std::string shown;
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte >= 0x20 && byte != 0x7f) {
      shown += c;
      continue;
    }
    constexpr char kHex[] = "0123456789abcdef";
    shown.append("\\x").append(1, kHex[byte >> 4]).append(1, kHex[byte & 0xf]);
  }
  return shown;
}

}  // namespace

FingerArgument parse_finger_argument(std::string_view text, const Body& body,
                                     const FingerSpec& fingers) {
  const std::string quoted = "option --finger '" + printable(text) + "'";
  const std::string usage = quoted + ": expected FACE,U,V[,MODE] with FACE an integer 0.." +
                            std::to_string(body.face_count() - 1) + " other than the bottom face " +
                            std::to_string(body.bottom_face()) +
                            ", U and V finite numbers and MODE position or force";
  const std::vector<std::string_view> fields = split_fields(text);
  if (fields.size() != 3 && fields.size() != 4) throw InputError(usage);
  FingerArgument finger;
  if (!parse_whole_field(fields[0], finger.location.face) ||
      !parse_whole_field(fields[1], finger.location.u) ||
      !parse_whole_field(fields[2], finger.location.v) || !std::isfinite(finger.location.u) ||
      !std::isfinite(finger.location.v)) {
    throw InputError(usage);
  }
  if (finger.location.face < 0 || finger.location.face >= body.face_count()) {
    throw InputError(usage);
  }
  if (finger.location.face == body.bottom_face()) {
    throw InputError(usage + " (the bottom face carries no finger)");
  }
  if (fields.size() == 4) {
    if (fields[3] == "position") {
      finger.mode = ControlMode::kPosition;
    } else if (fields[3] == "force") {
      finger.mode = ControlMode::kForce;
    } else {
      throw InputError(usage);
    }
  }
  if (!body.location_on_usable_area(finger.location, fingers)) {
    throw InputError(quoted +
                     ": not a usable location (it must lie edge_margin inside the face and its "
                     "sphere must clear the floor)");
  }
  return finger;
}

}  // namespace graspless::cli
