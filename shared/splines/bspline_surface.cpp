// Evaluation of tensor-product B-spline surfaces and their partial
// derivatives (Dierckx 1993 sec. 2.1, FITPACK bispev/parder; thesis Chapter
// IV-B: the derivative of the tensor product is the product of the basis
// derivatives), and knot insertion by rows of coefficients (Boehm 1980).
#include "splines/bspline_surface.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "splines/bspline_basis.h"

namespace bf {
namespace {

// Sum over the (ku+1) x (kv+1) active coefficients with basis rows bu, bv.
void accumulate(const BSplineSurface& s, int lu, int lv, const double* bu, const double* bv, Eigen::VectorXd& out) {
  const int ku = s.degreeU, kv = s.degreeV, ncv = s.coefficientsV(), dim = s.dim;
  out.setZero(dim);
  for (int i = 0; i <= ku; ++i) {
    if (bu[i] == 0.0) continue;
    const int ci = lu - ku + i;
    for (int j = 0; j <= kv; ++j) {
      const double w = bu[i] * bv[j];
      if (w == 0.0) continue;
      const double* c = &s.coefficients[(static_cast<size_t>(ci) * ncv + (lv - kv + j)) * dim];
      for (int d = 0; d < dim; ++d) out[d] += w * c[d];
    }
  }
}

// Periodic directions wrap the parameter into [a, b), open ones clamp it.
double intoDomain(double x, double a, double b, bool periodic) {
  if (periodic && b > a) {
    x = a + std::fmod(x - a, b - a);
    return x < a ? x + (b - a) : x;
  }
  return std::clamp(x, a, b);
}

}  // namespace

Eigen::VectorXd evaluateSurface(const BSplineSurface& s, double u, double v, int du, int dv) {
  Eigen::VectorXd out = Eigen::VectorXd::Zero(s.dim);
  if (du < 0 || dv < 0 || du > s.degreeU || dv > s.degreeV) return out;
  u = intoDomain(u, s.uBegin(), s.uEnd(), s.periodicU);
  v = intoDomain(v, s.vBegin(), s.vEnd(), s.periodicV);
  const int lu = findKnotSpan(s.knotsU, s.degreeU, u), lv = findKnotSpan(s.knotsV, s.degreeV, v);
  double bu[64], bv[64];
  evaluateBasisDerivatives(s.knotsU, s.degreeU, u, lu, du, bu);
  evaluateBasisDerivatives(s.knotsV, s.degreeV, v, lv, dv, bv);
  accumulate(s, lu, lv, bu + du * (s.degreeU + 1), bv + dv * (s.degreeV + 1), out);
  return out;
}

SurfaceDerivatives evaluateSurfaceDerivatives(const BSplineSurface& s, double u, double v) {
  u = intoDomain(u, s.uBegin(), s.uEnd(), s.periodicU);
  v = intoDomain(v, s.vBegin(), s.vEnd(), s.periodicV);
  const int lu = findKnotSpan(s.knotsU, s.degreeU, u), lv = findKnotSpan(s.knotsV, s.degreeV, v);
  const int ou = std::min(2, s.degreeU), ov = std::min(2, s.degreeV);
  double bu[64] = {0}, bv[64] = {0};
  evaluateBasisDerivatives(s.knotsU, s.degreeU, u, lu, ou, bu);
  evaluateBasisDerivatives(s.knotsV, s.degreeV, v, lv, ov, bv);
  const int su = s.degreeU + 1, sv = s.degreeV + 1;
  double zeroU[8] = {0}, zeroV[8] = {0};
  auto rowU = [&](int d) { return d <= ou ? bu + d * su : zeroU; };
  auto rowV = [&](int d) { return d <= ov ? bv + d * sv : zeroV; };
  SurfaceDerivatives out;
  accumulate(s, lu, lv, rowU(0), rowV(0), out.s);
  accumulate(s, lu, lv, rowU(1), rowV(0), out.su);
  accumulate(s, lu, lv, rowU(0), rowV(1), out.sv);
  accumulate(s, lu, lv, rowU(2), rowV(0), out.suu);
  accumulate(s, lu, lv, rowU(1), rowV(1), out.suv);
  accumulate(s, lu, lv, rowU(0), rowV(2), out.svv);
  return out;
}

void insertSurfaceKnot(BSplineSurface& s, int direction, double x) {
  const int ncu = s.coefficientsU(), ncv = s.coefficientsV(), dim = s.dim;
  if (direction == 0) {
    // With u-major storage a row of coefficients (all j, all d) is one
    // "coefficient" of a curve in u with ncv * dim coordinates.
    insertKnot(s.knotsU, s.coefficients, s.degreeU, ncv * dim, x);
    s.periodicU = false;
    return;
  }
  // In v the coefficients are transposed into v-major order, the knot is
  // inserted there, and the result transposed back.
  std::vector<double> vMajor(s.coefficients.size());
  for (int i = 0; i < ncu; ++i)
    for (int j = 0; j < ncv; ++j)
      for (int d = 0; d < dim; ++d)
        vMajor[(static_cast<size_t>(j) * ncu + i) * dim + d] = s.coefficients[(static_cast<size_t>(i) * ncv + j) * dim + d];
  insertKnot(s.knotsV, vMajor, s.degreeV, ncu * dim, x);
  const int ncv1 = ncv + 1;
  s.coefficients.assign(vMajor.size(), 0.0);
  for (int j = 0; j < ncv1; ++j)
    for (int i = 0; i < ncu; ++i)
      for (int d = 0; d < dim; ++d)
        s.coefficients[(static_cast<size_t>(i) * ncv1 + j) * dim + d] = vMajor[(static_cast<size_t>(j) * ncu + i) * dim + d];
  s.periodicV = false;
}

}  // namespace bf
