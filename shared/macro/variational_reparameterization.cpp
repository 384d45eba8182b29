// Variational reparameterization of a patch along its principal directions
// (thesis Chapter VI-C: w_L I_L + w_A I_A + w_O I_O + w_N I_N, VI-C.2's
// functionals on X = S o xi), minimised by nonlinear Gauss-Seidel:
// one interior node at a time, an over-relaxed 2 x 2 Newton step on the
// energy of its four cells (finite differences) with a backtracking line
// search that refuses any fold.
//
// Departures from the thesis's formulas, and why:
// - I_N: the thesis's (v2 . grad xi)^2 + (v1 . grad eta)^2 ties xi to v1; a
//   gyral rib may run along either principal direction, and the directions
//   have no sign, so each iso-line tangent pays sin^2(2 t) (t its angle to
//   d1): 0 along d1 or d2.  Written with the pulled-back sign-free tensor
//   B = J^T (d1 d1^T - d2 d2^T) J, cos 2t = x^T B x / x^T G x for a parameter
//   direction x, so B can be interpolated where a unit vector could not.
// - The weight a = (k1 - k2) / (|k1| + |k2|) on I_N, and the area element:
//   misalignment is paid per unit of surface where the directions mean
//   something, so the optimiser cannot lower it by shrinking cells.
// - Each term is divided by the patch's area A (or A^2) so that the default
//   weights mean the same on a 2 mm and a 20 mm patch.
#include "macro/variational_reparameterization.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "splines/spline_surface_geometry.h"

