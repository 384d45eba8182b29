// Smoothing spline curves after Dierckx's FITPACK: curfit/fpcurf (open),
// percur/fpperi (periodic) and their parametric forms parcur/fppara and
// clocur/fpclos (d coordinates sharing one knot vector, residuals summed over
// the coordinates).  Dierckx 1993 ch. 5 (sec. 5.2.1 knot placement, 5.2.4
// the p iteration) and ch. 6 (periodic splines, closed curves); thesis
// Chapter IV-C/IV-D.
//
// The algorithm, step by step as FITPACK does it so that the knots agree:
//  1. S = 0: interpolation knots, one least-squares solve.
//  2. S > 0: start from the least-squares polynomial (open) or constant
//     (periodic, then one knot at the middle data point); while the
//     least-squares spline has F > S add nplus knots (fpknot), nplus
//     growing with how fast F fell; at n = nmax use interpolation knots.
//  3. With F(inf) < S, find p with F(p) = S to 0.001 S (smoothing_parameter).
// All systems are banded and triangularised row by row by Givens rotations
// (banded_givens_qr), O(m k^2) per knot set and per p.
#include "splines/curve_fit.h"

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

constexpr double kTolerance = 1e-3;  // FITPACK's tol: |F(p) - S| < 0.001 S
constexpr int kMaxIterations = 20;   // FITPACK's maxit for the p iteration

class CurveFitter {
 public:
  CurveFitter(const std::vector<double>& t, const std::vector<double>& y, int dim, const std::vector<double>& w,
              int k, bool periodic)
      : x_(t), y_(y), w_(w), dim_(dim), k_(k), periodic_(periodic) {
    m_ = static_cast<int>(x_.size());
    mUsed_ = periodic_ ? m_ - 1 : m_;
    if (w_.empty()) w_.assign(m_, 1.0);
    basis_.resize(static_cast<size_t>(mUsed_) * (k_ + 1));
    span_.resize(mUsed_);
    rhs_.resize(dim_);
    residual_.resize(mUsed_);
  }

  int nmax() const { return periodic_ ? m_ + 2 * k_ : m_ + k_ + 1; }

  // Unknown coefficients: all of them (open) or the n - 2k - 1 independent
  // ones of a periodic spline (the last k repeat the first k).
  int unknowns(int n) const { return periodic_ ? n - 2 * k_ - 1 : n - k_ - 1; }
  int column(int j, int nu) const { return periodic_ ? j % nu : j; }

  void setKnots(const std::vector<double>& interior) {
    t_ = fullKnotVector(interior, k_, x_.front(), x_.back(), periodic_);
  }

  // Least-squares spline on the current knots: fills qr_, coef_, residual_; returns F.
  double leastSquares() {
    const int n = static_cast<int>(t_.size());
    const int nu = unknowns(n);
    const int tail = periodic_ ? std::min(k_, nu) : 0;
    qr_.reset(nu, k_ + 1, tail, dim_);
    int l = k_;
    const int lmax = n - k_ - 2;
    bool sorted = true;
    key_.resize(mUsed_);
    for (int it = 0; it < mUsed_; ++it) {
      const double xi = x_[it];
      while (l < lmax && xi >= t_[l + 1]) ++l;
      span_[it] = l;
      evaluateBasis(t_, k_, xi, l, &basis_[static_cast<size_t>(it) * (k_ + 1)]);
      key_[it] = rowKey(l - k_, k_ + 1, nu, nu - tail);
      if (it > 0 && key_[it] < key_[it - 1]) sorted = false;
    }
    // Rows in order of their first banded column keep the Givens fill-in
    // inside the band (periodic rows that wrap around come first).
    order_.resize(mUsed_);
    for (int it = 0; it < mUsed_; ++it) order_[it] = it;
    if (!sorted) std::stable_sort(order_.begin(), order_.end(), [&](int a, int b) { return key_[a] < key_[b]; });
    double fp = 0.0;
    for (int it : order_) fp += addDataRow(qr_, it, nu);
    solveInto(qr_, nu);
    computeResiduals();
    return fp;
  }

