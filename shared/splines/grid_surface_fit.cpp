// Smoothing spline on a rectangular grid (Dierckx 1993 ch. 10; FITPACK
// regrid -> fpregr (knot placement and the p iteration) -> fpgrre (the
// least-squares / smoothing solve), and the parametric, optionally periodic
// form parsur -> fppasu -> fpgrpa/fptrpe).  Thesis Chapter IV-D.
//
// Because the data form a grid, the observation matrix is the Kronecker
// product of the u and v observation matrices Ax (mu x ncu) and Ay (mv x
// ncv); with each extended by its 1/p-weighted derivative-jump rows
// (Ex = [Ax; Bx/p], Ey = [Ay; By/p]) the smoothing spline solves
// Ex C Ey^T = [Z 0; 0 0] in the least-squares sense: two banded Givens QRs
// (u, then v) with many right-hand sides instead of one system with nu*nv
// unknowns.  All d coordinates are right-hand sides of the same rotations.
//
// Unlike fpgrre, which rotates all mu + mv data lines again for every p,
// the data part is factored once per knot set:  Ax = Qa [Ra; 0] with
// Ga = Qa^T Z, then Ga^T's columns through Ay = Qb [Rb; 0] giving
// Gab = Qb^T Ga^T (ncv x ncu).  Orthogonality turns the smoothing problem
// into the same tensor problem on the triangles,
//     [Ra; Bx/p] C [Rb; By/p]^T = [Gab^T 0; 0 0],
// with ncu + ncv "data lines" instead of mu + mv, and the residual into
//     F(p) = ||Z - Ax C Ay^T||^2 = rho_u + rho_v + ||Gab - Rb (Ra C)^T||^2,
// rho = the parts of the data the rotations could not remove (sums of
// squares, no cancellation).  A p step is then O((ncu + ncv) ncu ncv d k)
// instead of O(mu mv d k).  The u factorisation is also kept while only v
// knots are added (it depends on the u knots alone).
//
// Periodic directions (parsur's ipar) have n - 2k - 1 unknown coefficients,
// the last k repeating the first; rows that wrap around go to the dense tail
// columns of the solver and are rotated in first (fptrpe's cyclic band).
// Knots are added alternately in u or v (where the last additions reduced F
// more, fpregr's rule) until F(inf) <= S.
//
// fitGridSurfaceOnKnots skips the knot placement: the caller's knots are
// checked like FITPACK's fpchec does for iopt = -1 and the p iteration runs
// on them directly (macro elements need neighbouring patches to share knots).
#include "splines/grid_surface_fit.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <limits>
#include <string>

#include "splines/banded_givens_qr.h"
#include "splines/bspline_basis.h"
#include "splines/derivative_discontinuity.h"
#include "splines/knot_placement.h"
#include "splines/smoothing_parameter.h"

namespace bf {
namespace {

constexpr double kTolerance = 1e-3;  // FITPACK regrid's tol
constexpr int kMaxIterations = 20;   // FITPACK regrid's maxit

// One direction of the grid: knots, observation matrix, jump rows, and the
// orders in which rows enter the Givens QR so that it stays banded.
struct Axis {
  int k = 3;
  bool periodic = false;
  int used = 0;                // grid lines with data (periodic: the closing line repeats the first)
  std::vector<double> t;       // full knot vector
  std::vector<int> span;       // per used line: first nonzero B-spline (0 = N_0)
  std::vector<double> basis;   // per used line: k+1 B-spline values
  std::vector<double> jumps;   // derivative jump rows (n - 2k - 2) x (k + 2)
  std::vector<int> dataOrder;  // used lines in order of their first banded column (least squares)
  // Reduced smoothing system: triangle rows (>= 0) and jump rows (-1 - r) merged by first banded column.
  std::vector<int> smoothOrder;

