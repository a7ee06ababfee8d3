#include "envs/planning/banded_cholesky.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace barn {

BandedMatrix::BandedMatrix(int n, int bandwidth)
    : n_(n), w_(bandwidth), data_(static_cast<size_t>(n + bandwidth) * (bandwidth + 1), 0.0) {
  if (n < 0 || bandwidth < 0)
    throw std::invalid_argument("banded matrix needs n >= 0 and bandwidth >= 0");
}

void BandedMatrix::SetZero() { std::fill(data_.begin(), data_.end(), 0.0); }

bool BandedMatrix::Factorize() {
  const int w = w_;
  for (int j = 0; j < n_; ++j) {
    // L_jj = sqrt(A_jj - sum_k L_jk^2), k = j - w .. j - 1 (zeros before column 0).
    const double* row_j = RowStart(j);
    double diagonal = row_j[w];
    for (int k = 0; k < w; ++k) diagonal -= row_j[k] * row_j[k];
    if (!(diagonal > 0)) return false;
    const double l_jj = std::sqrt(diagonal);
    data_[Offset(j, j)] = l_jj;
    const double inverse = 1.0 / l_jj;
    for (int d = 1; d <= w && j + d < n_; ++d) {
      // L_ij = (A_ij - sum_k L_ik L_jk) / L_jj for i = j + d, k = i - w .. j - 1: the first
      // w - d entries of row i against row j from offset d.
      const double* row_i = RowStart(j + d);
      double value = row_i[w - d];
      for (int k = 0; k < w - d; ++k) value -= row_i[k] * row_j[d + k];
      data_[Offset(j + d, j)] = value * inverse;
    }
  }
  return true;
}

void BandedMatrix::Solve(std::vector<double>& b) const {
  const int w = w_;
  // L y = b
  for (int i = 0; i < n_; ++i) {
    const double* row = RowStart(i);
    double value = b[i];
    for (int k = std::max(0, w - i); k < w; ++k) value -= row[k] * b[i - w + k];
    b[i] = value / row[w];
  }
  // L^T x = y
  for (int i = n_ - 1; i >= 0; --i) {
    double value = b[i];
    for (int k = i + 1; k <= std::min(n_ - 1, i + w); ++k) value -= data_[Offset(k, i)] * b[k];
    b[i] = value / data_[Offset(i, i)];
  }
}

}  // namespace barn
