#pragma once

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <utility>

namespace graspless::mechanics {

// LU with partial pivoting of a small square matrix held in a fixed array, for the force
// ranges' direct solve: millions of 8 x 8 balances, where a general library's dynamic sizes and
// condition estimate cost more than the factorisation (measured with Eigen's PartialPivLU).
//
// Fill the leading n x n block with at(), then factor(n). After it, the rows reordered by the
// pivoting equal L U (L unit lower triangular below the diagonal, U on and above it), solve()
// gives A^-1 b and inverse_norm_bound() an upper bound on A^-1's 1-norm.
template <int kMaxSize>
class SmallLu {
 public:
  double& at(int row, int column) { return a_[index(row, column)]; }
  double at(int row, int column) const { return a_[index(row, column)]; }

  // False when a pivot vanishes (the matrix is singular).
  bool factor(int n) {
    assert(n >= 1 && n <= kMaxSize);
    n_ = n;
    for (int k = 0; k < n; ++k) order_[k] = k;
    for (int k = 0; k < n; ++k) {
      int pivot = k;
      for (int row = k + 1; row < n; ++row) {
        if (std::abs(at(row, k)) > std::abs(at(pivot, k))) pivot = row;
      }
      if (at(pivot, k) == 0.0) return false;
      if (pivot != k) {
        std::swap_ranges(&at(pivot, 0), &at(pivot, 0) + n, &at(k, 0));
        std::swap(order_[pivot], order_[k]);
      }
      // The solves multiply by the reciprocal: a chain of divisions was most of their time.
      const double inverse_pivot = inverse_pivots_[k] = 1.0 / at(k, k);
      for (int row = k + 1; row < n; ++row) {
        const double factor = at(row, k) *= inverse_pivot;
        if (factor == 0.0) continue;
        for (int c = k + 1; c < n; ++c) at(row, c) -= factor * at(k, c);
      }
    }
    return true;
  }

  // x = A^-1 b, both of the factored size.
  void solve(const double* b, double* x) const {
    // The term of the entry found just before is taken from a register: a load of it (a vector
    // load, with its neighbour) would wait for its store to complete. The terms keep their order.
    double last = 0.0;
    for (int row = 0; row < n_; ++row) {
      double value = b[order_[row]];
      for (int c = 0; c + 1 < row; ++c) value -= at(row, c) * x[c];
      if (row > 0) value -= at(row, row - 1) * last;
      x[row] = last = value;
    }
    for (int row = n_ - 1; row >= 0; --row) {
      double value = x[row];
      if (row + 1 < n_) value -= at(row, row + 1) * last;
      for (int c = row + 2; c < n_; ++c) value -= at(row, c) * x[c];
      x[row] = last = value * inverse_pivots_[row];
    }
  }

  // An upper bound on ||A^-1||_1, in O(n^2). A^-1 is U^-1 L^-1 times a permutation, and a
  // triangular T's inverse is bounded entrywise by the inverse of its comparison matrix M(T)
  // (|t_ii| on the diagonal, -|t_ij| off it). M(T)^-1 is non-negative, so its largest column sum
  // is the largest entry of the solution of M(T)^T y = 1: one triangular solve.
  double inverse_norm_bound() const {
    // The entry found just before comes from a register, as in solve().
    std::array<double, kMaxSize> sums{};
    double last = 0.0;
    double upper = 0.0;  // bounds ||U^-1||_1: M(U)^T y = 1, forward
    for (int j = 0; j < n_; ++j) {
      double value = 1.0;
      for (int i = 0; i + 1 < j; ++i) value += std::abs(at(i, j)) * sums[i];
      if (j > 0) value += std::abs(at(j - 1, j)) * last;
      sums[j] = last = value * std::abs(inverse_pivots_[j]);
      upper = std::max(upper, last);
    }
    double lower = 0.0;  // bounds ||L^-1||_1: M(L)^T z = 1, backward (L's diagonal is 1)
    for (int j = n_ - 1; j >= 0; --j) {
      double value = 1.0;
      if (j + 1 < n_) value += std::abs(at(j + 1, j)) * last;
      for (int i = j + 2; i < n_; ++i) value += std::abs(at(i, j)) * sums[i];
      sums[j] = last = value;
      lower = std::max(lower, value);
    }
    return upper * lower;
  }

 private:
  static std::size_t index(int row, int column) {
    return static_cast<std::size_t>(row * kMaxSize + column);
  }

  int n_ = 0;
  std::array<double, kMaxSize * kMaxSize> a_{};
  std::array<int, kMaxSize> order_{};
  std::array<double, kMaxSize> inverse_pivots_{};
};

}  // namespace graspless::mechanics
