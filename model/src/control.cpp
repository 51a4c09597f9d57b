#include "graspless/model/control.hpp"

namespace graspless {

const char* to_string(ControlMode mode) {
  return mode == ControlMode::kPosition ? "position" : "force";
}

}  // namespace graspless