  void build(const std::vector<double>& x, int degree, bool isPeriodic, const std::vector<double>& interior) {
    k = degree;
    periodic = isPeriodic;
    t = fullKnotVector(interior, k, x.front(), x.back(), periodic);
    const int n = static_cast<int>(t.size());
    used = static_cast<int>(x.size()) - (periodic ? 1 : 0);
    span.resize(used);
    basis.resize(static_cast<size_t>(used) * (k + 1));
    int l = k;
    for (int i = 0; i < used; ++i) {
      while (l < n - k - 2 && x[i] >= t[l + 1]) ++l;
      span[i] = l - k;
      evaluateBasis(t, k, x[i], l, &basis[static_cast<size_t>(i) * (k + 1)]);
    }
    jumps = derivativeJumps(t, k);

    std::vector<int> key(used);
    dataOrder.resize(used);
    for (int i = 0; i < used; ++i) {
      key[i] = firstBanded(span[i], k + 1, unknowns() - lsTail());
      dataOrder[i] = i;
    }
    std::stable_sort(dataOrder.begin(), dataOrder.end(), [&](int a, int b) { return key[a] < key[b]; });

    // Triangle row i starts on its diagonal; it is banded unless it lies in the tail.
    const int nc = unknowns(), banded = nc - smoothTail();
    const int rows = jumpRows();
    std::vector<std::pair<int, int>> merged;  // (key, entry)
    merged.reserve(nc + rows);
    for (int i = 0; i < nc; ++i) merged.push_back({i < banded ? i : INT_MAX, i});
    for (int r = 0; r < rows; ++r) merged.push_back({firstBanded(r, k + 2, banded), -1 - r});
    std::stable_sort(merged.begin(), merged.end(),
                     [](const std::pair<int, int>& a, const std::pair<int, int>& b) { return a.first < b.first; });
    smoothOrder.resize(merged.size());
    for (size_t i = 0; i < merged.size(); ++i) smoothOrder[i] = merged[i].second;
  }

  int fullCount() const { return static_cast<int>(t.size()) - k - 1; }
  // Independent coefficients: all (open) or n - 2k - 1 (periodic).
  int unknowns() const { return periodic ? static_cast<int>(t.size()) - 2 * k - 1 : fullCount(); }
  int column(int j) const { return periodic ? j % unknowns() : j; }
  int jumpRows() const { return static_cast<int>(jumps.size()) / (k + 2); }
  // Dense tail columns holding the wrap-around of data rows (k + 1 wide)
  // and of jump rows (k + 2 wide).
  int lsTail() const { return periodic ? std::min(k, unknowns()) : 0; }
  int smoothTail() const { return periodic ? std::min(k + 1, unknowns()) : 0; }

  // First column below `banded` among B-splines first..first+count-1.
  int firstBanded(int first, int count, int banded) const {
    int key = INT_MAX;
    for (int i = 0; i < count; ++i) {
      const int c = column(first + i);
      if (c < banded) key = std::min(key, c);
    }
    return key;
  }

  int dataRow(int i, int* cols, double* vals) const {
    for (int l = 0; l <= k; ++l) {
      cols[l] = column(span[i] + l);
      vals[l] = basis[static_cast<size_t>(i) * (k + 1) + l];
    }
    return k + 1;
  }
  int jumpRow(int r, double pinv, int* cols, double* vals) const {
    for (int j = 0; j < k + 2; ++j) {
      cols[j] = column(r + j);
      vals[j] = jumps[static_cast<size_t>(r) * (k + 2) + j] * pinv;
    }
    return k + 2;
  }
};

// Row-major transpose of a (rows x cols) matrix of dim-vectors.
void transposeBlocks(const double* in, int rows, int cols, int dim, double* out) {
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const double* a = in + (static_cast<size_t>(r) * cols + c) * dim;
      double* b = out + (static_cast<size_t>(c) * rows + r) * dim;
      for (int d = 0; d < dim; ++d) b[d] = a[d];
    }
}

class GridFitter {
 public:
  GridFitter(const std::vector<double>& u, const std::vector<double>& v, const std::vector<double>& z, int dim,
             const GridSurfaceFitOptions& o)
      : u_(u), v_(v), z_(z), dim_(dim), ku_(o.degreeU), kv_(o.degreeV), pu_(o.periodicU), pv_(o.periodicV) {}

  void setKnots(const std::vector<double>& iu, const std::vector<double>& iv) {
    if (!factoredU_ || iu != knotsInU_) {
      ax_.build(u_, ku_, pu_, iu);
      knotsInU_ = iu;
      factoredU_ = false;
    }
    ay_.build(v_, kv_, pv_, iv);
  }

