// The direct solve's LU: its solution, its singularity test and its bound on the inverse's norm,
// against Eigen.
#include "small_lu.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <random>
#include <vector>

namespace graspless::mechanics {
namespace {

constexpr int kMax = 16;

// Random n x n matrices: uniform entries, then (per `kind`) columns of widely different scales,
// or one column nearly a combination of the others, or a graded Hilbert-like matrix.
Eigen::MatrixXd random_matrix(int n, int kind, std::mt19937_64& random) {
  std::uniform_real_distribution<double> entry(-1.0, 1.0);
  Eigen::MatrixXd a(n, n);
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < n; ++c) a(r, c) = entry(random);
  }
  if (kind == 1) {
    for (int c = 0; c < n; ++c) a.col(c) *= std::pow(10.0, 6.0 * (entry(random)));
  } else if (kind == 2 && n > 1) {
    a.col(n - 1) = a.leftCols(n - 1) * Eigen::VectorXd::Ones(n - 1) +
                   std::pow(10.0, -3.0 - 6.0 * std::abs(entry(random))) * Eigen::VectorXd::Ones(n);
  } else if (kind == 3) {
    for (int r = 0; r < n; ++r) {
      for (int c = 0; c < n; ++c) a(r, c) = 1.0 / (r + c + 1.0);
    }
  }
  return a;
}

SmallLu<kMax> factored(const Eigen::MatrixXd& a, bool& ok) {
  SmallLu<kMax> lu;
  for (int r = 0; r < a.rows(); ++r) {
    for (int c = 0; c < a.cols(); ++c) lu.at(r, c) = a(r, c);
  }
  ok = lu.factor(static_cast<int>(a.rows()));
  return lu;
}

TEST(SmallLu, SolvesLikeEigenAndBoundsTheInversesNorm) {
  std::mt19937_64 random(3);
  std::uniform_real_distribution<double> entry(-1.0, 1.0);
  int checked = 0;
  std::vector<double> looseness;
  for (int trial = 0; trial < 2000; ++trial) {
    const int n = 1 + trial % kMax;
    const int kind = (trial / kMax) % 4;
    const Eigen::MatrixXd a = random_matrix(n, kind, random);
    bool ok = false;
    const SmallLu<kMax> lu = factored(a, ok);
    ASSERT_TRUE(ok) << "trial " << trial;
    const Eigen::FullPivLU<Eigen::MatrixXd> reference(a);
    const Eigen::MatrixXd inverse = reference.inverse();
    const double exact = inverse.cwiseAbs().colwise().sum().maxCoeff();
    const double bound = lu.inverse_norm_bound();
    EXPECT_GE(bound, exact * (1.0 - 1e-6)) << "trial " << trial << " n " << n << " kind " << kind;
    looseness.push_back(bound / exact);
    const double condition = a.cwiseAbs().colwise().sum().maxCoeff() * exact;
    if (condition > 1e8) continue;
    Eigen::VectorXd b(n);
    for (int i = 0; i < n; ++i) b(i) = entry(random);
    Eigen::VectorXd x(n);
    lu.solve(b.data(), x.data());
    const Eigen::VectorXd expected = reference.solve(b);
    EXPECT_LE((x - expected).norm(), 1e-12 * condition * (1.0 + expected.norm()))
        << "trial " << trial;
    ++checked;
  }
  EXPECT_GT(checked, 1000);
  // Not uselessly loose: on these matrices (up to 16 x 16) the median bound is about a hundred
  // times the exact norm. The direct solve takes a balance below a bounded condition of 1e7; on
  // Plan B's 8 x 8 balances it takes every one the exact condition number took.
  std::nth_element(looseness.begin(), looseness.begin() + looseness.size() / 2, looseness.end());
  EXPECT_LT(looseness[looseness.size() / 2], 1e3);
}

TEST(SmallLu, ASingularMatrixIsNotFactored) {
  Eigen::MatrixXd a(3, 3);
  a << 1, 2, 3, 4, 5, 6, 0, 0, 0;
  bool ok = true;
  factored(a, ok);
  EXPECT_FALSE(ok);
  a << 1, 2, 3, 2, 4, 6, 1, 1, 1;  // two rows proportional: the second pivot is exactly 0
  factored(a, ok);
  EXPECT_FALSE(ok);
}

}  // namespace
}  // namespace graspless::mechanics
