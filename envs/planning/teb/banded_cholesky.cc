#include "envs/planning/teb/banded_cholesky.h"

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
// Long chains of dependent adds are what bounds these loops, not the multiplies: the sums
// run in two interleaved halves, the solve multiplies by the diagonal's reciprocals, and the
// back-substitution goes a row at a time (contiguous, independent updates) instead of down
// a column. That rounds differently from a plain left-to-right sum, by a few ulps.
// The factor of source + shift I is written to `data` (the same layout; `source` may be
// `data`: every entry is read before it is overwritten).
template <int kW>
bool FactorizeBand(const double* source, double shift, double* data, double* inverse_diagonal,
                   int n, int runtime_w) {
  const int w = kW >= 0 ? kW : runtime_w;
  const int stride = w + 1;
  auto offset = [&](int row) { return static_cast<size_t>(row + w) * stride; };
  auto row_start = [&](int row) { return data + offset(row); };
  for (int j = 0; j < n; ++j) {
    // L_jj = sqrt(A_jj - sum_k L_jk^2), k = j - w .. j - 1 (zeros before column 0).
    double* row_j = row_start(j);
    double even = 0, odd = 0;
    int k = 0;
    for (; k + 1 < w; k += 2) even += row_j[k] * row_j[k], odd += row_j[k + 1] * row_j[k + 1];
    if (k < w) even += row_j[k] * row_j[k];
    const double diagonal = (source[offset(j) + w] + shift) - (even + odd);
    if (!(diagonal > 0)) return false;
    const double l_jj = std::sqrt(diagonal);
    row_j[w] = l_jj;
    const double inverse = 1.0 / l_jj;
    inverse_diagonal[j] = inverse;
    // L_ij = (A_ij - sum_k L_ik L_jk) / L_jj for i = j + d, k = i - w .. j - 1: the first
    // w - d entries of row i against row j from offset d. (The rows d are independent of
    // each other, so their chains overlap.)
    auto column_entry = [&](int d) {
      double* row_i = row_start(j + d);
      double value = source[offset(j + d) + w - d];
      for (int k = 0; k < w - d; ++k) value -= row_i[k] * row_j[d + k];
      row_i[w - d] = value * inverse;
    };
    const int last = std::min(w, n - 1 - j);
    if (kW > 0 && last == kW) {
      // Every column but the last w has all w entries below the diagonal: with the count
      // known at compile time the loops unroll whole (the same operations, in the same order).
#pragma GCC unroll 16
      for (int d = 1; d <= kW; ++d) column_entry(d);
    } else {
      for (int d = 1; d <= last; ++d) column_entry(d);
    }
  }
  return true;
}

template <int kW>
void SolveBand(const double* data, const double* inverse_diagonal, int n, int runtime_w,
               double* b) {
  const int w = kW >= 0 ? kW : runtime_w;
  const int stride = w + 1;
  auto row_start = [&](int row) { return data + static_cast<size_t>(row + w) * stride; };
  // L y = b, row by row: y_i = (b_i - sum_k L_ik y_k) / L_ii.
  // (Rows from w on have all w entries left of the diagonal: their loops run from k = 0, a
  // trip count the compiler knows when kW does.)
  auto forward_row = [&](int i, int first) {
    const double* row = row_start(i);
    const int column = i - w;  // of row[0]
    double even = 0, odd = 0;
    int k = first;
    for (; k + 1 < w; k += 2) even += row[k] * b[column + k], odd += row[k + 1] * b[column + k + 1];
    if (k < w) even += row[k] * b[column + k];
    b[i] = (b[i] - (even + odd)) * inverse_diagonal[i];
  };
  const int full = std::min(w, n);  // rows 0 .. full - 1 start inside the padding
  for (int i = 0; i < full; ++i) forward_row(i, w - i);
  for (int i = full; i < n; ++i) forward_row(i, 0);
  // L^T x = y from the last row up: once x_i is known, row i of L (the entries L_ik, k < i)
  // takes its share out of every earlier unknown.
  auto backward_row = [&](int i, int first) {
    const double x = b[i] * inverse_diagonal[i];
    b[i] = x;
    const double* row = row_start(i);
    for (int k = first; k < w; ++k) b[i - w + k] -= row[k] * x;
  };
  for (int i = n - 1; i >= full; --i) backward_row(i, 0);
  for (int i = full - 1; i >= 0; --i) backward_row(i, w - i);
}

constexpr int kTebBandwidth = 10;

}  // namespace

bool BandedMatrix::Factorize() { return FactorizeShifted(*this, 0.0); }

bool BandedMatrix::FactorizeShifted(const BandedMatrix& a, double shift) {
  if (a.n_ != n_ || a.w_ != w_)
    throw std::invalid_argument("banded matrix: factorising a matrix of another shape");
  inverse_diagonal_.resize(static_cast<size_t>(n_));
  if (w_ == kTebBandwidth)
    return FactorizeBand<kTebBandwidth>(a.data_.data(), shift, data_.data(),
                                        inverse_diagonal_.data(), n_, w_);
  return FactorizeBand<-1>(a.data_.data(), shift, data_.data(), inverse_diagonal_.data(), n_, w_);
}

void BandedMatrix::Solve(std::vector<double>& b) const {
  if (b.size() != static_cast<size_t>(n_))
    throw std::invalid_argument("banded matrix: the right-hand side's size is not the matrix's");
  if (w_ == kTebBandwidth)
    return SolveBand<kTebBandwidth>(data_.data(), inverse_diagonal_.data(), n_, w_, b.data());
  SolveBand<-1>(data_.data(), inverse_diagonal_.data(), n_, w_, b.data());
}

}  // namespace barn
