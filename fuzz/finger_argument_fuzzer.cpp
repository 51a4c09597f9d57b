// The value of `graspless stability --finger`, on the paper's box and on a pentagonal prism (whose
// faces are not axis-aligned rectangles); the first byte chooses the object.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "finger_argument.hpp"
#include "graspless/model/body.hpp"
#include "graspless/model/scene.hpp"

namespace {

graspless::ObjectSpec pentagonal_prism() {
  graspless::ObjectSpec prism;
  prism.shape = graspless::ShapeKind::kPrism;
  prism.height = 6.0;
  // A regular pentagon of circumradius 4 has its centroid at the origin.
  for (int i = 0; i < 5; ++i) {
    const double angle = 2 * graspless::kPi * i / 5;
    prism.polygon.emplace_back(4 * std::cos(angle), 4 * std::sin(angle));
  }
  return prism;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const graspless::Body box{graspless::ObjectSpec{}};
  static const graspless::Body prism{pentagonal_prism()};
  static const graspless::FingerSpec fingers;
  if (size == 0) return 0;
  const graspless::Body& body = data[0] % 2 == 0 ? box : prism;
  const std::string_view text(reinterpret_cast<const char*>(data + 1), size - 1);
  try {
    graspless::cli::parse_finger_argument(text, body, fingers);
  } catch (const graspless::InputError&) {
    // Refusing bad input is the expected outcome; every other exception escapes and is a finding.
  }
  return 0;
}