  // Least-squares spline on the current knots; returns F.
  double leastSquares() {
    if (!factoredU_) factorU();
    factorV();
    const int ncu = ax_.unknowns(), ncv = ay_.unknowns();
    // Rb Y = Gab, then Ra C = Y^T.
    y_.resize(static_cast<size_t>(ncv) * ncu * dim_);
    qrV_.solve(y_.data());
    yt_.resize(y_.size());
    transposeBlocks(y_.data(), ncv, ncu, dim_, yt_.data());
    reduced_.resize(yt_.size());
    qrU_.solve(yt_.data(), ncv * dim_, reduced_.data());
    return residual();
  }

  // Smoothing spline for p > 0 on the current knots (after leastSquares):
  // the reduced tensor system of the triangles, see the file comment.
  double smoothing(double p) {
    const int ncu = ax_.unknowns(), ncv = ay_.unknowns();
    const double pinv = 1.0 / p;
    int cols[16];
    double vals[16];
    // u: rows of Ra with right-hand sides Gab^T, and Bx/p with zeros.
    const int wu = ncv * dim_;
    smU_.reset(ncu, ku_ + 2, ax_.smoothTail(), wu);
    buffer_.resize(std::max(wu, ncu * dim_));
    for (int e : ax_.smoothOrder) {
      int count;
      if (e >= 0) {
        count = qrU_.triangleRow(e, cols, vals);
        for (int b = 0; b < ncv; ++b) {
          const double* g = qrV_.transformedRhs(b) + static_cast<size_t>(e) * dim_;
          for (int d = 0; d < dim_; ++d) buffer_[static_cast<size_t>(b) * dim_ + d] = g[d];
        }
      } else {
        count = ax_.jumpRow(-1 - e, pinv, cols, vals);
        std::fill(buffer_.begin(), buffer_.begin() + wu, 0.0);
      }
      smU_.addRow(cols, vals, count, buffer_.data());
    }
    // v: rows of Rb with right-hand sides (the rotated u system)^T, and By/p with zeros.
    const int wv = ncu * dim_;
    smV_.reset(ncv, kv_ + 2, ay_.smoothTail(), wv);
    for (int e : ay_.smoothOrder) {
      int count;
      if (e >= 0) {
        count = qrV_.triangleRow(e, cols, vals);
        for (int a = 0; a < ncu; ++a) {
          const double* g = smU_.transformedRhs(a) + static_cast<size_t>(e) * dim_;
          for (int d = 0; d < dim_; ++d) buffer_[static_cast<size_t>(a) * dim_ + d] = g[d];
        }
      } else {
        count = ay_.jumpRow(-1 - e, pinv, cols, vals);
        std::fill(buffer_.begin(), buffer_.begin() + wv, 0.0);
      }
      smV_.addRow(cols, vals, count, buffer_.data());
    }
    y_.resize(static_cast<size_t>(ncv) * ncu * dim_);
    smV_.solve(y_.data());
    yt_.resize(y_.size());
    transposeBlocks(y_.data(), ncv, ncu, dim_, yt_.data());
    reduced_.resize(yt_.size());
    smU_.solve(yt_.data(), wu, reduced_.data());
    return residual();
  }

