// Incremental QR factorisation by Givens rotations of a least-squares system
// whose rows are banded, optionally with a dense block of trailing columns
// (the wrap-around coefficients of a periodic spline).  This is the
// observation-matrix triangularisation of Dierckx's FITPACK (fpcurf, fpperi,
// fpclos: rows rotated in one at a time, O(bandwidth^2) each), written as one
// reusable solver.  Dierckx 1993, sec. 4.1.2 and 6.1.
#pragma once

#include <cstddef>
#include <vector>

namespace bf {

class BandedGivensQr {
 public:
  // n unknowns, `bandwidth` >= 1 diagonals stored for the leading n - tail
  // columns, the last `tail` columns dense, right-hand sides of `dim` columns.
  void reset(int n, int bandwidth, int tail, int dim);
  // Copy of `other` re-stored with a wider band and/or tail (bandwidth >=
  // other's, tail >= other's); used to extend the least-squares triangle by
  // the smoothing rows.
  void assignWidened(const BandedGivensQr& other, int bandwidth, int tail);

  // Rotate the row sum_c vals[c] * x[cols[c]] = rhs[0..dim) into the triangle.
  // Columns below n - tail must span at most `bandwidth` consecutive columns
  // (rows fed in order of their first column keep the work O(bandwidth^2));
  // repeated columns add up.  rhs is overwritten by the part that no rotation
  // can remove; the return value is its sum of squares (the row's
  // contribution to the least-squares residual).
  double addRow(const int* cols, const double* vals, int count, double* rhs);

  // Back substitution: x[i*dim + d], i < n.  A zero pivot (column without data)
  // gives a zero unknown instead of a division by zero.
  void solve(double* x) const;
  // The same with other right-hand sides: R x = b, b and x n x width
  // (row-major, may be the same array).
  void solve(const double* b, int width, double* x) const;
  // y = R x for x, y n x width (row-major, distinct arrays).
  void multiply(const double* x, int width, double* y) const;

  // Nonzero entries of row i of the triangle R (at most bandwidth + tail):
  // written to cols/vals, count returned.  A triangle is itself a set of rows
  // that can be rotated into another solver (grid_surface_fit's reduced
  // smoothing systems).
  int triangleRow(int i, int* cols, double* vals) const;
  // Row i (dim numbers) of the transformed right-hand sides Q^T b.
  const double* transformedRhs(int i) const { return &z_[static_cast<size_t>(i) * dim_]; }

  // Sum of the diagonal of R (FITPACK's starting value p = n / trace).
  double trace() const;

  int size() const { return n_; }

 private:
  double entry(int i, int j) const;
  double* entryPtr(int i, int j);

  int n_ = 0, bw_ = 1, nt_ = 0, nb_ = 0, dim_ = 1;
  std::vector<double> band_;  // nb rows x bw: band_[i*bw + (j-i)]
  std::vector<double> tail_;  // n rows x nt: tail_[i*nt + (j-nb)]
  std::vector<double> z_;     // n x dim transformed right-hand sides
  std::vector<double> h_, h2_;
};

// Givens rotation that zeroes `piv` against the diagonal `ww` (ww becomes the
// new diagonal, always >= 0), and its application to a pair (a = new row, b = R).
inline void givensParameters(double piv, double& ww, double& cosine, double& sine);
inline void givensRotate(double cosine, double sine, double& a, double& b) {
  const double a0 = a, b0 = b;
  b = cosine * b0 + sine * a0;
  a = cosine * a0 - sine * b0;
}

}  // namespace bf

#include <cmath>

inline void bf::givensParameters(double piv, double& ww, double& cosine, double& sine) {
  const double store = std::fabs(piv);
  const double dd = store >= ww ? store * std::sqrt(1.0 + (ww / piv) * (ww / piv))
                                : ww * std::sqrt(1.0 + (piv / ww) * (piv / ww));
  cosine = ww / dd;
  sine = piv / dd;
  ww = dd;
}
