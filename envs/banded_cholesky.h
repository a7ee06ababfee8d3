// Solves A x = b for a symmetric positive-definite banded matrix (the Levenberg-Marquardt
// system of a TEB band: every edge couples neighbouring poses and time steps only), in
// O(n w^2) instead of O(n^3).
#pragma once

#include <cstddef>
#include <vector>

namespace barn {

class BandedMatrix {
 public:
  // n x n, entries with |row - col| <= bandwidth.
  BandedMatrix(int n, int bandwidth);
  void SetZero();
  int size() const { return n_; }
  int bandwidth() const { return w_; }
  // Lower triangle access: row >= col, row - col <= bandwidth.
  double& At(int row, int col) { return data_[static_cast<size_t>(col) * (w_ + 1) + (row - col)]; }
  double At(int row, int col) const { return data_[static_cast<size_t>(col) * (w_ + 1) + (row - col)]; }
  // Adds `value` to (row, col) and its mirror; ignores pairs outside the band (callers
  // only add in-band pairs; this keeps it safe).
  void AddSymmetric(int row, int col, double value);

  // In-place Cholesky factorisation A = L L^T. Returns false if A is not positive definite.
  bool Factorize();
  // Solves with the factor; `b` is overwritten with x.
  void Solve(std::vector<double>& b) const;

 private:
  int n_, w_;
  std::vector<double> data_;  // column-major lower band: (w + 1) per column
};

}  // namespace barn
