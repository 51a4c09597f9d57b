#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "graspless/planner/move_checker.hpp"

namespace graspless::planner {

// A move's steps as the search tree keeps them: one flat array of numbers. The tree's steps are
// most of the planner's memory, and a MoveStep holds its controls and force ranges in three heap
// blocks of their own beside a 128-byte record (about 240 bytes for two fingers, before a
// vector's spare capacity); packed, the same step is 16 numbers (128 bytes). The round trip is
// exact.
class PackedSteps {
 public:
  PackedSteps() = default;
  PackedSteps(std::span<const MoveStep> steps, int finger_count);

  int size() const { return static_cast<int>(values_.size() / stride()); }
  bool empty() const { return values_.empty(); }
  Pose pose(int step) const;
  MoveStep step(int step) const;

 private:
  // Per step: the pose, z (NaN when unset), whether it has force ranges, their equilibrium flag and
  // margin, whether they hold per-finger bounds; then per finger its mode, command, lowest and
  // highest.
  static constexpr std::size_t kHeader = 8;
  static constexpr std::size_t kPerFinger = 4;
  std::size_t stride() const { return kHeader + kPerFinger * fingers_; }
  const double* at(int step) const {
    return values_.data() + static_cast<std::size_t>(step) * stride();
  }

  std::size_t fingers_ = 0;
  std::vector<double> values_;
};

}  // namespace graspless::planner