  // Residual sums per knot interval of the current spline (FITPACK fpx/fpy,
  // fpgrre/fpgrpa: a grid line on a knot counts half to each side), from the
  // spline's values at the used grid lines.
  void intervalResiduals(std::vector<double>& fpx, std::vector<double>& fpy) {
    expandCoefficients();
    const int mu = ax_.used, mv = ay_.used, k1u = ku_ + 1, k1v = kv_ + 1;
    const int ncuFull = ax_.fullCount(), ncvFull = ay_.fullCount();
    const size_t rowWidth = static_cast<size_t>(mv) * dim_;
    fpx.assign(ax_.t.size() - 2 * ku_ - 1, 0.0);
    fpy.assign(ay_.t.size() - 2 * kv_ - 1, 0.0);
    // T(a, j) = sum_l C(a, span_j + l) M_l(v_j), then row i of the values is
    // sum_l N_l(u_i) T(span_i + l, :): contiguous row updates.
    tmp_.assign(static_cast<size_t>(ncuFull) * rowWidth, 0.0);
    for (int a = 0; a < ncuFull; ++a)
      for (int j = 0; j < mv; ++j) {
        const double* bv = &ay_.basis[static_cast<size_t>(j) * k1v];
        double* out = &tmp_[static_cast<size_t>(a) * rowWidth + static_cast<size_t>(j) * dim_];
        for (int l = 0; l < k1v; ++l) {
          const double* c = &coef_[(static_cast<size_t>(a) * ncvFull + ay_.span[j] + l) * dim_];
          for (int d = 0; d < dim_; ++d) out[d] += bv[l] * c[d];
        }
      }
    row_.resize(rowWidth);
    int oldX = 0;
    for (int i = 0; i < mu; ++i) {
      const double* bu = &ax_.basis[static_cast<size_t>(i) * k1u];
      const int numx = ax_.span[i];
      std::fill(row_.begin(), row_.end(), 0.0);
      for (int l = 0; l < k1u; ++l) {
        const double w = bu[l];
        const double* src = &tmp_[static_cast<size_t>(numx + l) * rowWidth];
        for (size_t q = 0; q < rowWidth; ++q) row_[q] += w * src[q];
      }
      const double* zi = &z_[static_cast<size_t>(i) * v_.size() * dim_];
      int oldY = 0;
      for (int j = 0; j < mv; ++j) {
        double term = 0.0;
        for (int d = 0; d < dim_; ++d) {
          const double r = zi[static_cast<size_t>(j) * dim_ + d] - row_[static_cast<size_t>(j) * dim_ + d];
          term += r * r;
        }
        const int numy = ay_.span[j];
        fpx[numx] += term;
        fpy[numy] += term;
        const double half = 0.5 * term;
        if (numy != oldY) {
          fpy[numy] -= half;
          fpy[numy - 1] += half;
        }
        oldY = numy;
        if (numx != oldX) {
          fpx[numx] -= half;
          fpx[numx - 1] += half;
        }
      }
      oldX = numx;
    }
  }

  BSplineSurface surface(double fp, double p) {
    expandCoefficients();
    BSplineSurface s;
    s.degreeU = ku_;
    s.degreeV = kv_;
    s.dim = dim_;
    s.knotsU = ax_.t;
    s.knotsV = ay_.t;
    s.coefficients = coef_;
    s.residual = fp;
    s.smoothingP = p;
    s.periodicU = pu_;
    s.periodicV = pv_;
    return s;
  }

  int knotsU() const { return static_cast<int>(ax_.t.size()); }
  int knotsV() const { return static_cast<int>(ay_.t.size()); }

 private:
  // Ax = Qa [Ra; 0] with the used data rows Z(i, :, :) (used v lines only)
  // as right-hand sides: Ga = Qa^T Z, rho_u = what stays in the data rows.
  void factorU() {
    const int ncu = ax_.unknowns(), wu = ay_.used * dim_;
    qrU_.reset(ncu, ku_ + 1, ax_.lsTail(), wu);
    buffer_.resize(std::max<size_t>(buffer_.size(), wu));
    int cols[16];
    double vals[16];
    rhoU_ = 0.0;
    for (int i : ax_.dataOrder) {
      const int count = ax_.dataRow(i, cols, vals);
      const double* zi = &z_[static_cast<size_t>(i) * v_.size() * dim_];
      std::copy(zi, zi + wu, buffer_.begin());
      rhoU_ += qrU_.addRow(cols, vals, count, buffer_.data());
    }
    factoredU_ = true;
  }

