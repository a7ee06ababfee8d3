#include "envs/planning/banded_cholesky.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "common/random.h"

namespace barn {
namespace {

TEST(BandedCholeskyTest, SolvesLikeADenseSolver) {
  Random random(3);
  for (int n : {1, 5, 23, 60}) {
    const int w = 4;
    // A = B^T B + I with B banded, so A is SPD with bandwidth w.
    Eigen::MatrixXd b = Eigen::MatrixXd::Zero(n, n);
    for (int i = 0; i < n; ++i) {
      for (int j = std::max(0, i - w / 2); j <= std::min(n - 1, i + w / 2); ++j)
        b(i, j) = random.Uniform() - 0.5;
    }
    const Eigen::MatrixXd a = b.transpose() * b + Eigen::MatrixXd::Identity(n, n);
    BandedMatrix banded(n, w);
    for (int i = 0; i < n; ++i) {
      for (int j = std::max(0, i - w); j <= i; ++j) banded.AddSymmetric(i, j, a(i, j));
    }
    Eigen::VectorXd rhs(n);
    std::vector<double> x(n);
    for (int i = 0; i < n; ++i) x[i] = rhs(i) = random.Uniform();
    ASSERT_TRUE(banded.Factorize());
    banded.Solve(x);
    const Eigen::VectorXd reference = a.ldlt().solve(rhs);
    for (int i = 0; i < n; ++i) EXPECT_NEAR(x[i], reference(i), 1e-10) << n << " " << i;
  }
}

TEST(BandedCholeskyTest, IndefiniteMatrixIsReported) {
  BandedMatrix m(2, 1);
  m.AddSymmetric(0, 0, 1);
  m.AddSymmetric(1, 0, 2);
  m.AddSymmetric(1, 1, 1);
  EXPECT_FALSE(m.Factorize());
}

TEST(BandedCholeskyTest, EntriesOutsideTheBandAreAnError) {
  BandedMatrix m(5, 1);
  EXPECT_THROW(m.AddSymmetric(4, 0, 1.0), std::logic_error);
}

}  // namespace
}  // namespace barn