namespace bf {

namespace {

// (k1 - k2) / (|k1| + |k2|), 0 where both vanish.  kappa0 (a millionth of the
// curvature of the patch's own size) keeps the ratio of two rounding errors
// on a flat part from being anything in [0, 1].
double anisotropy(double k1, double k2, double kappa0) {
  const double s = std::abs(k1) + std::abs(k2);
  return s > 0 ? std::abs(k1 - k2) / (s + kappa0) : 0.0;
}

double patchSize(const BSplineSurface& s) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (size_t k = 0; k + 2 < s.coefficients.size(); k += 3) {
    const Eigen::Vector3d p(s.coefficients[k], s.coefficients[k + 1], s.coefficients[k + 2]);
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return (hi - lo).norm();
}

Status checkPatch(const BSplineSurface& s) {
  if (s.dim != 3)
    return Status::fail("reparameterization: the patch must have dim 3, got " + std::to_string(s.dim));
  if (s.periodicU || s.periodicV) return Status::fail("reparameterization: the patch must not be periodic");
  if (s.degreeU < 1 || s.degreeV < 1 || s.coefficientsU() <= s.degreeU || s.coefficientsV() <= s.degreeV)
    return Status::fail("reparameterization: the patch's knots do not match its degrees");
  const size_t count = static_cast<size_t>(s.coefficientsU()) * s.coefficientsV() * 3;
  if (s.coefficients.size() != count)
    return Status::fail("reparameterization: the patch has " + std::to_string(s.coefficients.size()) +
                        " coefficient numbers, its knots need " + std::to_string(count));
  for (double c : s.coefficients)
    if (!std::isfinite(c))
      return Status::fail("reparameterization: the patch has a coefficient that is not finite");
  const double eps = 1e-12;
  if (std::abs(s.uBegin()) > eps || std::abs(s.uEnd() - 1) > eps || std::abs(s.vBegin()) > eps ||
      std::abs(s.vEnd() - 1) > eps)
    return Status::fail("reparameterization: the patch's domain must be [0,1]^2, got [" +
                        std::to_string(s.uBegin()) + ", " + std::to_string(s.uEnd()) + "] x [" +
                        std::to_string(s.vBegin()) + ", " + std::to_string(s.vEnd()) + "]");
  return Status::ok();
}

// What the energy needs of the patch at a parameter point: its first form
// G, the sign-free direction tensor B and the anisotropy a.
struct FieldSample {
  double g11, g12, g22, b11, b12, b22, a;
};

// The fields on a regular m x m grid of [0,1]^2 (corners included),
// interpolated bilinearly: surfaceGeometry once per sample instead of once per
// trial position (hundreds of thousands per patch).
class PatchField {
 public:
  Status sample(const BSplineSurface& patch, int m) {
    m_ = m;
    samples_.resize(static_cast<size_t>(m) * m);
    const double kappa0 = 1e-6 / std::max(patchSize(patch), 1e-300);
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < m; ++j) {
        const double u = static_cast<double>(i) / (m - 1), v = static_cast<double>(j) / (m - 1);
        auto geo = surfaceGeometry(patch, u, v);
        if (!geo) return Status::fail("reparameterization: " + geo.message());
        const SurfaceJet jet = surfaceJet(patch, u, v);
        // w_k = J^T d_k: (w_k . x) is the component along d_k of the 3D tangent J x.
        const Eigen::Vector2d w1(jet.su.dot(geo->direction1), jet.sv.dot(geo->direction1));
        const Eigen::Vector2d w2(jet.su.dot(geo->direction2), jet.sv.dot(geo->direction2));
        const Eigen::Matrix2d B = w1 * w1.transpose() - w2 * w2.transpose();
        const Eigen::Matrix2d& G = geo->firstForm;
        FieldSample f{
            G(0, 0), G(0, 1), G(1, 1), B(0, 0), B(0, 1), B(1, 1), anisotropy(geo->k1, geo->k2, kappa0)};
        for (double x : {f.g11, f.g12, f.g22, f.b11, f.b12, f.b22, f.a})
          if (!std::isfinite(x))
            return Status::fail("reparameterization: the patch's geometry is not finite at (u, v) = (" +
                                std::to_string(u) + ", " + std::to_string(v) + ")");
        samples_[static_cast<size_t>(i) * m + j] = f;
      }
    // surfaceGeometry's test (s_u x s_v against |s_u| |s_v|) is an angle and
    // passes a collapsed side (s_v ~ 0 along a pole): compare the area
    // element with its mean instead.
    double mean = 0;
    for (const FieldSample& f : samples_) mean += std::sqrt(std::max(f.g11 * f.g22 - f.g12 * f.g12, 0.0));
    mean /= samples_.size();
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < m; ++j) {
        const FieldSample& f = samples_[static_cast<size_t>(i) * m + j];
        if (!(std::sqrt(std::max(f.g11 * f.g22 - f.g12 * f.g12, 0.0)) > 1e-8 * mean))
          return Status::fail("reparameterization: the patch is singular at (u, v) = (" +
                              std::to_string(static_cast<double>(i) / (m - 1)) + ", " +
                              std::to_string(static_cast<double>(j) / (m - 1)) + "): |s_u x s_v| = 0");
      }
    return Status::ok();
  }

  FieldSample at(double u, double v) const {
    const double x = std::clamp(u, 0.0, 1.0) * (m_ - 1), y = std::clamp(v, 0.0, 1.0) * (m_ - 1);
    const int i = std::min(static_cast<int>(x), m_ - 2), j = std::min(static_cast<int>(y), m_ - 2);
    const double fx = x - i, fy = y - j;
    const FieldSample& s00 = samples_[static_cast<size_t>(i) * m_ + j];
    const FieldSample& s01 = samples_[static_cast<size_t>(i) * m_ + j + 1];
    const FieldSample& s10 = samples_[static_cast<size_t>(i + 1) * m_ + j];
    const FieldSample& s11 = samples_[static_cast<size_t>(i + 1) * m_ + j + 1];
    const double w00 = (1 - fx) * (1 - fy), w01 = (1 - fx) * fy, w10 = fx * (1 - fy), w11 = fx * fy;
    auto mix = [&](double FieldSample::*p) {
      return w00 * s00.*p + w01 * s01.*p + w10 * s10.*p + w11 * s11.*p;
    };
    return {mix(&FieldSample::g11), mix(&FieldSample::g12), mix(&FieldSample::g22), mix(&FieldSample::b11),
            mix(&FieldSample::b12), mix(&FieldSample::b22), mix(&FieldSample::a)};
  }

 private:
  int m_ = 0;
  std::vector<FieldSample> samples_;
};