  // Ay = Qb [Rb; 0] with the columns of Ga as right-hand sides:
  // Gab = Qb^T Ga^T (ncv x ncu x d), rho_v.
  void factorV() {
    const int ncu = ax_.unknowns(), ncv = ay_.unknowns(), wv = ncu * dim_;
    qrV_.reset(ncv, kv_ + 1, ay_.lsTail(), wv);
    buffer_.resize(std::max<size_t>(buffer_.size(), wv));
    int cols[16];
    double vals[16];
    rhoV_ = 0.0;
    for (int j : ay_.dataOrder) {
      const int count = ay_.dataRow(j, cols, vals);
      for (int a = 0; a < ncu; ++a) {
        const double* g = qrU_.transformedRhs(a) + static_cast<size_t>(j) * dim_;
        for (int d = 0; d < dim_; ++d) buffer_[static_cast<size_t>(a) * dim_ + d] = g[d];
      }
      rhoV_ += qrV_.addRow(cols, vals, count, buffer_.data());
    }
  }

  // F = rho_u + rho_v + ||Gab - Rb (Ra C)^T||^2 for the reduced coefficients C.
  double residual() {
    const int ncu = ax_.unknowns(), ncv = ay_.unknowns();
    y_.resize(static_cast<size_t>(ncu) * ncv * dim_);
    qrU_.multiply(reduced_.data(), ncv * dim_, y_.data());
    yt_.resize(y_.size());
    transposeBlocks(y_.data(), ncu, ncv, dim_, yt_.data());
    qrV_.multiply(yt_.data(), ncu * dim_, y_.data());
    double fp = rhoU_ + rhoV_;
    for (int b = 0; b < ncv; ++b) {
      const double* g = qrV_.transformedRhs(b);
      const double* q = &y_[static_cast<size_t>(b) * ncu * dim_];
      for (int a = 0; a < ncu * dim_; ++a) fp += (g[a] - q[a]) * (g[a] - q[a]);
    }
    return fp;
  }

  // The full coefficient array (periodic repeats included) from the reduced one.
  void expandCoefficients() {
    const int ncu = ax_.unknowns(), ncv = ay_.unknowns();
    const int nfu = ax_.fullCount(), nfv = ay_.fullCount();
    coef_.resize(static_cast<size_t>(nfu) * nfv * dim_);
    for (int a = 0; a < nfu; ++a)
      for (int b = 0; b < nfv; ++b) {
        const double* src = &reduced_[(static_cast<size_t>(a % ncu) * ncv + b % ncv) * dim_];
        std::copy(src, src + dim_, &coef_[(static_cast<size_t>(a) * nfv + b) * dim_]);
      }
  }

  const std::vector<double>& u_;
  const std::vector<double>& v_;
  const std::vector<double>& z_;
  int dim_, ku_, kv_;
  bool pu_, pv_;
  Axis ax_, ay_;
  std::vector<double> knotsInU_;
  bool factoredU_ = false;
  double rhoU_ = 0.0, rhoV_ = 0.0;
  BandedGivensQr qrU_, qrV_, smU_, smV_;
  std::vector<double> buffer_, y_, yt_, reduced_, coef_, tmp_, row_;
};

Status validate(const std::vector<double>& u, const std::vector<double>& v, const std::vector<double>& values,
                int dim, const GridSurfaceFitOptions& o) {
  if (o.degreeU < 1 || o.degreeU > 5 || o.degreeV < 1 || o.degreeV > 5)
    return Status::fail("degrees must be 1..5, got " + std::to_string(o.degreeU) + ", " + std::to_string(o.degreeV));
  if (dim < 1) return Status::fail("dim must be >= 1");
  if (u.size() < static_cast<size_t>(o.degreeU) + 1 || v.size() < static_cast<size_t>(o.degreeV) + 1)
    return Status::fail("grid " + std::to_string(u.size()) + " x " + std::to_string(v.size()) +
                        " is too small for degrees " + std::to_string(o.degreeU) + ", " + std::to_string(o.degreeV) +
                        " (need more than the degree in each direction)");
  if (values.size() != u.size() * v.size() * dim)
    return Status::fail("values has " + std::to_string(values.size()) + " numbers, expected nu*nv*dim = " +
                        std::to_string(u.size() * v.size() * dim));
  if (!std::isfinite(o.smoothing) || o.smoothing < 0.0)
    return Status::fail("smoothing must be a finite number >= 0");
  for (int axis = 0; axis < 2; ++axis) {
    const auto& x = axis == 0 ? u : v;
    const char* name = axis == 0 ? "u" : "v";
    for (size_t i = 0; i < x.size(); ++i) {
      if (!std::isfinite(x[i])) return Status::fail(std::string(name) + "[" + std::to_string(i) + "] is not finite");
      if (i > 0 && !(x[i] > x[i - 1]))
        return Status::fail(std::string(name) + " must increase strictly: " + name + "[" + std::to_string(i) +
                            "] <= " + name + "[" + std::to_string(i - 1) + "]");
    }
  }
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      const size_t point = i / dim;
      return Status::fail("value at grid point (" + std::to_string(point / v.size()) + ", " +
                          std::to_string(point % v.size()) + ") is not finite");
    }
    lo = std::min(lo, values[i]);
    hi = std::max(hi, values[i]);
  }
  // A periodic direction's last line closes the period: it must repeat the
  // first (FITPACK ignores it; a mismatch means the closing line is missing).
  const size_t nu = u.size(), nv = v.size();
  const double tolerance = 1e-9 * std::max(1.0, hi - lo);
  auto at = [&](size_t i, size_t j, int d) { return values[(i * nv + j) * dim + d]; };
  if (o.periodicU)
    for (size_t j = 0; j < nv; ++j)
      for (int d = 0; d < dim; ++d)
        if (std::abs(at(nu - 1, j, d) - at(0, j, d)) > tolerance)
          return Status::fail("periodic in u, but the last u line differs from the first at v[" + std::to_string(j) +
                              "] (the grid must include the closing line u[last] = u[0] + period)");
  if (o.periodicV)
    for (size_t i = 0; i < nu; ++i)
      for (int d = 0; d < dim; ++d)
        if (std::abs(at(i, nv - 1, d) - at(i, 0, d)) > tolerance)
          return Status::fail("periodic in v, but the last v line differs from the first at u[" + std::to_string(i) +
                              "] (the grid must include the closing line v[last] = v[0] + period)");
  return Status::ok();
}

