#include "envs/banded_cholesky.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace barn {

BandedMatrix::BandedMatrix(int n, int bandwidth)
    : n_(n), w_(bandwidth), data_(static_cast<size_t>(n) * (bandwidth + 1), 0.0) {
  if (n < 0 || bandwidth < 0)
    throw std::invalid_argument("banded matrix needs n >= 0 and bandwidth >= 0");
}

void BandedMatrix::SetZero() { std::fill(data_.begin(), data_.end(), 0.0); }

void BandedMatrix::AddSymmetric(int row, int col, double value) {
  if (row < col) std::swap(row, col);
  if (row - col > w_)
    throw std::logic_error("banded matrix: entry outside the band");  // an invariant
  At(row, col) += value;
}

bool BandedMatrix::Factorize() {
  for (int j = 0; j < n_; ++j) {
    // Diagonal: L_jj = sqrt(A_jj - sum_k L_jk^2) over k in the band left of j.
    const int first_j = std::max(0, j - w_);
    const double* row_j = Row(j, first_j);
    double diagonal = At(j, j);
    for (int k = 0; k < j - first_j; ++k) diagonal -= row_j[k] * row_j[k];
    if (!(diagonal > 0)) return false;
    const double l_jj = std::sqrt(diagonal);
    At(j, j) = l_jj;
    for (int i = j + 1; i <= std::min(n_ - 1, j + w_); ++i) {
      // L_ij = (A_ij - sum_k L_ik L_jk) / L_jj, k from max(i - w, 0) to j - 1.
      const int first = std::max(0, i - w_);
      const double* row_i = Row(i, first);
      const double* row_jk = Row(j, first);
      double value = At(i, j);
      for (int k = 0; k < j - first; ++k) value -= row_i[k] * row_jk[k];
      At(i, j) = value / l_jj;
    }
  }
  return true;
}

void BandedMatrix::Solve(std::vector<double>& b) const {
  // L y = b
  for (int i = 0; i < n_; ++i) {
    const int first = std::max(0, i - w_);
    const double* row = Row(i, first);
    double value = b[i];
    for (int k = 0; k < i - first; ++k) value -= row[k] * b[first + k];
    b[i] = value / At(i, i);
  }
  // L^T x = y
  for (int i = n_ - 1; i >= 0; --i) {
    double value = b[i];
    for (int k = i + 1; k <= std::min(n_ - 1, i + w_); ++k) value -= At(k, i) * b[k];
    b[i] = value / At(i, i);
  }
}

}  // namespace barn