// The weighted, normalised energy of lattice cells.
class LatticeEnergy {
 public:
  LatticeEnergy(const PatchField& field, int n, const ReparameterizationOptions& o)
      : field_(field), n_(n), h_(1.0 / (n - 1)), o_(o) {}

  void setArea(double area) {
    invA_ = 1.0 / area;
    invA2_ = invA_ * invA_;
  }

  // Energy of cell (i, j) (corners nodes (i..i+1, j..j+1)) at 2 x 2 Gauss points.
  double cell(const std::vector<Eigen::Vector2d>& x, int i, int j) const {
    const Eigen::Vector2d& c00 = x[i * n_ + j];
    const Eigen::Vector2d& c01 = x[i * n_ + j + 1];
    const Eigen::Vector2d& c10 = x[(i + 1) * n_ + j];
    const Eigen::Vector2d& c11 = x[(i + 1) * n_ + j + 1];
    static const double kG[2] = {0.5 - 0.5 / std::sqrt(3.0), 0.5 + 0.5 / std::sqrt(3.0)};
    double sumL = 0, sumA = 0, sumO = 0, sumN = 0;
    for (double a : kG)
      for (double b : kG) {
        const Eigen::Vector2d p = (1 - a) * ((1 - b) * c00 + b * c01) + a * ((1 - b) * c10 + b * c11);
        const Eigen::Vector2d xr = ((1 - b) * (c10 - c00) + b * (c11 - c01)) / h_;
        const Eigen::Vector2d xs = ((1 - a) * (c01 - c00) + a * (c11 - c10)) / h_;
        const FieldSample f = field_.at(p[0], p[1]);
        const double g11 = f.g11 * xr[0] * xr[0] + 2 * f.g12 * xr[0] * xr[1] + f.g22 * xr[1] * xr[1];
        const double g22 = f.g11 * xs[0] * xs[0] + 2 * f.g12 * xs[0] * xs[1] + f.g22 * xs[1] * xs[1];
        const double g12 =
            f.g11 * xr[0] * xs[0] + f.g12 * (xr[0] * xs[1] + xr[1] * xs[0]) + f.g22 * xr[1] * xs[1];
        const double det = std::max(g11 * g22 - g12 * g12, 0.0);
        sumL += g11 + g22;
        sumA += det;
        sumO += g12 * g12;
        if (f.a > 0 && g11 > 0 && g22 > 0) {
          const double cr = (f.b11 * xr[0] * xr[0] + 2 * f.b12 * xr[0] * xr[1] + f.b22 * xr[1] * xr[1]) / g11;
          const double cs = (f.b11 * xs[0] * xs[0] + 2 * f.b12 * xs[0] * xs[1] + f.b22 * xs[1] * xs[1]) / g22;
          sumN += f.a * ((1 - cr * cr) + (1 - cs * cs)) * std::sqrt(det);  // sin^2 2t = 1 - cos^2 2t
        }
      }
    // Each Gauss point stands for a quarter of the cell's h^2; every term has the thesis's 1/2.
    const double q = 0.125 * h_ * h_;
    return q * (o_.wLength * sumL * invA_ + o_.wArea * sumA * invA2_ + o_.wOrthogonality * sumO * invA2_ +
                o_.wAlignment * sumN * invA_);
  }

  // sqrt(det g) integrated over the lattice: the patch's area at xi = r.
  double area(const std::vector<Eigen::Vector2d>& x) const {
    static const double kG[2] = {0.5 - 0.5 / std::sqrt(3.0), 0.5 + 0.5 / std::sqrt(3.0)};
    double sum = 0;
    for (int i = 0; i + 1 < n_; ++i)
      for (int j = 0; j + 1 < n_; ++j)
        for (double a : kG)
          for (double b : kG) {
            const Eigen::Vector2d p = (1 - a) * ((1 - b) * x[i * n_ + j] + b * x[i * n_ + j + 1]) +
                                      a * ((1 - b) * x[(i + 1) * n_ + j] + b * x[(i + 1) * n_ + j + 1]);
            const FieldSample f = field_.at(p[0], p[1]);
            sum += std::sqrt(std::max(f.g11 * f.g22 - f.g12 * f.g12, 0.0));
          }
    return 0.25 * h_ * h_ * sum;
  }