// FITPACK fpchec for one open direction: interior knots finite, strictly
// increasing, strictly inside (x.front(), x.back()), no more than the data
// determine (n - k - 1 <= m), and Schoenberg-Whitney: some data sites x_j
// with t_j < x_j < t_{j+k+1} for every B-spline, so that the least-squares
// matrix has full rank (a B-spline without data would get an arbitrary
// coefficient).
Status validateInteriorKnots(const std::vector<double>& x, int k, const std::vector<double>& interior,
                             const char* name) {
  const std::string dir = std::string("interior knots in ") + name;
  const int m = static_cast<int>(x.size()), g = static_cast<int>(interior.size());
  if (g > m - k - 1)
    return Status::fail(dir + ": " + std::to_string(g) + " knots, but " + std::to_string(m) +
                        " grid lines of degree " + std::to_string(k) + " support at most " +
                        std::to_string(std::max(0, m - k - 1)));
  for (int i = 0; i < g; ++i) {
    const double t = interior[i];
    if (!std::isfinite(t)) return Status::fail(dir + ": knot " + std::to_string(i) + " is not finite");
    if (!(t > x.front() && t < x.back()))
      return Status::fail(dir + ": knot " + std::to_string(i) + " (" + std::to_string(t) +
                          ") is not strictly inside the grid (" + std::to_string(x.front()) + ", " +
                          std::to_string(x.back()) + ")");
    if (i > 0 && !(t > interior[i - 1]))
      return Status::fail(dir + ": knot " + std::to_string(i) + " (" + std::to_string(t) +
                          ") does not increase strictly after knot " + std::to_string(i - 1) + " (" +
                          std::to_string(interior[i - 1]) + ")");
  }
  // Schoenberg-Whitney, fpchec's greedy walk: B-spline j (support
  // (t_j, t_{j+k+1})) takes the next data site past the one taken by j - 1.
  const std::vector<double> t = fullKnotVector(interior, k, x.front(), x.back(), false);
  const int nc = static_cast<int>(t.size()) - k - 1;
  int site = -1;
  for (int j = 0; j < nc; ++j) {
    // The end B-splines are nonzero at the end sites themselves (open knots).
    const double lo = t[j], hi = t[j + k + 1];
    ++site;
    while (site < m && !(j == 0 ? x[site] >= lo : x[site] > lo)) ++site;
    const bool inside = site < m && (j == nc - 1 ? x[site] <= hi : x[site] < hi);
    if (!inside)
      return Status::fail(dir + ": Schoenberg-Whitney fails for B-spline " + std::to_string(j) + " on (" +
                          std::to_string(lo) + ", " + std::to_string(hi) +
                          "): too few grid lines between the knots there");
  }
  return Status::ok();
}

}  // namespace