  // Smoothing spline for parameter p on the current knots (after
  // leastSquares and prepareSmoothing): the data rows and the 1/p-weighted
  // jump rows of Dierckx's smoothing matrix, merged in column order.
  double smoothing(double p) {
    const int n = static_cast<int>(t_.size());
    const int nu = unknowns(n);
    const int tail = periodic_ ? std::min(k_ + 1, nu) : 0;
    smooth_.reset(nu, k_ + 2, tail, dim_);
    const int rows = n - 2 * k_ - 2;
    const int k2 = k_ + 2;
    int cols[9];
    double vals[9];
    const double pinv = 1.0 / p;
    size_t next = 0;
    for (int r = 0; r <= rows; ++r) {
      const int key = r < rows ? rowKey(r, k2, nu, nu - tail) : INT_MAX;
      while (next < order_.size() && key_[order_[next]] <= key) addDataRow(smooth_, order_[next++], nu);
      if (r == rows) break;
      for (int j = 0; j < k2; ++j) {
        cols[j] = column(r + j, nu);
        vals[j] = jumps_[static_cast<size_t>(r) * k2 + j] * pinv;
      }
      std::fill(rhs_.begin(), rhs_.end(), 0.0);
      smooth_.addRow(cols, vals, k2, rhs_.data());
    }
    solveInto(smooth_, nu);
    return computeResiduals();
  }

  void prepareSmoothing() { jumps_ = derivativeJumps(t_, k_); }

  // Residual sum of squares per knot interval (FITPACK's fpint), where a data
  // point on a knot is shared half and half by the two intervals.
  void intervalResiduals(KnotIntervals& state) const {
    const int n = static_cast<int>(t_.size());
    const int nrint = static_cast<int>(state.dataCount.size());
    state.residual.assign(nrint, 0.0);
    double fpart = 0.0;
    int i = 0;
    if (!periodic_) {
      int l = k_ + 1;  // next interior knot
      for (int it = 0; it < mUsed_; ++it) {
        bool onKnot = false;
        if (l <= n - k_ - 2 && x_[it] >= t_[l]) {
          onKnot = true;
          ++l;
        }
        const double term = residual_[it];
        fpart += term;
        if (!onKnot) continue;
        const double store = 0.5 * term;
        state.residual[i++] = fpart - store;
        fpart = store;
      }
      state.residual[nrint - 1] = fpart;
      return;
    }
    // Periodic: the first point sits on the period boundary; FITPACK counts
    // it fully in the first and in the last interval.
    int l = k_;
    for (int it = 0; it < mUsed_; ++it) {
      bool onKnot = false;
      if (x_[it] >= t_[l]) {
        onKnot = true;
        ++l;
      }
      const double term = residual_[it];
      fpart += term;
      if (!onKnot) continue;
      if (l <= k_ + 1) {
        state.residual[nrint - 1] = term;
        continue;
      }
      const double store = 0.5 * term;
      state.residual[i++] = fpart - store;
      fpart = store;
    }
    state.residual[nrint - 1] += fpart;
  }

  BSplineCurve curve(double fp, double p) const {
    BSplineCurve c;
    c.degree = k_;
    c.dim = dim_;
    c.periodic = periodic_;
    c.knots = t_;
    c.coefficients = coef_;
    c.residual = fp;
    c.smoothingP = p;
    return c;
  }

  // Weighted least-squares constant of a periodic fit and its residual.
  double constantFit(std::vector<double>& value) const {
    value.assign(dim_, 0.0);
    double sw = 0.0;
    for (int it = 0; it < mUsed_; ++it) {
      const double w2 = w_[it] * w_[it];
      sw += w2;
      for (int d = 0; d < dim_; ++d) value[d] += w2 * y_[static_cast<size_t>(it) * dim_ + d];
    }
    for (int d = 0; d < dim_; ++d) value[d] /= sw;
    double fp = 0.0;
    for (int it = 0; it < mUsed_; ++it)
      for (int d = 0; d < dim_; ++d) {
        const double r = w_[it] * (y_[static_cast<size_t>(it) * dim_ + d] - value[d]);
        fp += r * r;
      }
    return fp;
  }

  BSplineCurve constantCurve(const std::vector<double>& value, double fp) const {
    BSplineCurve c;
    c.degree = k_;
    c.dim = dim_;
    c.periodic = true;
    c.knots = fullKnotVector({}, k_, x_.front(), x_.back(), true);
    for (int i = 0; i <= k_; ++i) c.coefficients.insert(c.coefficients.end(), value.begin(), value.end());
    c.residual = fp;
    c.smoothingP = 0.0;
    return c;
  }

  double trace() const { return qr_.trace(); }
  int unknownCount() const { return unknowns(static_cast<int>(t_.size())); }
  int knotCount() const { return static_cast<int>(t_.size()); }

