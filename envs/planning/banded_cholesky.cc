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

namespace {

// The factorisation and the solve for a bandwidth known at compile time (TEB's is 10): the
// loops unroll and the rows stay in registers. kW < 0 means the run-time bandwidth `w`.
// Both do the same operations in the same order for any kW, so the results are the same
// bit for bit.
template <int kW>
bool FactorizeBand(double* data, int n, int runtime_w) {
  const int w = kW >= 0 ? kW : runtime_w;
  const int stride = w + 1;
  auto row_start = [&](int row) { return data + static_cast<size_t>(row + w) * stride; };
  for (int j = 0; j < n; ++j) {
    // L_jj = sqrt(A_jj - sum_k L_jk^2), k = j - w .. j - 1 (zeros before column 0).
    double* row_j = row_start(j);
    double diagonal = row_j[w];
    for (int k = 0; k < w; ++k) diagonal -= row_j[k] * row_j[k];
    if (!(diagonal > 0)) return false;
    const double l_jj = std::sqrt(diagonal);
    row_j[w] = l_jj;
    const double inverse = 1.0 / l_jj;
    const int last = std::min(w, n - 1 - j);
    for (int d = 1; d <= last; ++d) {
      // L_ij = (A_ij - sum_k L_ik L_jk) / L_jj for i = j + d, k = i - w .. j - 1: the first
      // w - d entries of row i against row j from offset d.
      double* row_i = row_start(j + d);
      double value = row_i[w - d];
      for (int k = 0; k < w - d; ++k) value -= row_i[k] * row_j[d + k];
      row_i[w - d] = value * inverse;
    }
  }
  return true;
}

template <int kW>
void SolveBand(const double* data, int n, int runtime_w, double* b) {
  const int w = kW >= 0 ? kW : runtime_w;
  const int stride = w + 1;
  auto row_start = [&](int row) { return data + static_cast<size_t>(row + w) * stride; };
  // L y = b
  for (int i = 0; i < n; ++i) {
    const double* row = row_start(i);
    double value = b[i];
    for (int k = std::max(0, w - i); k < w; ++k) value -= row[k] * b[i - w + k];
    b[i] = value / row[w];
  }
  // L^T x = y: column i of L below the diagonal is entry w - (k - i) of row k.
  for (int i = n - 1; i >= 0; --i) {
    double value = b[i];
    const int last = std::min(n - 1, i + w);
    for (int k = i + 1; k <= last; ++k) value -= row_start(k)[w - (k - i)] * b[k];
    b[i] = value / row_start(i)[w];
  }
}

constexpr int kTebBandwidth = 10;

}  // namespace

bool BandedMatrix::Factorize() {
  if (w_ == kTebBandwidth) return FactorizeBand<kTebBandwidth>(data_.data(), n_, w_);
  return FactorizeBand<-1>(data_.data(), n_, w_);
}

void BandedMatrix::Solve(std::vector<double>& b) const {
  if (w_ == kTebBandwidth) return SolveBand<kTebBandwidth>(data_.data(), n_, w_, b.data());
  SolveBand<-1>(data_.data(), n_, w_, b.data());
}

}  // namespace barn