double approximateGridArea(const std::vector<double>& u, const std::vector<double>& v,
                           const std::vector<double>& values, int dim) {
  const size_t nu = u.size(), nv = v.size();
  auto point = [&](size_t i, size_t j) {
    Eigen::Vector3d p;
    if (dim == 1) p = {u[i], v[j], values[i * nv + j]};
    else if (dim == 3) p = {values[(i * nv + j) * 3], values[(i * nv + j) * 3 + 1], values[(i * nv + j) * 3 + 2]};
    else p = {u[i], v[j], 0.0};
    return p;
  };
  double area = 0.0;
  for (size_t i = 0; i + 1 < nu; ++i)
    for (size_t j = 0; j + 1 < nv; ++j) {
      const Eigen::Vector3d p = point(i, j);
      area += (point(i + 1, j) - p).cross(point(i, j + 1) - p).norm();
    }
  return area;
}

Result<BSplineSurface> fitGridSurface(const std::vector<double>& u, const std::vector<double>& v,
                                      const std::vector<double>& values, int dim, const GridSurfaceFitOptions& options) {
  if (Status st = validate(u, v, values, dim, options); !st) return Result<BSplineSurface>::failFrom(st);
  const int ku = options.degreeU, kv = options.degreeV;
  const int mu = static_cast<int>(u.size()), mv = static_cast<int>(v.size());
  const double s = options.relativeSmoothing ? options.smoothing * approximateGridArea(u, v, values, dim)
                                             : options.smoothing;
  const double inf = std::numeric_limits<double>::infinity();
  GridFitter fit(u, v, values, dim, options);
  const int nminx = 2 * ku + 2, nminy = 2 * kv + 2;
  // Knots of the interpolating spline (fpregr / fppasu: mu + 4 + 2 ipar for k = 3).
  const int nmaxx = options.periodicU ? mu + 2 * ku : mu + ku + 1;
  const int nmaxy = options.periodicV ? mv + 2 * kv : mv + kv + 1;

  if (s == 0.0) {
    fit.setKnots(interpolationKnots(u, ku, options.periodicU), interpolationKnots(v, kv, options.periodicV));
    const double fp = fit.leastSquares();
    return fit.surface(fp, inf);
  }
  const double acc = kTolerance * s;
  KnotIntervals kx, ky;
  kx.dataCount = {mu - 2};
  ky.dataCount = {mv - 2};
  int lastdi = 0, nplusx = 0, nplusy = 0;
  double fp0 = 0.0, fpold = 0.0, reducx = 0.0, reducy = 0.0, fp = 0.0, fpms = 0.0;
  bool polynomial = false;
  std::vector<double> fpx, fpy;
  // fpregr's bound: every pass adds at least one knot, mu + mv passes suffice.
  for (int iter = 0; iter < mu + mv; ++iter) {
    fit.setKnots(kx.interior, ky.interior);
    const int nx = fit.knotsU(), ny = fit.knotsV();
    polynomial = nx == nminx && ny == nminy;
    fp = fit.leastSquares();
    if (polynomial) fp0 = fp;
    fpms = fp - s;
    if (std::abs(fpms) < acc) return fit.surface(fp, inf);
    if (fpms < 0.0) break;
    if (nx >= nmaxx && ny >= nmaxy) return fit.surface(fp, inf);  // interpolating spline
    polynomial = false;
    if (lastdi < 0) reducx = fpold - fp;
    if (lastdi > 0) reducy = fpold - fp;
    fpold = fp;
    auto knotsToAdd = [&](int n, int nmin, int nplus, double reduc) {
      if (n == nmin) return 1;
      double npl1 = nplus * 2.0;
      if (reduc > acc) npl1 = std::min(std::trunc(nplus * fpms / reduc), 1e9);
      return std::min(nplus * 2, std::max({static_cast<int>(npl1), nplus / 2, 1}));
    };
    const int nplx = knotsToAdd(nx, nminx, nplusx, reducx);
    const int nply = knotsToAdd(ny, nminy, nplusy, reducy);
    // Direction: fewer knots wanted in x -> x; a tie goes against the last direction.
    bool inX = nplx < nply || (nplx == nply && lastdi >= 0);
    if (inX && nx >= nmaxx) inX = false;
    if (!inX && ny >= nmaxy) inX = true;
    fit.intervalResiduals(fpx, fpy);
    kx.residual = fpx;
    ky.residual = fpy;
    int added = 0;
    if (inX) {
      lastdi = -1;
      nplusx = nplx;
      for (int l = 0; l < nplusx; ++l) {
        if (!addKnotAtLargestResidual(u, kx)) break;
        ++added;
        if (static_cast<int>(kx.interior.size()) + nminx >= nmaxx) break;
      }
    } else {
      lastdi = 1;
      nplusy = nply;
      for (int l = 0; l < nplusy; ++l) {
        if (!addKnotAtLargestResidual(v, ky)) break;
        ++added;
        if (static_cast<int>(ky.interior.size()) + nminy >= nmaxy) break;
      }
    }
    if (added == 0) return fit.surface(fp, inf);
  }
  if (polynomial || fpms >= 0.0) return fit.surface(fp, inf);
  SmoothingSearch search = findSmoothingParameter(fp0, fp, s, 1.0, kTolerance, kMaxIterations,
                                                  [&](double p) { return fit.smoothing(p); });
  return fit.surface(search.residual, search.p);
}

