#pragma once

#include <optional>
#include <string_view>

#include "graspless/model/body.hpp"
#include "graspless/model/control.hpp"
#include "graspless/model/scene.hpp"

namespace graspless::cli {

// One `--finger FACE,U,V[,MODE]` of `graspless stability`: a location and, when given, its mode.
struct FingerArgument {
  FingerLocation location;
  std::optional<ControlMode> mode;
};

// Parses one --finger value strictly (no blanks, no empty or extra fields, finite numbers, a face
// that can carry a finger, a location on its usable area). Throws InputError naming the option,
// the value and what would be accepted.
FingerArgument parse_finger_argument(std::string_view text, const Body& body,
                                     const FingerSpec& fingers);

}  // namespace graspless::cli
