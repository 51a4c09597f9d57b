#pragma once

#include <cstdint>
#include <vector>

#include "graspless/model/body.hpp"
#include "graspless/model/scene.hpp"

namespace graspless {

// Element `index` (1-based) of the 2-D Halton sequence with bases 2 and 3, in [0, 1)^2.
Eigen::Vector2d halton_point(std::uint64_t index);

// Candidate fingertip locations per face, drawn from the Halton sequence and nested: growing the
// set keeps every earlier candidate. After k additions each usable face holds (k + 2)^2 of them
// when the initial count is 4 (in general (sqrt(initial) + k)^2).
class CandidateSet {
 public:
  CandidateSet(const Body& body, const FingerSpec& fingers, int initial_per_face);

  void add_locations();
  // Candidates on one face (empty for faces that cannot carry a finger).
  const std::vector<FingerLocation>& on_face(int face) const { return per_face_[face]; }
  // All candidates, face by face.
  const std::vector<FingerLocation>& all() const { return all_; }
  // Mean number of candidates over usable faces.
  double mean_per_face() const;
  int target_per_face() const;

 private:
  void fill_to_target();

  const Body* body_;
  FingerSpec fingers_;
  int side_ = 2;  // target per face is side_^2
  std::vector<std::vector<FingerLocation>> per_face_;
  std::vector<std::uint64_t> next_halton_index_;
  std::vector<FingerLocation> all_;
};

}  // namespace graspless
