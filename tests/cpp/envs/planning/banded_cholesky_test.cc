#include "envs/planning/banded_cholesky.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "common/random.h"

namespace barn {
namespace {

// Every bandwidth, odd and even (the sums run in two halves), TEB's 10 (compiled for it)
// among them, with matrices narrower and wider than the band.
TEST(BandedCholeskyTest, SolvesLikeADenseSolver) {
  Random random(3);
  for (int w : {0, 1, 2, 3, 4, 7, 10, 11}) {
    for (int n : {1, 2, 5, 10, 11, 23, 60}) {
      // A = B^T B + I with B banded, so A is SPD with bandwidth w.
      Eigen::MatrixXd b = Eigen::MatrixXd::Zero(n, n);
      for (int i = 0; i < n; ++i) {
        for (int j = std::max(0, i - w / 2); j <= std::min(n - 1, i + (w - w / 2)); ++j)
          b(i, j) = random.Uniform() - 0.5;
      }
      const Eigen::MatrixXd a = b.transpose() * b + Eigen::MatrixXd::Identity(n, n);
      BandedMatrix banded(n, w);
      for (int i = 0; i < n; ++i) {
        for (int j = std::max(0, i - w); j <= i; ++j) {
          if (a(i, j) != 0) banded.AddSymmetric(i, j, a(i, j));
        }
      }
      Eigen::VectorXd rhs(n);
      std::vector<double> x(n);
      for (int i = 0; i < n; ++i) x[i] = rhs(i) = random.Uniform() - 0.5;
      ASSERT_TRUE(banded.Factorize()) << w << " " << n;
      banded.Solve(x);
      const Eigen::VectorXd reference = a.ldlt().solve(rhs);
      for (int i = 0; i < n; ++i)
        EXPECT_NEAR(x[i], reference(i), 1e-12) << w << " " << n << " " << i;
      // The factor is L: L L^T gives A back.
      Eigen::MatrixXd l = Eigen::MatrixXd::Zero(n, n);
      for (int i = 0; i < n; ++i) {
        for (int j = std::max(0, i - w); j <= i; ++j) l(i, j) = banded.At(i, j);
      }
      EXPECT_LT((l * l.transpose() - a).cwiseAbs().maxCoeff(), 1e-12) << w << " " << n;
    }
  }
}

// A Levenberg-Marquardt trial: the factor of A + lambda I written into a matrix that held
// another factor before is, bit for bit, the in-place factor of a copy with lambda added,
// and A is left as it was.
TEST(BandedCholeskyTest, ShiftedFactorIsTheFactorOfTheShiftedCopy) {
  Random random(5);
  for (int w : {1, 10}) {
    for (int n : {3, 10, 40}) {
      BandedMatrix a(n, w);
      for (int i = 0; i < n; ++i) {
        a.AddSymmetric(i, i, 0.5 + random.Uniform());
        for (int j = std::max(0, i - w); j < i; ++j)
          a.AddSymmetric(i, j, 0.1 * (random.Uniform() - 0.5));
      }
      const BandedMatrix original = a;
      const double lambda = 0.3;
      BandedMatrix copy = a;
      for (int k = 0; k < n; ++k) copy.At(k, k) += lambda;
      ASSERT_TRUE(copy.Factorize());
      BandedMatrix shifted(n, w);
      ASSERT_TRUE(shifted.FactorizeShifted(a, 2.0));  // an earlier factor to overwrite
      ASSERT_TRUE(shifted.FactorizeShifted(a, lambda));
      std::vector<double> x(n, 1.0), y(n, 1.0);
      copy.Solve(x);
      shifted.Solve(y);
      for (int i = 0; i < n; ++i) {
        EXPECT_EQ(x[i], y[i]) << w << " " << n << " " << i;
        for (int j = std::max(0, i - w); j <= i; ++j) {
          EXPECT_EQ(shifted.At(i, j), copy.At(i, j)) << w << " " << n << " " << i << " " << j;
          EXPECT_EQ(a.At(i, j), original.At(i, j));
        }
      }
    }
  }
}

TEST(BandedCholeskyTest, FactorisingAMatrixOfAnotherShapeIsAnError) {
  const BandedMatrix a(4, 1);
  BandedMatrix other_size(5, 1), other_band(4, 2);
  EXPECT_THROW(other_size.FactorizeShifted(a, 1.0), std::invalid_argument);
  EXPECT_THROW(other_band.FactorizeShifted(a, 1.0), std::invalid_argument);
}

TEST(BandedCholeskyTest, ARightHandSideOfAnotherSizeIsAnError) {
  BandedMatrix m(3, 1);
  for (int i = 0; i < 3; ++i) m.AddSymmetric(i, i, 2.0);
  ASSERT_TRUE(m.Factorize());
  std::vector<double> short_rhs(2, 1.0);
  EXPECT_THROW(m.Solve(short_rhs), std::invalid_argument);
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
