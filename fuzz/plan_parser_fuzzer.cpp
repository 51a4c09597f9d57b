// Plan files: JSON text through the same reader and validation as `graspless check-plan PLAN`.
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string_view>

#include "graspless/model/plan.hpp"
#include "graspless/model/scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    graspless::parse_plan(graspless::parse_json_text(text, "fuzz.json"), "fuzz.json");
  } catch (const graspless::InputError&) {
    // Refusing bad input is the expected outcome; every other exception escapes and is a finding.
  }
  return 0;
}
