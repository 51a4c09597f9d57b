#include "graspless/model/candidates.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace graspless {
namespace {

double radical_inverse(std::uint64_t index, std::uint64_t base) {
  double inverse = 0.0;
  double scale = 1.0 / static_cast<double>(base);
  while (index > 0) {
    inverse += static_cast<double>(index % base) * scale;
    index /= base;
    scale /= static_cast<double>(base);
  }
  return inverse;
}

// Enough draws that a face whose usable area is a thin part of its bounding box still fills up;
// a face that cannot is left with what it has.
constexpr std::uint64_t kMaxDrawsPerCandidate = 1000;

}  // namespace

Eigen::Vector2d halton_point(std::uint64_t index) {
  return {radical_inverse(index, 2), radical_inverse(index, 3)};
}

CandidateSet::CandidateSet(const Body& body, const FingerSpec& fingers, int initial_per_face)
    : body_(&body),
      fingers_(fingers),
      side_(static_cast<int>(std::lround(std::sqrt(initial_per_face)))),
      per_face_(static_cast<std::size_t>(body.face_count())),
      next_halton_index_(static_cast<std::size_t>(body.face_count()), 1) {
  if (side_ < 1 || side_ * side_ != initial_per_face) {
    throw std::invalid_argument(
        "initial candidates per face must be a square (1, 4, 9, ...), got " +
        std::to_string(initial_per_face));
  }
  fill_to_target();
}

int CandidateSet::target_per_face() const { return side_ * side_; }

void CandidateSet::add_locations() {
  ++side_;
  fill_to_target();
}

void CandidateSet::fill_to_target() {
  const auto target = static_cast<std::size_t>(target_per_face());
  for (int face = 0; face < body_->face_count(); ++face) {
    const UvBox box = body_->usable_box(face, fingers_);
    if (box.empty()) continue;
    auto& candidates = per_face_[static_cast<std::size_t>(face)];
    auto& next_index = next_halton_index_[static_cast<std::size_t>(face)];
    const std::uint64_t last_index = next_index + kMaxDrawsPerCandidate * target;
    while (candidates.size() < target && next_index < last_index) {
      const Eigen::Vector2d unit = halton_point(next_index++);
      const Eigen::Vector2d uv = box.lo + unit.cwiseProduct(box.hi - box.lo);
      const FingerLocation location{face, uv.x(), uv.y()};
      if (body_->location_on_usable_area(location, fingers_)) candidates.push_back(location);
    }
  }
  all_.clear();
  for (const auto& candidates : per_face_)
    all_.insert(all_.end(), candidates.begin(), candidates.end());
}

double CandidateSet::mean_per_face() const {
  std::size_t total = 0;
  int usable_faces = 0;
  for (const auto& candidates : per_face_) {
    if (candidates.empty()) continue;
    total += candidates.size();
    ++usable_faces;
  }
  return usable_faces == 0 ? 0.0 : static_cast<double>(total) / usable_faces;
}

}  // namespace graspless