  double total(const std::vector<Eigen::Vector2d>& x) const {
    double e = 0;
    for (int i = 0; i + 1 < n_; ++i)
      for (int j = 0; j + 1 < n_; ++j) e += cell(x, i, j);
    return e;
  }

 private:
  const PatchField& field_;
  int n_;
  double h_;
  const ReparameterizationOptions& o_;
  double invA_ = 1, invA2_ = 1;
};

// det(d xi / d r) at the 4 corners of cell (i, j), in units of the identity's.
double smallestCornerJacobian(const std::vector<Eigen::Vector2d>& x, int n, int i, int j) {
  const Eigen::Vector2d& c00 = x[i * n + j];
  const Eigen::Vector2d& c01 = x[i * n + j + 1];
  const Eigen::Vector2d& c10 = x[(i + 1) * n + j];
  const Eigen::Vector2d& c11 = x[(i + 1) * n + j + 1];
  auto det = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a[0] * b[1] - a[1] * b[0]; };
  const double h2 = 1.0 / ((n - 1.0) * (n - 1.0));
  const double j00 = det(c10 - c00, c01 - c00), j10 = det(c10 - c00, c11 - c10);
  const double j01 = det(c11 - c01, c01 - c00), j11 = det(c11 - c01, c11 - c10);
  return std::min(std::min(j00, j10), std::min(j01, j11)) / h2;
}

// Cell (i, j)'s corner Jacobians summed (their mean over all cells is 1 for an onto map).
double cornerJacobianSum(const std::vector<Eigen::Vector2d>& x, int n, int i, int j) {
  const Eigen::Vector2d& c00 = x[i * n + j];
  const Eigen::Vector2d& c01 = x[i * n + j + 1];
  const Eigen::Vector2d& c10 = x[(i + 1) * n + j];
  const Eigen::Vector2d& c11 = x[(i + 1) * n + j + 1];
  auto det = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a[0] * b[1] - a[1] * b[0]; };
  const double h2 = 1.0 / ((n - 1.0) * (n - 1.0));
  return (det(c10 - c00, c01 - c00) + det(c10 - c00, c11 - c10) + det(c11 - c01, c01 - c00) +
          det(c11 - c01, c11 - c10)) /
         h2;
}

// The lattice cell of (u, v) and the local coordinates in it.
void locate(int n, double u, double v, int& i, int& j, double& a, double& b) {
  const double x = std::clamp(u, 0.0, 1.0) * (n - 1), y = std::clamp(v, 0.0, 1.0) * (n - 1);
  i = std::min(static_cast<int>(x), n - 2);
  j = std::min(static_cast<int>(y), n - 2);
  a = x - i;
  b = y - j;
}

// The map's value and Jacobian columns d xi / du, d xi / dv at (u, v).
void mapJet(const GridMap& map, double u, double v, Eigen::Vector2d& xi, Eigen::Vector2d& xu,
            Eigen::Vector2d& xv) {
  const int n = map.n;
  if (n < 2 || map.nodes.size() != static_cast<size_t>(n) * n) {
    xi = {u, v};
    xu = {1, 0};
    xv = {0, 1};
    return;
  }
  int i, j;
  double a, b;
  locate(n, u, v, i, j, a, b);
  const Eigen::Vector2d& c00 = map.nodes[i * n + j];
  const Eigen::Vector2d& c01 = map.nodes[i * n + j + 1];
  const Eigen::Vector2d& c10 = map.nodes[(i + 1) * n + j];
  const Eigen::Vector2d& c11 = map.nodes[(i + 1) * n + j + 1];
  xi = (1 - a) * ((1 - b) * c00 + b * c01) + a * ((1 - b) * c10 + b * c11);
  xu = ((1 - b) * (c10 - c00) + b * (c11 - c01)) * (n - 1);
  xv = ((1 - a) * (c01 - c00) + a * (c11 - c10)) * (n - 1);
}

}  // namespace

Eigen::Vector2d GridMap::operator()(double u, double v) const {
  Eigen::Vector2d xi, xu, xv;
  mapJet(*this, u, v, xi, xu, xv);
  return xi;
}

