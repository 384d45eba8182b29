// Smoothing spline on a rectangular grid (Dierckx 1993 ch. 10; FITPACK
// regrid -> fpregr (knot placement and the p iteration) -> fpgrre (the
// least-squares / smoothing solve)).  Thesis Chapter IV-D.
//
// Because the data form a grid, the observation matrix is the Kronecker
// product of the u and v observation matrices; with each extended by its
// 1/p-weighted derivative-jump rows (Ex = [Ax; Bx/p], Ey = [Ay; By/p]) the
// smoothing spline solves Ex C Ey^T = [Z 0; 0 0] in the least-squares sense,
// i.e. two banded Givens QRs (u, then v) with many right-hand sides, instead
// of one system with nu*nv unknowns.  Knots are added alternately in u or v
// (where the last additions reduced F more, fpregr's rule) until F(inf) <= S.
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

// Observation matrix of one direction: spans and basis values per grid line.
struct AxisBasis {
  int k = 3;
  std::vector<double> t;       // full knot vector
  std::vector<int> span;       // per grid coordinate: knot interval number (0 = first)
  std::vector<double> basis;   // per grid coordinate: k+1 B-spline values
  std::vector<double> jumps;   // derivative jump rows (n - 2k - 2) x (k + 2)

  void build(const std::vector<double>& x, int degree, const std::vector<double>& interior) {
    k = degree;
    t = fullKnotVector(interior, k, x.front(), x.back(), false);
    const int n = static_cast<int>(t.size()), m = static_cast<int>(x.size());
    span.resize(m);
    basis.resize(static_cast<size_t>(m) * (k + 1));
    int l = k;
    for (int i = 0; i < m; ++i) {
      while (l < n - k - 2 && x[i] >= t[l + 1]) ++l;
      span[i] = l - k;
      evaluateBasis(t, k, x[i], l, &basis[static_cast<size_t>(i) * (k + 1)]);
    }
    jumps = derivativeJumps(t, k);
  }
  int coefficients() const { return static_cast<int>(t.size()) - k - 1; }
};

// Least-squares solve of E X = R along one direction: rows are the data lines
// (right-hand sides rhs(i) of `width` numbers) and, when p > 0, the jump rows
// weighted 1/p, merged in column order so the band stays k+2 wide.
void solveDirection(const AxisBasis& axis, double p, int width, const double* rhs, double* x, BandedGivensQr& qr) {
  const int nc = axis.coefficients(), k1 = axis.k + 1, k2 = axis.k + 2;
  const bool smooth = p > 0.0;
  qr.reset(nc, smooth ? k2 : k1, 0, width);
  const int m = static_cast<int>(axis.span.size());
  const int jumpRows = smooth ? static_cast<int>(axis.jumps.size()) / k2 : 0;
  std::vector<double> buffer(width);
  int cols[9];
  double vals[9];
  int r = 0;
  for (int i = 0; i < m; ++i) {
    // FITPACK inserts the jump rows of the intervals passed before this line.
    while (r < jumpRows && r < axis.span[i]) {
      for (int j = 0; j < k2; ++j) {
        cols[j] = r + j;
        vals[j] = axis.jumps[static_cast<size_t>(r) * k2 + j] / p;
      }
      std::fill(buffer.begin(), buffer.end(), 0.0);
      qr.addRow(cols, vals, k2, buffer.data());
      ++r;
    }
    for (int j = 0; j < k1; ++j) {
      cols[j] = axis.span[i] + j;
      vals[j] = axis.basis[static_cast<size_t>(i) * k1 + j];
    }
    std::copy(rhs + static_cast<size_t>(i) * width, rhs + static_cast<size_t>(i + 1) * width, buffer.begin());
    qr.addRow(cols, vals, k1, buffer.data());
  }
  for (; r < jumpRows; ++r) {
    for (int j = 0; j < k2; ++j) {
      cols[j] = r + j;
      vals[j] = axis.jumps[static_cast<size_t>(r) * k2 + j] / p;
    }
    std::fill(buffer.begin(), buffer.end(), 0.0);
    qr.addRow(cols, vals, k2, buffer.data());
  }
  qr.solve(x);
}

class GridFitter {
 public:
  GridFitter(const std::vector<double>& u, const std::vector<double>& v, const std::vector<double>& z, int dim,
             int ku, int kv)
      : u_(u), v_(v), z_(z), dim_(dim), ku_(ku), kv_(kv) {}

  void setKnots(const std::vector<double>& iu, const std::vector<double>& iv) {
    ax_.build(u_, ku_, iu);
    ay_.build(v_, kv_, iv);
  }