 private:
  // First banded (non-tail) column of a row over B-splines first..first+count-1.
  int rowKey(int first, int count, int nu, int banded) const {
    int key = INT_MAX;
    for (int i = 0; i < count; ++i) {
      const int c = column(first + i, nu);
      if (c < banded) key = std::min(key, c);
    }
    return key;
  }

  double addDataRow(BandedGivensQr& qr, int it, int nu) {
    int cols[8];
    double vals[8];
    const double* h = &basis_[static_cast<size_t>(it) * (k_ + 1)];
    const int l = span_[it];
    for (int i = 0; i <= k_; ++i) {
      cols[i] = column(l - k_ + i, nu);
      vals[i] = h[i] * w_[it];
    }
    for (int d = 0; d < dim_; ++d) rhs_[d] = y_[static_cast<size_t>(it) * dim_ + d] * w_[it];
    return qr.addRow(cols, vals, k_ + 1, rhs_.data());
  }

  void solveInto(const BandedGivensQr& qr, int nu) {
    const int ncoef = static_cast<int>(t_.size()) - k_ - 1;
    coef_.assign(static_cast<size_t>(ncoef) * dim_, 0.0);
    qr.solve(coef_.data());
    if (periodic_)
      for (int j = nu; j < ncoef; ++j)
        for (int d = 0; d < dim_; ++d) coef_[static_cast<size_t>(j) * dim_ + d] = coef_[static_cast<size_t>(j - nu) * dim_ + d];
  }

  double computeResiduals() {
    double fp = 0.0;
    for (int it = 0; it < mUsed_; ++it) {
      const double* h = &basis_[static_cast<size_t>(it) * (k_ + 1)];
      const int l = span_[it];
      double sum = 0.0;
      for (int d = 0; d < dim_; ++d) {
        double value = 0.0;
        for (int i = 0; i <= k_; ++i) value += coef_[static_cast<size_t>(l - k_ + i) * dim_ + d] * h[i];
        const double r = w_[it] * (value - y_[static_cast<size_t>(it) * dim_ + d]);
        sum += r * r;
      }
      residual_[it] = sum;
      fp += sum;
    }
    return fp;
  }

  const std::vector<double>& x_;
  const std::vector<double>& y_;
  std::vector<double> w_;
  int dim_, k_;
  bool periodic_;
  int m_ = 0, mUsed_ = 0;
  std::vector<double> t_, coef_, basis_, rhs_, residual_, jumps_;
  std::vector<int> span_, key_, order_;
  BandedGivensQr qr_, smooth_;
};

Status validate(const std::vector<double>& t, const std::vector<double>& values, int dim, const std::vector<double>& w,
                const CurveFitOptions& o) {
  const int k = o.degree;
  if (k < 1 || k > 5) return Status::fail("degree must be 1..5, got " + std::to_string(k));
  if (dim < 1) return Status::fail("dim must be >= 1, got " + std::to_string(dim));
  const size_t m = t.size();
  const size_t minimum = o.periodic ? static_cast<size_t>(k) + 2 : static_cast<size_t>(k) + 1;
  if (m < minimum)
    return Status::fail("need at least " + std::to_string(minimum) + " points for a " +
                        (o.periodic ? std::string("periodic") : std::string("open")) + " fit of degree " +
                        std::to_string(k) + ", got " + std::to_string(m));
  if (values.size() != m * static_cast<size_t>(dim))
    return Status::fail("values has " + std::to_string(values.size()) + " numbers, expected m*dim = " +
                        std::to_string(m * dim));
  if (!w.empty() && w.size() != m)
    return Status::fail("weights has " + std::to_string(w.size()) + " numbers, expected " + std::to_string(m));
  if (!std::isfinite(o.smoothing) || o.smoothing < 0.0)
    return Status::fail("smoothing S must be a finite number >= 0, got " + std::to_string(o.smoothing));
  for (size_t i = 0; i < m; ++i) {
    if (!std::isfinite(t[i])) return Status::fail("parameter t[" + std::to_string(i) + "] is not finite");
    if (i > 0 && !(t[i] > t[i - 1]))
      return Status::fail("parameters must increase strictly: t[" + std::to_string(i) + "] = " + std::to_string(t[i]) +
                          " <= t[" + std::to_string(i - 1) + "] = " + std::to_string(t[i - 1]));
    if (!w.empty() && !(std::isfinite(w[i]) && w[i] > 0.0))
      return Status::fail("weight w[" + std::to_string(i) + "] must be finite and > 0");
    for (int d = 0; d < dim; ++d)
      if (!std::isfinite(values[i * dim + d]))
        return Status::fail("value of point " + std::to_string(i) + " (coordinate " + std::to_string(d) +
                            ") is not finite");
  }
  return Status::ok();
}

}  // namespace