double principalAlignmentDegrees(const BSplineSurface& patch, const GridMap& map, int samples) {
  if (patch.dim != 3 || samples < 1) return std::numeric_limits<double>::quiet_NaN();
  const double kappa0 = 1e-6 / std::max(patchSize(patch), 1e-300);
  double sumW = 0, sumWAngle = 0;
  for (int i = 0; i < samples; ++i)
    for (int j = 0; j < samples; ++j) {
      const double u = (i + 0.5) / samples, v = (j + 0.5) / samples;
      Eigen::Vector2d xi, xu, xv;
      mapJet(map, u, v, xi, xu, xv);
      const double pu = patch.uBegin() + xi[0] * (patch.uEnd() - patch.uBegin());
      const double pv = patch.vBegin() + xi[1] * (patch.vEnd() - patch.vBegin());
      auto geo = surfaceGeometry(patch, pu, pv);
      if (!geo) return std::numeric_limits<double>::quiet_NaN();
      const SurfaceJet jet = surfaceJet(patch, pu, pv);
      // Tangents of S o map: J_S (d xi / du), J_S (d xi / dv); in the tangent plane already.
      const Eigen::Vector3d tu = jet.su * xu[0] + jet.sv * xu[1], tv = jet.su * xv[0] + jet.sv * xv[1];
      auto angle = [&](const Eigen::Vector3d& t) {
        const double c1 = std::abs(t.dot(geo->direction1)), c2 = std::abs(t.dot(geo->direction2));
        return std::atan2(std::min(c1, c2), std::max(c1, c2));  // to the nearer direction: [0, pi/4]
      };
      const double w = anisotropy(geo->k1, geo->k2, kappa0) * tu.cross(tv).norm();
      sumW += w;
      sumWAngle += w * 0.5 * (angle(tu) + angle(tv));
    }
  return sumW > 0 ? sumWAngle / sumW * 180.0 / M_PI : 0.0;
}