Result<BSplineSurface> fitGridSurfaceOnKnots(const std::vector<double>& u, const std::vector<double>& v,
                                             const std::vector<double>& values, int dim,
                                             const GridSurfaceFitOptions& options,
                                             const std::vector<double>& interiorKnotsU,
                                             const std::vector<double>& interiorKnotsV) {
  using R = Result<BSplineSurface>;
  if (options.periodicU || options.periodicV)
    return R::fail("fitGridSurfaceOnKnots: periodic directions are not supported (open knots only)");
  if (Status st = validate(u, v, values, dim, options); !st) return R::failFrom(st);
  if (Status st = validateInteriorKnots(u, options.degreeU, interiorKnotsU, "u"); !st) return R::failFrom(st);
  if (Status st = validateInteriorKnots(v, options.degreeV, interiorKnotsV, "v"); !st) return R::failFrom(st);
  const double s = options.relativeSmoothing ? options.smoothing * approximateGridArea(u, v, values, dim)
                                             : options.smoothing;
  const double inf = std::numeric_limits<double>::infinity();
  GridFitter fit(u, v, values, dim, options);
  // The polynomial first (fp0 = F(0)), as fpregr's first pass does; the u
  // factorisation is redone for the caller's knots below.
  fit.setKnots({}, {});
  const double fp0 = fit.leastSquares();
  if (interiorKnotsU.empty() && interiorKnotsV.empty()) return fit.surface(fp0, inf);
  BSplineSurface polynomial = fit.surface(fp0, 0.0);
  fit.setKnots(interiorKnotsU, interiorKnotsV);
  const double fp = fit.leastSquares();
  const double acc = kTolerance * s;
  // F(inf) above S (or within regrid's tolerance of it): nothing on these knots comes closer.
  if (fp - s >= -acc) return fit.surface(fp, inf);
  if (fp0 <= s) {
    // The p -> 0 limit is the polynomial itself; knot insertion writes it
    // on the caller's knots without changing it.
    for (double t : interiorKnotsU) insertSurfaceKnot(polynomial, 0, t);
    for (double t : interiorKnotsV) insertSurfaceKnot(polynomial, 1, t);
    return polynomial;
  }
  SmoothingSearch search = findSmoothingParameter(fp0, fp, s, 1.0, kTolerance, kMaxIterations,
                                                  [&](double p) { return fit.smoothing(p); });
  return fit.surface(search.residual, search.p);
}

}  // namespace bf
