// Banded (+ dense tail) least-squares QR by Givens rotations, see
// banded_givens_qr.h.  Dierckx 1993 sec. 4.1.2 (fpgivs/fprota/fpback) and
// sec. 6.1 (periodic splines, fpperi/fpbacp).
#include "splines/banded_givens_qr.h"

#include <algorithm>
#include <climits>

namespace bf {
namespace {

// Apply one rotation to two right-hand-side rows.  The hot loop of grid fits
// (a row is a whole grid line): written on restrict pointers so that it vectorises.
inline void rotateRows(double cosine, double sine, double* __restrict a, double* __restrict b, int count) {
  for (int d = 0; d < count; ++d) {
    const double a0 = a[d], b0 = b[d];
    b[d] = cosine * b0 + sine * a0;
    a[d] = cosine * a0 - sine * b0;
  }
}

}  // namespace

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
        rotateRows(cosine, sine, rhs, &z_[static_cast<size_t>(j) * dim_], dim_);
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
    rotateRows(cosine, sine, rhs, &z_[static_cast<size_t>(row) * dim_], dim_);
    for (int c2 = c + 1; c2 < nt_; ++c2) givensRotate(cosine, sine, h2_[c2], tr[c2]);
  }
  double sum = 0.0;
  for (int d = 0; d < dim_; ++d) sum += rhs[d] * rhs[d];
  return sum;
}

void BandedGivensQr::solve(double* x) const { solve(z_.data(), dim_, x); }

void BandedGivensQr::solve(const double* b, int width, double* x) const {
  for (int i = n_ - 1; i >= 0; --i) {
    double* xi = x + static_cast<size_t>(i) * width;
    const double* bi = b + static_cast<size_t>(i) * width;
    for (int d = 0; d < width; ++d) xi[d] = bi[d];
    double diag;
    if (i < nb_) {
      const double* ri = &band_[static_cast<size_t>(i) * bw_];
      diag = ri[0];
      const int w = std::min(bw_, nb_ - i);
      for (int l = 1; l < w; ++l) {
        const double* xl = x + static_cast<size_t>(i + l) * width;
        for (int d = 0; d < width; ++d) xi[d] -= ri[l] * xl[d];
      }
      const double* ti = nt_ > 0 ? &tail_[static_cast<size_t>(i) * nt_] : nullptr;
      for (int c = 0; c < nt_; ++c) {
        const double* xc = x + static_cast<size_t>(nb_ + c) * width;
        for (int d = 0; d < width; ++d) xi[d] -= ti[c] * xc[d];
      }
    } else {
      const double* ti = &tail_[static_cast<size_t>(i) * nt_];
      diag = ti[i - nb_];
      for (int c = i - nb_ + 1; c < nt_; ++c) {
        const double* xc = x + static_cast<size_t>(nb_ + c) * width;
        for (int d = 0; d < width; ++d) xi[d] -= ti[c] * xc[d];
      }
    }
    for (int d = 0; d < width; ++d) xi[d] = diag != 0.0 ? xi[d] / diag : 0.0;
  }
}

void BandedGivensQr::multiply(const double* x, int width, double* y) const {
  auto axpy = [width](double alpha, const double* a, double* out) {
    for (int d = 0; d < width; ++d) out[d] += alpha * a[d];
  };
  for (int i = 0; i < n_; ++i) {
    double* yi = y + static_cast<size_t>(i) * width;
    std::fill(yi, yi + width, 0.0);
    if (i < nb_) {
      const int w = std::min(bw_, nb_ - i);
      for (int l = 0; l < w; ++l) axpy(band_[static_cast<size_t>(i) * bw_ + l], x + static_cast<size_t>(i + l) * width, yi);
    }
    for (int c = std::max(0, i - nb_); c < nt_; ++c)
      axpy(tail_[static_cast<size_t>(i) * nt_ + c], x + static_cast<size_t>(nb_ + c) * width, yi);
  }
}

int BandedGivensQr::triangleRow(int i, int* cols, double* vals) const {
  int count = 0;
  if (i < nb_) {
    const int w = std::min(bw_, nb_ - i);
    for (int l = 0; l < w; ++l) {
      cols[count] = i + l;
      vals[count++] = band_[static_cast<size_t>(i) * bw_ + l];
    }
  }
  for (int c = std::max(0, i - nb_); c < nt_; ++c) {
    cols[count] = nb_ + c;
    vals[count++] = tail_[static_cast<size_t>(i) * nt_ + c];
  }
  return count;
}

double BandedGivensQr::trace() const {
  double s = 0.0;
  for (int i = 0; i < nb_; ++i) s += band_[static_cast<size_t>(i) * bw_];
  for (int c = 0; c < nt_; ++c) s += tail_[static_cast<size_t>(nb_ + c) * nt_ + c];
  return s;
}

}  // namespace bf
