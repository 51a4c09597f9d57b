#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>

namespace graspless::mechanics {

// Preconditions of the public API that a caller can violate: they hold in every build, unlike
// assert, and the message says what was passed.
inline void require_one_per_finger(std::size_t fingers, std::size_t given, const char* what) {
  if (fingers != given) {
    throw std::invalid_argument(std::string(what) + ": " + std::to_string(given) + " given for " +
                                std::to_string(fingers) + " fingers; give one per finger");
  }
}

}  // namespace graspless::mechanics
