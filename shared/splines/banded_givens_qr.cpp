// Banded (+ dense tail) least-squares QR by Givens rotations, see
// banded_givens_qr.h.  Dierckx 1993 sec. 4.1.2 (fpgivs/fprota/fpback) and
// sec. 6.1 (periodic splines, fpperi/fpbacp).
#include "splines/banded_givens_qr.h"

#include <algorithm>
#include <climits>

namespace bf {

void BandedGivensQr::reset(int n, int bandwidth, int tail, int dim) {
  n_ = n;
  bw_ = std::max(1, bandwidth);
  nt_ = std::clamp(tail, 0, n);
  nb_ = n - nt_;
  dim_ = dim;
  band_.assign(static_cast<size_t>(nb_) * bw_, 0.0);
  tail_.assign(static_cast<size_t>(n_) * nt_, 0.0);
  z_.assign(static_cast<size_t>(n_) * dim_, 0.0);
  h_.assign(bw_, 0.0);
  h2_.assign(std::max(1, nt_), 0.0);
}

double BandedGivensQr::entry(int i, int j) const {
  if (j < i) return 0.0;
  if (j >= nb_) return tail_[static_cast<size_t>(i) * nt_ + (j - nb_)];
  if (j - i >= bw_) return 0.0;
  return band_[static_cast<size_t>(i) * bw_ + (j - i)];
}

double* BandedGivensQr::entryPtr(int i, int j) {
  if (j >= nb_) return &tail_[static_cast<size_t>(i) * nt_ + (j - nb_)];
  return &band_[static_cast<size_t>(i) * bw_ + (j - i)];
}

void BandedGivensQr::assignWidened(const BandedGivensQr& other, int bandwidth, int tail) {
  if (other.n_ == n_ && other.bw_ == std::max(1, bandwidth) && other.nt_ == std::clamp(tail, 0, n_) &&
      other.dim_ == dim_) {
    band_ = other.band_;
    tail_ = other.tail_;
    z_ = other.z_;
    return;
  }
  reset(other.n_, bandwidth, tail, other.dim_);
  for (int i = 0; i < n_; ++i) {
    const int jEnd = std::min(n_, i + other.bw_);
    for (int j = i; j < jEnd; ++j) *entryPtr(i, j) = other.entry(i, j);
    for (int j = std::max(jEnd, other.nb_); j < n_; ++j) *entryPtr(i, j) = other.entry(i, j);
  }
  z_ = other.z_;
}

double BandedGivensQr::addRow(const int* cols, const double* vals, int count, double* rhs) {
  std::fill(h_.begin(), h_.end(), 0.0);
  std::fill(h2_.begin(), h2_.end(), 0.0);
  int j0 = INT_MAX;
  for (int c = 0; c < count; ++c)
    if (cols[c] < nb_) j0 = std::min(j0, cols[c]);
  for (int c = 0; c < count; ++c) {
    if (cols[c] >= nb_) h2_[cols[c] - nb_] += vals[c];
    else h_[cols[c] - j0] += vals[c];
  }
  double cosine, sine;
  if (j0 != INT_MAX) {
    // Rotate until the band part of the row is exhausted.  With rows fed in
    // order of their first column that takes at most `bandwidth` steps; in
    // any other order fill-in may carry the row further, which stays correct.
    int last = -1;
    for (int i = 0; i < bw_; ++i)
      if (h_[i] != 0.0) last = i;
    for (int j = j0; j < nb_ && last >= 0; ++j) {
      const double piv = h_[0];
      if (piv != 0.0) {
        double* rj = &band_[static_cast<size_t>(j) * bw_];
        givensParameters(piv, rj[0], cosine, sine);
        double* zj = &z_[static_cast<size_t>(j) * dim_];
        for (int d = 0; d < dim_; ++d) givensRotate(cosine, sine, rhs[d], zj[d]);
        const int width = std::min(bw_, nb_ - j);
        for (int i = 1; i < width; ++i) {
          givensRotate(cosine, sine, h_[i], rj[i]);
          if (h_[i] != 0.0 && i > last) last = i;
        }
        double* tj = nt_ > 0 ? &tail_[static_cast<size_t>(j) * nt_] : nullptr;
        for (int c = 0; c < nt_; ++c) givensRotate(cosine, sine, h2_[c], tj[c]);
      }
      for (int i = 0; i + 1 < bw_; ++i) h_[i] = h_[i + 1];
      h_[bw_ - 1] = 0.0;
      --last;
    }
  }
  for (int c = 0; c < nt_; ++c) {
    const double piv = h2_[c];
    if (piv == 0.0) continue;
    const int row = nb_ + c;
    double* tr = &tail_[static_cast<size_t>(row) * nt_];
    givensParameters(piv, tr[c], cosine, sine);
    double* zr = &z_[static_cast<size_t>(row) * dim_];
    for (int d = 0; d < dim_; ++d) givensRotate(cosine, sine, rhs[d], zr[d]);
    for (int c2 = c + 1; c2 < nt_; ++c2) givensRotate(cosine, sine, h2_[c2], tr[c2]);
  }
  double sum = 0.0;
  for (int d = 0; d < dim_; ++d) sum += rhs[d] * rhs[d];
  return sum;
}

void BandedGivensQr::solve(double* x) const {
  for (int i = n_ - 1; i >= 0; --i) {
    double diag;
    for (int d = 0; d < dim_; ++d) x[static_cast<size_t>(i) * dim_ + d] = z_[static_cast<size_t>(i) * dim_ + d];
    if (i < nb_) {
      const double* ri = &band_[static_cast<size_t>(i) * bw_];
      diag = ri[0];
      const int width = std::min(bw_, nb_ - i);
      for (int l = 1; l < width; ++l)
        for (int d = 0; d < dim_; ++d) x[static_cast<size_t>(i) * dim_ + d] -= ri[l] * x[static_cast<size_t>(i + l) * dim_ + d];
      const double* ti = nt_ > 0 ? &tail_[static_cast<size_t>(i) * nt_] : nullptr;
      for (int c = 0; c < nt_; ++c)
        for (int d = 0; d < dim_; ++d) x[static_cast<size_t>(i) * dim_ + d] -= ti[c] * x[static_cast<size_t>(nb_ + c) * dim_ + d];
    } else {
      const double* ti = &tail_[static_cast<size_t>(i) * nt_];
      diag = ti[i - nb_];
      for (int c = i - nb_ + 1; c < nt_; ++c)
        for (int d = 0; d < dim_; ++d) x[static_cast<size_t>(i) * dim_ + d] -= ti[c] * x[static_cast<size_t>(nb_ + c) * dim_ + d];
    }
    for (int d = 0; d < dim_; ++d) {
      double& xi = x[static_cast<size_t>(i) * dim_ + d];
      xi = diag != 0.0 ? xi / diag : 0.0;
    }
  }
}

double BandedGivensQr::trace() const {
  double s = 0.0;
  for (int i = 0; i < nb_; ++i) s += band_[static_cast<size_t>(i) * bw_];
  for (int c = 0; c < nt_; ++c) s += tail_[static_cast<size_t>(nb_ + c) * nt_ + c];
  return s;
}

}  // namespace bf