  // Spline for p (p <= 0: least squares); returns F and fills the per-interval
  // residual sums (FITPACK fpx/fpy: a grid line on a knot counts half to each side).
  double solve(double p, std::vector<double>* fpx, std::vector<double>* fpy) {
    const int mv = static_cast<int>(v_.size());
    const int ncu = ax_.coefficients(), ncv = ay_.coefficients();
    // u direction: right-hand sides are the data rows Z(i, :, :).
    xu_.resize(static_cast<size_t>(ncu) * mv * dim_);
    solveDirection(ax_, p, mv * dim_, z_.data(), xu_.data(), qr_);
    // v direction: right-hand side of grid column j is X(:, j, :).
    rhsV_.resize(static_cast<size_t>(mv) * ncu * dim_);
    for (int i = 0; i < ncu; ++i)
      for (int j = 0; j < mv; ++j)
        for (int d = 0; d < dim_; ++d)
          rhsV_[(static_cast<size_t>(j) * ncu + i) * dim_ + d] = xu_[(static_cast<size_t>(i) * mv + j) * dim_ + d];
    xv_.resize(static_cast<size_t>(ncv) * ncu * dim_);
    solveDirection(ay_, p, ncu * dim_, rhsV_.data(), xv_.data(), qr_);
    coef_.resize(static_cast<size_t>(ncu) * ncv * dim_);
    for (int j = 0; j < ncv; ++j)
      for (int i = 0; i < ncu; ++i)
        for (int d = 0; d < dim_; ++d)
          coef_[(static_cast<size_t>(i) * ncv + j) * dim_ + d] = xv_[(static_cast<size_t>(j) * ncu + i) * dim_ + d];
    return residuals(fpx, fpy);
  }

  BSplineSurface surface(double fp, double p) const {
    BSplineSurface s;
    s.degreeU = ku_;
    s.degreeV = kv_;
    s.dim = dim_;
    s.knotsU = ax_.t;
    s.knotsV = ay_.t;
    s.coefficients = coef_;
    s.residual = fp;
    s.smoothingP = p;
    return s;
  }

  int knotsU() const { return static_cast<int>(ax_.t.size()); }
  int knotsV() const { return static_cast<int>(ay_.t.size()); }

 private:
  double residuals(std::vector<double>* fpx, std::vector<double>* fpy) {
    const int mu = static_cast<int>(u_.size()), mv = static_cast<int>(v_.size());
    const int ncv = ay_.coefficients(), k1u = ku_ + 1, k1v = kv_ + 1;
    if (fpx) fpx->assign(ax_.t.size() - 2 * ku_ - 1, 0.0);
    if (fpy) fpy->assign(ay_.t.size() - 2 * kv_ - 1, 0.0);
    // Contract with the v basis first: T(ci, j) = sum_l c(ci, span_j + l) M_l(v_j).
    const int ncu = ax_.coefficients();
    tmp_.assign(static_cast<size_t>(ncu) * mv * dim_, 0.0);
    for (int ci = 0; ci < ncu; ++ci)
      for (int j = 0; j < mv; ++j) {
        const double* bv = &ay_.basis[static_cast<size_t>(j) * k1v];
        double* out = &tmp_[(static_cast<size_t>(ci) * mv + j) * dim_];
        for (int l = 0; l < k1v; ++l) {
          const double* c = &coef_[(static_cast<size_t>(ci) * ncv + ay_.span[j] + l) * dim_];
          for (int d = 0; d < dim_; ++d) out[d] += bv[l] * c[d];
        }
      }
    double fp = 0.0;
    int oldX = 0;
    for (int i = 0; i < mu; ++i) {
      const double* bu = &ax_.basis[static_cast<size_t>(i) * k1u];
      const int numx = ax_.span[i];
      int oldY = 0;
      for (int j = 0; j < mv; ++j) {
        double term = 0.0;
        for (int d = 0; d < dim_; ++d) {
          double value = 0.0;
          for (int l = 0; l < k1u; ++l) value += bu[l] * tmp_[(static_cast<size_t>(numx + l) * mv + j) * dim_ + d];
          const double r = z_[(static_cast<size_t>(i) * mv + j) * dim_ + d] - value;
          term += r * r;
        }
        fp += term;
        const int numy = ay_.span[j];
        if (fpx) (*fpx)[numx] += term;
        if (fpy) (*fpy)[numy] += term;
        const double half = 0.5 * term;
        if (numy != oldY && fpy) {
          (*fpy)[numy] -= half;
          (*fpy)[numy - 1] += half;
        }
        oldY = numy;
        if (numx != oldX && fpx) {
          (*fpx)[numx] -= half;
          (*fpx)[numx - 1] += half;
        }
      }
      oldX = numx;
    }
    return fp;
  }

  const std::vector<double>& u_;
  const std::vector<double>& v_;
  const std::vector<double>& z_;
  int dim_, ku_, kv_;
  AxisBasis ax_, ay_;
  BandedGivensQr qr_;
  std::vector<double> xu_, rhsV_, xv_, coef_, tmp_;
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
  for (size_t i = 0; i < values.size(); ++i)
    if (!std::isfinite(values[i])) {
      const size_t point = i / dim;
      return Status::fail("value at grid point (" + std::to_string(point / v.size()) + ", " +
                          std::to_string(point % v.size()) + ") is not finite");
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
  GridFitter fit(u, v, values, dim, ku, kv);
  const int nminx = 2 * ku + 2, nminy = 2 * kv + 2;
  const int nmaxx = mu + ku + 1, nmaxy = mv + kv + 1;

  if (s == 0.0) {
    fit.setKnots(interpolationKnots(u, ku, false), interpolationKnots(v, kv, false));
    const double fp = fit.solve(-1.0, nullptr, nullptr);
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
    fp = fit.solve(-1.0, &fpx, &fpy);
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
                                                  [&](double p) { return fit.solve(p, nullptr, nullptr); });
  return fit.surface(search.residual, search.p);
}

}  // namespace bf