Result<BSplineCurve> fitCurve(const std::vector<double>& t, const std::vector<double>& values, int dim,
                              const std::vector<double>& w, const CurveFitOptions& options) {
  if (Status s = validate(t, values, dim, w, options); !s) return Result<BSplineCurve>::failFrom(s);
  const int k = options.degree;
  const bool periodic = options.periodic;
  const double s = options.smoothing;
  const int m = static_cast<int>(t.size());
  const double inf = std::numeric_limits<double>::infinity();
  CurveFitter fit(t, values, dim, w, k, periodic);
  const int nmin = 2 * k + 2, nmax = fit.nmax();

  if (s == 0.0) {
    fit.setKnots(interpolationKnots(t, k, periodic));
    const double fp = fit.leastSquares();
    return fit.curve(fp, inf);
  }

  const double acc = kTolerance * s;
  KnotIntervals knots;
  double fp0 = 0.0, fpold = 0.0, fp = 0.0, fpms = 0.0;
  int nplus = 0;
  bool polynomialPass = false;  // FITPACK ier = -2: the first, knot-free pass of fpcurf
  if (periodic) {
    std::vector<double> constant;
    fp0 = fit.constantFit(constant);
    if (fp0 - s < acc || nmax == nmin) return fit.constantCurve(constant, fp0);
    fpold = fp0;
    nplus = 1;
    const int mm = (m + 1) / 2;  // FITPACK's middle point, 1-based
    knots.interior = {t[mm - 1]};
    knots.dataCount = {mm - 2, m - 1 - mm};
  } else {
    knots.dataCount = {m - 2};
    polynomialPass = true;
  }
  knots.residual.assign(knots.dataCount.size(), 0.0);

  // Each pass adds at least one knot or ends, so m + 2 passes always suffice.
  bool interpolating = false;
  for (int pass = 0; pass <= m + 2; ++pass) {
    fit.setKnots(interpolating ? interpolationKnots(t, k, periodic) : knots.interior);
    fp = fit.leastSquares();
    if (polynomialPass) fp0 = fp;
    fpms = fp - s;
    if (std::abs(fpms) < acc) return fit.curve(fp, inf);
    if (fpms < 0.0) break;
    if (fit.knotCount() >= nmax) return fit.curve(fp, inf);
    if (polynomialPass) {
      nplus = 1;
      polynomialPass = false;
    } else {
      // Add about as many knots as the last ones' rate of decrease of F
      // suggests, at least half and at most double the previous number.
      double npl1 = nplus * 2.0;
      if (fpold - fp > acc) npl1 = std::trunc(nplus * fpms / (fpold - fp));
      npl1 = std::min(npl1, 1e9);
      nplus = std::min(nplus * 2, std::max({static_cast<int>(npl1), nplus / 2, 1}));
    }
    fpold = fp;
    fit.intervalResiduals(knots);
    int added = 0;
    for (int i = 0; i < nplus; ++i) {
      if (!addKnotAtLargestResidual(t, knots)) break;
      ++added;
      if (static_cast<int>(knots.interior.size()) + 2 * k + 2 >= nmax) {
        interpolating = true;
        break;
      }
    }
    // No interval with data left to split: the least-squares spline is final.
    if (added == 0) return fit.curve(fp, inf);
  }
  // The least-squares polynomial already satisfies F <= S.
  if (polynomialPass || fpms >= 0.0) return fit.curve(fp, inf);

  fit.prepareSmoothing();
  const double pStart = fit.unknownCount() / fit.trace();
  SmoothingSearch search = findSmoothingParameter(fp0, fp, s, pStart, kTolerance, kMaxIterations,
                                                  [&](double p) { return fit.smoothing(p); });
  return fit.curve(search.residual, search.p);
}

double dataPolylineLength(const std::vector<double>& t, const std::vector<double>& values, int dim) {
  double length = 0.0;
  for (size_t i = 1; i < t.size(); ++i) {
    double d2 = dim == 1 ? (t[i] - t[i - 1]) * (t[i] - t[i - 1]) : 0.0;
    for (int d = 0; d < dim; ++d) {
      const double e = values[i * dim + d] - values[(i - 1) * dim + d];
      d2 += e * e;
    }
    length += std::sqrt(d2);
  }
  return length;
}

}  // namespace bf
