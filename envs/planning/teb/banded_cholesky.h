// Solves A x = b for a symmetric positive-definite banded matrix (the Levenberg-Marquardt
// system of a TEB band: every edge couples neighbouring poses and time steps only), in
// O(n w^2) instead of O(n^3).
#pragma once

#include <cstddef>
#include <stdexcept>
#include <utility>
#include <vector>

namespace barn {

class BandedMatrix {
 public:
  // n x n, entries with |row - col| <= bandwidth.
  BandedMatrix(int n, int bandwidth);
  void SetZero();
  int size() const { return n_; }
  // Lower triangle access: row >= col, row - col <= bandwidth.
  double& At(int row, int col) { return data_[Offset(row, col)]; }
  double At(int row, int col) const { return data_[Offset(row, col)]; }
  // Adds `value` to (row, col) and its mirror; a pair outside the band is a programming
  // error (std::logic_error).
  // Inline: the normal equations call it for every Jacobian product of every TEB cycle.
  void AddSymmetric(int row, int col, double value) {
    if (row < col) std::swap(row, col);
    if (row - col > w_)
      throw std::logic_error("banded matrix: entry outside the band");  // an invariant
    At(row, col) += value;
  }

  // In-place Cholesky factorisation A = L L^T. Returns false if A is not positive definite.
  bool Factorize();
  // The same for a + shift I, written here (of this matrix only its zero padding outside
  // the band is read): a Levenberg-Marquardt trial's damped system factorised without a
  // copy of the undamped one. `a` has this matrix's size and bandwidth (else
  // std::invalid_argument); it may be this matrix.
  bool FactorizeShifted(const BandedMatrix& a, double shift);
  // Solves with the factor (after a successful Factorize); `b`, of size n, is overwritten
  // with x.
  void Solve(std::vector<double>& b) const;

 private:
  // Row-major lower band: row i holds columns i - w .. i, after w rows of zero padding, so
  // that every dot product of the factorisation runs over contiguous memory with no
  // bounds (entries left of column 0 stay zero).
  size_t Offset(int row, int col) const {
    return static_cast<size_t>(row + w_) * (w_ + 1) + (col - row + w_);
  }

  int n_, w_;
  std::vector<double> data_;
  std::vector<double> inverse_diagonal_;  // 1 / L_jj, from Factorize
};

}  // namespace barn
