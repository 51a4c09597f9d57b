#include "checked_trace.hpp"

#include <future>
#include <optional>
#include <utility>

namespace graspless::physics_check {

CheckedTrace validate_and_serialize(const Plan& plan, const motion::Trace& trace,
                                    const validate::Thresholds& thresholds) {
  std::future<motion::SerializedTrace> writing =
      std::async(std::launch::async, [&trace] { return motion::serialize_trace(trace); });
  std::optional<motion::SerializedTrace> file;
  validate::Validation validation = validate::validate_trace(
      plan, trace,
      [&] {
        file = writing.get();
        return file->digest;
      },
      thresholds);
  if (!file) file = writing.get();
  return {std::move(*file), std::move(validation)};
}

}  // namespace graspless::physics_check
