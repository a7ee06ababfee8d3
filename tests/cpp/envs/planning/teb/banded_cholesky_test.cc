#include "envs/planning/teb/banded_cholesky.h"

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

// The solve's exact bits, recorded from the code of c9a181c (whose rounding every committed
// TEB report was made with): a change that moves any result by an ulp fails here, as it
// would change those reports. n = 5 lies inside the padding; n = 23 has interior rows.
TEST(BandedCholeskyTest, SolutionsAreTheRecordedOnesBitForBit) {
  const std::vector<std::vector<double>> recorded = {
      {0x1.ce51a470b3c59p-7, 0x1.52888720ebf3ap-3, -0x1.f43f4c6d0d593p-5, 0x1.6cb6f61014928p-5,
       0x1.b3ccb1edafe59p-4},
      {-0x1.6851ecd929c4ep-3, 0x1.5e4a8174143ebp-5,  -0x1.0e9646af1a804p-5, -0x1.0b86b9bb0302ep-4,
       -0x1.8f2f73406a3b6p-6, -0x1.0c532a88124dap-3, 0x1.901460d3f5edfp-4,  0x1.8410ad4096e14p-10,
       -0x1.dacdfe0fb1958p-4, -0x1.6ce3b7354d71cp-3, 0x1.2b87e2ffb47e4p-3,  -0x1.59bc2a4c86299p-4,
       0x1.c809bca0699ep-7,   0x1.1131ea40061bcp-3,  -0x1.3d6fc727c648p-3,  -0x1.3abcfdc32857p-4,
       -0x1.8916523560be6p-5, 0x1.5032bc90371ep-4,   -0x1.226ad522874bp-5,  0x1.02e9510f8f13cp-6,
       0x1.b867ecd2a6e22p-5,  0x1.3c11ad280143dp-5,  -0x1.bd18b2bdeb563p-4}};
  for (const std::vector<double>& expected : recorded) {
    const int n = static_cast<int>(expected.size()), w = 10;
    Random random(7);
    BandedMatrix a(n, w);
    for (int i = 0; i < n; ++i) {
      a.AddSymmetric(i, i, 2.0 + random.Uniform());
      for (int j = std::max(0, i - w); j < i; ++j)
        a.AddSymmetric(i, j, 0.1 * (random.Uniform() - 0.5));
    }
    std::vector<double> rhs(n);
    for (int i = 0; i < n; ++i) rhs[i] = random.Uniform() - 0.5;
    // Both ways in: the LM trial's (H + lambda I from H) and in place on a damped copy.
    BandedMatrix shifted(n, w), in_place = a;
    for (int k = 0; k < n; ++k) in_place.At(k, k) += 0.25;
    ASSERT_TRUE(shifted.FactorizeShifted(a, 0.25));
    ASSERT_TRUE(in_place.Factorize());
    std::vector<double> x = rhs, y = rhs;
    shifted.Solve(x);
    in_place.Solve(y);
    for (int i = 0; i < n; ++i) {
      EXPECT_EQ(x[i], expected[i]) << n << " " << i;
      EXPECT_EQ(y[i], expected[i]) << n << " " << i;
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