Result<ReparameterizationResult> reparameterizeAlongPrincipalDirections(const BSplineSurface& patch,
                                                                        const ReparameterizationOptions& o) {
  using R = Result<ReparameterizationResult>;
  if (o.lattice < 2)
    return R::fail("reparameterization: the lattice needs at least 2 nodes a side, got " +
                   std::to_string(o.lattice));
  if (o.fieldGrid < 3)
    return R::fail("reparameterization: fieldGrid must be at least 3, got " + std::to_string(o.fieldGrid));
  for (double w : {o.wLength, o.wArea, o.wOrthogonality, o.wAlignment})
    if (!(w >= 0) || !std::isfinite(w))
      return R::fail("reparameterization: the weights must be finite and >= 0");
  if (o.maxSweeps < 0) return R::fail("reparameterization: maxSweeps must be >= 0");
  if (!(o.minJacobianFraction > 0 && o.minJacobianFraction < 1))
    return R::fail("reparameterization: minJacobianFraction must be in (0, 1)");
  if (!(o.tolerance >= 0)) return R::fail("reparameterization: tolerance must be >= 0");
  if (Status s = checkPatch(patch); !s) return R::failFrom(s);

  PatchField field;
  if (Status s = field.sample(patch, o.fieldGrid); !s) return R::failFrom(s);

  const int n = o.lattice;
  const double h = 1.0 / (n - 1);
  // r_ij = (i/(n-1), j/(n-1)) computed as a division, the way a neighbour or
  // the caller computes it, so that the fixed border is r to the last bit.
  std::vector<Eigen::Vector2d> x(static_cast<size_t>(n) * n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      x[i * n + j] = {static_cast<double>(i) / (n - 1), static_cast<double>(j) / (n - 1)};
  LatticeEnergy energy(field, n, o);
  const double area = energy.area(x);
  if (!(area > 0) || !std::isfinite(area)) return R::fail("reparameterization: the patch has no area");
  energy.setArea(area);

  ReparameterizationResult result;
  result.energyBefore = energy.total(x);

  // The energy of node k's (up to) four cells; only they change when it moves.
  auto local = [&](int i, int j) {
    double e = 0;
    for (int ci = i - 1; ci <= i; ++ci)
      for (int cj = j - 1; cj <= j; ++cj) e += energy.cell(x, ci, cj);
    return e;
  };
  auto unfolded = [&](int i, int j) {
    for (int ci = i - 1; ci <= i; ++ci)
      for (int cj = j - 1; cj <= j; ++cj)
        if (!(smallestCornerJacobian(x, n, ci, cj) > o.minJacobianFraction)) return false;
    return true;
  };

  // Over-relaxed steps (nonlinear SOR): the slow modes of Gauss-Seidel are
  // smooth shifts of many nodes at once (a shear to undo), each node's own
  // minimum undershoots them.  1.3 took the bent torus test from 54 sweeps to
  // 38 at a tight tolerance; the line search halves an overshooting step.
  const double kOverRelaxation = 1.3;
  const double fd = 1e-3 * h;       // finite-difference step for the node's gradient and Hessian
  const double maxStep = 0.25 * h;  // trust radius: a node moves at most a quarter cell per visit
  int sweeps = 0;
  double current = result.energyBefore;
  for (; sweeps < o.maxSweeps; ++sweeps) {
    double lowered = 0;  // the sweep's energy decrease, from the local energies
    // Alternate the visiting order so that corrections travel both ways in as many sweeps.
    const bool forward = sweeps % 2 == 0;
    for (int a = 1; a < n - 1; ++a)
      for (int b = 1; b < n - 1; ++b) {
        const int i = forward ? a : n - 1 - a, j = forward ? b : n - 1 - b;
        Eigen::Vector2d& p = x[i * n + j];
        const Eigen::Vector2d p0 = p;
        const double e0 = local(i, j);
        auto at = [&](double dx, double dy) {
          p = p0 + Eigen::Vector2d(dx, dy);
          return local(i, j);
        };
        const double exp_ = at(fd, 0), exm = at(-fd, 0), eyp = at(0, fd), eym = at(0, -fd), exy = at(fd, fd);
        p = p0;
        const Eigen::Vector2d grad((exp_ - exm) / (2 * fd), (eyp - eym) / (2 * fd));
        Eigen::Matrix2d H;
        H(0, 0) = (exp_ - 2 * e0 + exm) / (fd * fd);
        H(1, 1) = (eyp - 2 * e0 + eym) / (fd * fd);
        H(0, 1) = H(1, 0) = (exy - exp_ - eyp + e0) / (fd * fd);
        if (!(grad.norm() > 0) || !grad.allFinite()) continue;
        Eigen::Vector2d step;
        const double detH = H.determinant();
        if (H(0, 0) > 0 && detH > 0 && std::isfinite(detH))
          step = -H.inverse() * grad;
        else
          step = -grad / grad.norm() * maxStep;  // not convex here: go downhill by the trust radius
        step *= kOverRelaxation;
        if (step.norm() > maxStep) step *= maxStep / step.norm();
        bool accepted = false;
        double e1 = e0;
        for (int halving = 0; halving < 12 && !accepted; ++halving, step *= 0.5) {
          p = p0 + step;
          accepted = unfolded(i, j) && (e1 = local(i, j)) < e0;
        }
        if (!accepted) {
          p = p0;
          continue;
        }
        lowered += e0 - e1;
      }
    current -= lowered;
    if (lowered <= o.tolerance * std::abs(current)) {
      ++sweeps;
      break;
    }
  }

  result.sweeps = sweeps;
  result.energyAfter = energy.total(x);
  double minJ = std::numeric_limits<double>::infinity(), sumJ = 0;
  for (int i = 0; i + 1 < n; ++i)
    for (int j = 0; j + 1 < n; ++j) {
      minJ = std::min(minJ, smallestCornerJacobian(x, n, i, j));
      sumJ += cornerJacobianSum(x, n, i, j);
    }
  result.minJacobianRatio = minJ / (sumJ / (4.0 * (n - 1) * (n - 1)));
  result.map.n = n;
  result.map.nodes = std::move(x);
  result.alignmentBeforeDeg = principalAlignmentDegrees(patch);
  result.alignmentAfterDeg = principalAlignmentDegrees(patch, result.map);
  return result;
}

}  // namespace bf
