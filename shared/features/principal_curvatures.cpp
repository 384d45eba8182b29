// Hamann's osculating-paraboloid curvature estimate with normal refinement
// (see principal_curvatures.h).  B. Hamann 1993, "Curvature approximation for
// triangulated surfaces"; thesis Chapter III-B, steps 1-8.
//
// Speed (tools/bench/curvature.py; goal >= 1 M vertices/s on one core at 1
// ring): the per-vertex work allocates nothing (neighbourhood and
// local-coordinate buffers are reused; a 1-ring is read from the adjacency in
// place), the normal equations are accumulated as the 12 moment sums u^i v^j
// (i + j = 2..4) and 5 right-hand sums they are made of instead of a rank-1
// update of a 5x5 matrix per neighbour, and are solved by an unrolled
// fixed-size LDL^T factorisation; the 2x2 eigen-problem is solved by
// half-angle formulas without trigonometry, the graph's frame in closed form.
// All of it stays in double: the fallback fit shares the same sums.
#include "features/principal_curvatures.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

namespace bf {
namespace {

struct Frame {
  Eigen::Vector3d n, b1, b2;
};

// Step 3: two unit vectors spanning the plane P with normal n, (b1, b2, n)
// right-handed.  b1 comes from the coordinate axis least aligned with n, so
// the cross product is never small.
Frame frameFrom(const Eigen::Vector3d& n) {
  const double ax = std::abs(n.x()), ay = std::abs(n.y()), az = std::abs(n.z());
  const Eigen::Vector3d axis = ax <= ay && ax <= az ? Eigen::Vector3d::UnitX()
                               : ay <= az           ? Eigen::Vector3d::UnitY()
                                                    : Eigen::Vector3d::UnitZ();
  Frame f;
  f.n = n;
  const Eigen::Vector3d b1 = n.cross(axis);
  f.b1 = b1 * (1.0 / b1.norm());
  f.b2 = n.cross(f.b1);
  return f;
}

// Eigen-pairs of the symmetric [[p, q], [q, r]]: e1 >= e2, (c, s) the unit
// eigenvector of e1, at the angle theta = atan2(2q, p - r) / 2 in [-pi/2, pi/2]
// from the first axis.  With h = |((p - r) / 2, q)|, cos 2theta = (p - r) / 2h
// and the half-angle formula is taken on the side where it does not cancel.
void symmetricEigen2(double p, double q, double r, double& e1, double& e2, double& c, double& s) {
  const double m = 0.5 * (p + r), d = 0.5 * (p - r);
  double h = std::sqrt(d * d + q * q);
  if (!std::isfinite(h)) h = std::hypot(d, q);  // overflow of the squares only
  e1 = m + h;
  e2 = m - h;
  if (!(h > 0.0)) {  // umbilic: any direction
    c = 1.0;
    s = 0.0;
  } else if (d >= 0.0) {
    c = std::sqrt(0.5 * (1.0 + d / h));
    s = q / (2.0 * h * c);
  } else {
    s = std::copysign(std::sqrt(0.5 * (1.0 - d / h)), q);
    c = q / (2.0 * h * s);
  }
}

// The normal of the neighbourhood's least-squares plane: the least
// eigenvector of the covariance of p and its neighbours about their centroid,
// turned to n0's side.  n0 itself where the points do not fix a plane (on a
// line, or the two least eigenvalues too close to tell their vectors apart).
Eigen::Vector3d planeNormal(const TriangleMesh& mesh, int vertex, const int* nb, size_t n,
                            const Eigen::Vector3d& n0) {
  const Eigen::Vector3d& p = mesh.vertices[vertex];
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  for (size_t j = 0; j < n; ++j) {  // about p (p itself adds 0 to both)
    const Eigen::Vector3d x = mesh.vertices[nb[j]] - p;
    sum += x;
    second += x * x.transpose();
  }
  const double points = static_cast<double>(n + 1);
  const Eigen::Matrix3d cov = second - sum * sum.transpose() / points;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(cov);
  const Eigen::Vector3d ev = es.eigenvalues();  // increasing
  Eigen::Vector3d normal = es.eigenvectors().col(0);
  if (!(ev[1] - ev[0] > 1e-9 * ev[2]) || !normal.allFinite() || !(normal.squaredNorm() > 0.5)) return n0;
  return normal.dot(n0) < 0.0 ? Eigen::Vector3d(-normal) : normal;
}

// Steps 4-6: neighbours in the frame, and the scale (their RMS tangential
// distance) by which they are divided so that the normal equations are well
// conditioned at any mesh size.  The buffers are reused from vertex to vertex.
struct LocalPoints {
  std::vector<double> u, v, d;  // unscaled, mm
  double scale = 0.0, invScale = 0.0;
};

void toFrame(const TriangleMesh& mesh, int vertex, const int* nb, size_t n, const Frame& f, LocalPoints& lp) {
  if (lp.u.size() < n) {
    lp.u.resize(n);
    lp.v.resize(n);
    lp.d.resize(n);
  }
  const Eigen::Vector3d& p = mesh.vertices[vertex];
  double* u = lp.u.data();
  double* v = lp.v.data();
  double* d = lp.d.data();
  double sum = 0.0;
  for (size_t j = 0; j < n; ++j) {
    const Eigen::Vector3d x = mesh.vertices[nb[j]] - p;
    u[j] = x.dot(f.b1);
    v[j] = x.dot(f.b2);
    d[j] = x.dot(f.n);
    sum += u[j] * u[j] + v[j] * v[j];
  }
  lp.scale = n ? std::sqrt(sum / static_cast<double>(n)) : 0.0;
  if (!(lp.scale > 0.0) || !std::isfinite(lp.scale)) {
    lp.scale = lp.invScale = 0.0;
    return;
  }
  lp.invScale = 1.0 / lp.scale;
}

// Normal equations of d = a u + b v + 1/2 (c20 u^2 + 2 c11 uv + c02 v^2) in
// scaled units, the rows being (u, v, u^2/2, uv, v^2/2): m (lower triangle)
// and rhs.  The pure
// quadratic of Hamann's fit is the trailing 3x3 block of the same system.
struct NormalEquations {
  double m[5][5];
  double rhs[5];
};

NormalEquations normalEquations(const LocalPoints& lp, size_t n) {
  double uu = 0, uv = 0, vv = 0;                      // degree 2
  double uuu = 0, uuv = 0, uvv = 0, vvv = 0;          // degree 3
  double u4 = 0, u3v = 0, u2v2 = 0, uv3 = 0, v4 = 0;  // degree 4
  double du = 0, dv = 0, duu = 0, duv = 0, dvv = 0;   // right-hand side
  const double* pu = lp.u.data();
  const double* pv = lp.v.data();
  const double* pd = lp.d.data();
  const double inv = lp.invScale;
  for (size_t j = 0; j < n; ++j) {
    const double u = pu[j] * inv, v = pv[j] * inv, d = pd[j] * inv;
    const double a = u * u, b = u * v, c = v * v;
    uu += a;
    uv += b;
    vv += c;
    uuu += a * u;
    uuv += a * v;
    uvv += c * u;
    vvv += c * v;
    u4 += a * a;
    u3v += a * b;
    u2v2 += a * c;
    uv3 += b * c;
    v4 += c * c;
    du += d * u;
    dv += d * v;
    duu += d * a;
    duv += d * b;
    dvv += d * c;
  }
  NormalEquations e;
  auto& m = e.m;
  m[0][0] = uu;
  m[1][0] = uv, m[1][1] = vv;
  m[2][0] = 0.5 * uuu, m[2][1] = 0.5 * uuv, m[2][2] = 0.25 * u4;
  m[3][0] = uuv, m[3][1] = uvv, m[3][2] = 0.5 * u3v, m[3][3] = u2v2;
  m[4][0] = 0.5 * uvv, m[4][1] = 0.5 * vvv, m[4][2] = 0.25 * u2v2, m[4][3] = 0.5 * uv3, m[4][4] = 0.25 * v4;
  e.rhs[0] = du, e.rhs[1] = dv, e.rhs[2] = 0.5 * duu, e.rhs[3] = duv, e.rhs[4] = 0.5 * dvv;
  return e;
}

// Normal equations of the order-3 or order-4 height function: the columns
// (u, v, u^2/2, uv, v^2/2) of the paraboloid with slope, then the monomials
// u^i v^(k-i) of degree k = 3..Order, in scaled units.  Each entry is a moment
// u^i v^j of degree 2..2 Order (42 of them for order 4) times the columns'
// factors, so a neighbour costs one moment accumulation instead of a rank-1
// update of the 14x14 matrix.
//
// Weights: on a smooth surface the residual of an order-m fit at distance r
// is the truncated Taylor term, O(r^(m+1)), so neighbour j is weighted by the
// inverse of its square, w = (1 + r^2 / s^2)^-(m+1) (s the RMS tangential
// distance of the neighbourhood: the weights do not depend on the mesh's
// size).  Measured at 2 rings on the irregular 10K sphere / 17K torus (order 4,
// H p50): 2.0e-4 / 3.2e-3 % unweighted, 1.4e-4 / 1.8e-3 % weighted; stronger
// weights gain a little more noise-free and lose it with noise (fewer
// effective points).  Goldfeather & Interrante (2004) style constraints of the
// slope at each neighbour by its vertex normal were also tried and rejected:
// vertex normals of an irregular mesh are off by O(h), which put 1-3 % errors
// into an otherwise 1e-4 % fit (they halve order 4's error with noise, but
// order 2 stays the better choice there).
//
// Approximate (CurvatureFit::kApproximate, and a candidate of kAuto): a
// constant column last, (..., 1), and p itself as one more data point at
// (0, 0, 0), which adds 1 to the constant's own moment only.  Unweighted:
// with noise the residual variance is the same everywhere and equal weights
// give the least variance (Gauss-Markov); the truncation weights above trade
// that variance for bias, which is the wrong trade once noise dominates.
template <int Order, bool Approximate = false>
struct HighOrder {
  static constexpr int kTerms = (Order + 1) * (Order + 2) / 2 - 1 + (Approximate ? 1 : 0);  // 9 or 14 (+1)
  static constexpr int kMoments = 2 * Order + 1;
  double m[kTerms][kTerms];
  double rhs[kTerms];
};

template <int Order, bool Approximate = false>
HighOrder<Order, Approximate> highOrderEquations(const LocalPoints& lp, size_t n) {
  using E = HighOrder<Order, Approximate>;
  constexpr int T = E::kTerms, P = E::kMoments;
  int ei[T], ej[T];
  double factor[T];
  {
    int t = 0;
    for (int k = 1; k <= Order; ++k)
      for (int i = k; i >= 0; --i, ++t) {
        ei[t] = i, ej[t] = k - i;
        factor[t] = k == 2 && i != 1 ? 0.5 : 1.0;
      }
    if (Approximate) ei[t] = ej[t] = 0, factor[t] = 1.0;
  }
  double mom[P][P] = {}, dm[Order + 1][Order + 1] = {};
  const double inv = lp.invScale;
  for (size_t j = 0; j < n; ++j) {
    const double u = lp.u[j] * inv, v = lp.v[j] * inv, d = lp.d[j] * inv;
    double up[P], vp[P];
    double w = 1.0;
    if (!Approximate) {
      const double t = 1.0 / (1.0 + u * u + v * v);
      w = t;
      for (int k = 0; k < Order; ++k) w *= t;  // (1 + r^2)^-(Order + 1)
    }
    up[0] = w;
    vp[0] = 1.0;
    for (int k = 1; k < P; ++k) up[k] = up[k - 1] * u, vp[k] = vp[k - 1] * v;
    for (int a = 0; a < P; ++a)
      for (int b = Approximate ? 0 : std::max(0, 2 - a); a + b < P; ++b) mom[a][b] += up[a] * vp[b];
    for (int a = 0; a <= Order; ++a)
      for (int b = a == 0 && !Approximate ? 1 : 0; a + b <= Order; ++b) dm[a][b] += d * up[a] * vp[b];
  }
  if (Approximate) mom[0][0] += 1.0;  // p at (0, 0, 0): only the constant column is non-zero
  E e;
  for (int r = 0; r < T; ++r) {
    for (int c = 0; c <= r; ++c) e.m[r][c] = factor[r] * factor[c] * mom[ei[r] + ei[c]][ej[r] + ej[c]];
    e.rhs[r] = factor[r] * dm[ei[r]][ej[r]];
  }
  return e;
}

// Step 7: least squares with a relative ridge of 1e-10 (invisible for a
// well-posed fit, decisive for a rank-deficient one), by LDL^T factorisation
// of the N x N system whose lower triangle starts at m[first][first]: the
// pivots are those of Cholesky (the squares of its diagonal) without its
// square roots, one division per column on the critical path.
// `rankDeficient` is set when a pivot is below 1e-8 of the largest diagonal
// entry or not positive (x = 0 then).  The loops are unrolled (GCC and Clang
// both read the pragma) so that the factors stay in registers.
#define BF_UNROLL _Pragma("GCC unroll 8")

template <int N, class Equations>
void solveRidge(const Equations& e, int first, double (&x)[N], bool& rankDeficient) {
  double ld[N][N], l[N][N], dInv[N];  // ld = L D, l = L (below the diagonal)
  double trace = 0.0, maxDiag = -INFINITY;
  BF_UNROLL for (int i = 0; i < N; ++i) {
    const double di = e.m[first + i][first + i];
    trace += di;
    maxDiag = std::max(maxDiag, di);
  }
  const double ridge = 1e-10 * (trace > 0.0 ? trace / N : 1.0);
  double minPivot = INFINITY;
  BF_UNROLL for (int j = 0; j < N; ++j) {
    double pivot = e.m[first + j][first + j] + ridge;
    BF_UNROLL for (int k = 0; k < j; ++k) pivot -= ld[j][k] * l[j][k];
    if (!(pivot > 0.0)) {
      rankDeficient = true;
      BF_UNROLL for (int i = 0; i < N; ++i) x[i] = 0.0;
      return;
    }
    minPivot = std::min(minPivot, pivot);
    dInv[j] = 1.0 / pivot;
    BF_UNROLL for (int i = j + 1; i < N; ++i) {
      double s = e.m[first + i][first + j];
      BF_UNROLL for (int k = 0; k < j; ++k) s -= ld[i][k] * l[j][k];
      ld[i][j] = s;
      l[i][j] = s * dInv[j];
    }
  }
  rankDeficient = minPivot < 1e-8 * maxDiag;
  double y[N];
  BF_UNROLL for (int i = 0; i < N; ++i) {
    double s = e.rhs[first + i];
    BF_UNROLL for (int k = 0; k < i; ++k) s -= l[i][k] * y[k];
    y[i] = s;
  }
  BF_UNROLL for (int i = N - 1; i >= 0; --i) {
    double s = y[i] * dInv[i];
    BF_UNROLL for (int k = i + 1; k < N; ++k) s -= l[k][i] * x[k];
    x[i] = s;
  }
}

#undef BF_UNROLL

struct VertexCurvature {
  double k1 = 0.0, k2 = 0.0;
  Eigen::Vector3d d1, d2, n;
};

// Step 8 for the pure quadratic (c20, c11, c02): k = eigenvalues of -C
// (outward normal, convex positive).
VertexCurvature fromQuadratic(const double (&c)[3], double invScale, const Frame& f) {
  VertexCurvature out;
  double cs, sn;
  symmetricEigen2(-c[0] * invScale, -c[1] * invScale, -c[2] * invScale, out.k1, out.k2, cs, sn);
  out.d1 = cs * f.b1 + sn * f.b2;
  out.n = f.n;
  out.d2 = f.n.cross(out.d1);
  return out;
}

// Curvatures of the graph d = f(u, v) at the origin with slope (a, b) and
// quadratic (c20, c11, c02): shape operator in the orthonormal basis (e1, e2)
// of the graph's tangent plane that Gram-Schmidt makes of t1 = b1 + a n,
// t2 = b2 + b n.  With t = E P, P = [[l11, l12], [0, l22]] and, since (b1, b2,
// n) is orthonormal, l11 = |t1| = sqrt(1 + a^2), l12 = t2.e1 = ab / l11,
// l22 = w / l11 with w = sqrt(1 + a^2 + b^2).  The parameter-space second
// fundamental form against the graph normal is II_w = C / w, and
// II_e = P^-T II_w P^-1 with P^-1 = [[alpha, beta], [0, gamma]].
VertexCurvature fromGraph(const double (&c)[5], double invScale, const Frame& f) {
  const double a = c[0], b = c[1];
  const double w = std::sqrt(1.0 + a * a + b * b), l11 = std::sqrt(1.0 + a * a);
  const double wInv = 1.0 / w, l11Inv = 1.0 / l11;
  const double l12 = a * b * l11Inv;
  const double alpha = l11Inv, beta = -l12 * wInv, gamma = l11 * wInv;  // gamma = 1 / l22
  const Eigen::Vector3d e1 = (f.b1 + a * f.n) * l11Inv;
  const Eigen::Vector3d e2 = (f.b2 + b * f.n - l12 * e1) * gamma;
  const double ws = wInv * invScale;
  const double p = c[2] * ws, q = c[3] * ws, r = c[4] * ws;
  const double e00 = p * alpha * alpha;
  const double e01 = alpha * (p * beta + q * gamma);
  const double e11 = p * beta * beta + 2.0 * q * beta * gamma + r * gamma * gamma;
  VertexCurvature out;
  double cs, sn;
  symmetricEigen2(-e00, -e01, -e11, out.k1, out.k2, cs, sn);
  out.n = (f.n - a * f.b1 - b * f.b2) * wInv;
  out.d1 = cs * e1 + sn * e2;
  out.d2 = out.n.cross(out.d1);
  return out;
}

bool allFinite(const VertexCurvature& c) {
  return std::isfinite(c.k1) && std::isfinite(c.k2) && c.d1.allFinite() && c.d2.allFinite() &&
         c.n.allFinite();
}

// The fit of order 3 or 4 (Order) with the refinement's handling of the
// normal, as for order 2: kGraph evaluates the graph with its slope, kRefit
// turns the frame to the graph's normal and fits again without the linear
// terms, kNone fits without them in the face-normal frame.  False (lp then
// possibly in another frame) when the fit is rank deficient, steeper than
// 45 degrees or not finite: the caller falls back to a lower order.
//
// Approximate: the same with the constant column last (the kRefit / kNone
// solve of the trailing block then has it as its last unknown), the
// curvatures those of the fitted graph at (0, 0): the constant only moves
// the point the graph passes over p, not its shape there.
template <int Order, bool Approximate = false>
bool fitHighOrder(const TriangleMesh& mesh, int vertex, const int* nb, size_t count, Frame frame,
                  LocalPoints& lp, NormalRefinement refinement, VertexCurvature& out) {
  constexpr int T = HighOrder<Order, Approximate>::kTerms;
  HighOrder<Order, Approximate> eq = highOrderEquations<Order, Approximate>(lp, count);
  bool deficient = false;
  if (refinement != NormalRefinement::kNone) {
    double x[T];
    solveRidge<T>(eq, 0, x, deficient);
    if (!deficient && !(x[0] * x[0] + x[1] * x[1] < 1.0) && std::isfinite(x[0]) && std::isfinite(x[1])) {
      // Steeper than 45 degrees: the face-normal frame is that far off (a cap
      // triangle, its angle near 180 degrees at p and its normal in the
      // tangent plane, outweighs the others in the angle-weighted normal).
      // The fit itself still sees the surface: once more in its normal's frame.
      frame = frameFrom((frame.n - x[0] * frame.b1 - x[1] * frame.b2).normalized());
      toFrame(mesh, vertex, nb, count, frame, lp);
      if (!(lp.scale > 0.0)) return false;
      eq = highOrderEquations<Order, Approximate>(lp, count);
      solveRidge<T>(eq, 0, x, deficient);
    }
    if (deficient || !(x[0] * x[0] + x[1] * x[1] < 1.0)) return false;
    if (refinement == NormalRefinement::kGraph) {
      const double c5[5] = {x[0], x[1], x[2], x[3], x[4]};
      out = fromGraph(c5, lp.invScale, frame);
      return allFinite(out);
    }
    frame = frameFrom((frame.n - x[0] * frame.b1 - x[1] * frame.b2).normalized());
    toFrame(mesh, vertex, nb, count, frame, lp);
    if (!(lp.scale > 0.0)) return false;
    eq = highOrderEquations<Order, Approximate>(lp, count);
  }
  double x[T - 2];
  solveRidge<T - 2>(eq, 2, x, deficient);
  if (deficient) return false;
  const double c3[3] = {x[0], x[1], x[2]};
  out = fromQuadratic(c3, lp.invScale, frame);
  return allFinite(out);
}

// CurvatureFit::kAuto's noise report: the pooled RMS residual of the
// order-4 approximation (15 unknowns, p a data point, unweighted, in the
// face-normal frame with the slope terms) at every vertex with degrees of
// freedom left, over at most kAutoSampleVertices vertices at a fixed stride.
constexpr int kAutoSampleVertices = 20000;

double autoNoiseSigma(const TriangleMesh& mesh, const MeshAdjacency& adjacency, const CurvatureOptions& options,
                      const VertexNormals& normals) {
  const int nv = static_cast<int>(mesh.vertices.size());
  const int samples = std::min(nv, kAutoSampleVertices);
  NeighbourhoodCollector collector(mesh, adjacency, options.neighbourhood);
  std::vector<int> collected;
  LocalPoints lp;
  double rss = 0.0, dof = 0.0;  // mm^2, 1
  Eigen::Matrix<double, Eigen::Dynamic, 15> X;
  Eigen::VectorXd y;
  for (int i = 0; i < samples; ++i) {
    const int v = static_cast<int>(static_cast<long long>(i) * nv / samples);
    collector.collect(v, collected);
    const Eigen::Index n = static_cast<Eigen::Index>(collected.size());
    if (n + 1 <= 15) continue;
    const Eigen::Vector3d n0(normals.normals[3 * v], normals.normals[3 * v + 1], normals.normals[3 * v + 2]);
    toFrame(mesh, v, collected.data(), collected.size(), frameFrom(n0), lp);
    if (!(lp.scale > 0.0)) continue;
    X.resize(n + 1, 15);
    y.resize(n + 1);
    for (Eigen::Index j = 0; j <= n; ++j) {  // p last, at (0, 0, 0)
      const double u = j < n ? lp.u[j] * lp.invScale : 0.0, w = j < n ? lp.v[j] * lp.invScale : 0.0;
      int c = 0;
      X(j, c++) = 1.0;
      for (int m = 1; m <= 4; ++m)
        for (int k = m; k >= 0; --k) X(j, c++) = std::pow(u, k) * std::pow(w, m - k);
      y[j] = j < n ? lp.d[j] * lp.invScale : 0.0;
    }
    const Eigen::Matrix<double, 15, 15> XtX = X.transpose() * X;
    Eigen::LDLT<Eigen::Matrix<double, 15, 15>> ldlt(XtX);
    const Eigen::Matrix<double, 15, 1> d = ldlt.vectorD();
    if (ldlt.info() != Eigen::Success || !(d.minCoeff() > 1e-12 * d.maxCoeff())) continue;
    const Eigen::VectorXd e = y - X * ldlt.solve(X.transpose() * y);
    rss += e.squaredNorm() * lp.scale * lp.scale;
    dof += static_cast<double>(n + 1 - 15);
  }
  return dof > 0.0 ? std::sqrt(rss / dof) : 0.0;
}

// The mean square of what H at a vertex differs from the plane fitted to H
// over its 1-ring in its tangent plane (u, v): the smooth surface's H is
// predicted to O(h^2), a fit's error that varies from vertex to vertex is not.
double curvatureRoughness(const TriangleMesh& mesh, const PrincipalCurvatures& c, const MeshAdjacency& adjacency) {
  double sum = 0.0;
  long long counted = 0;
  const int nv = static_cast<int>(c.k1.size());
  for (int v = 0; v < nv; ++v) {
    const int valence = adjacency.valence(v);
    if (valence < 3) continue;
    const Frame f = frameFrom(Eigen::Vector3d(c.normal[3 * v], c.normal[3 * v + 1], c.normal[3 * v + 2]));
    Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
    Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
    double scale2 = 0.0;
    for (const int* w = adjacency.neighboursBegin(v); w != adjacency.neighboursEnd(v); ++w) {
      const Eigen::Vector3d x = mesh.vertices[*w] - mesh.vertices[v];
      scale2 += x.squaredNorm();
    }
    if (!(scale2 > 0.0)) continue;
    const double inv = 1.0 / std::sqrt(scale2 / valence);
    for (const int* w = adjacency.neighboursBegin(v); w != adjacency.neighboursEnd(v); ++w) {
      const Eigen::Vector3d x = (mesh.vertices[*w] - mesh.vertices[v]) * inv;
      const Eigen::Vector3d row(1.0, x.dot(f.b1), x.dot(f.b2));
      normal += row * row.transpose();
      rhs += row * (0.5 * (c.k1[*w] + c.k2[*w]));
    }
    Eigen::LDLT<Eigen::Matrix3d> ldlt(normal);
    const Eigen::Vector3d d = ldlt.vectorD();
    if (ldlt.info() != Eigen::Success || !(d.minCoeff() > 1e-9 * d.maxCoeff())) continue;
    const double predicted = ldlt.solve(rhs)[0];
    const double r = 0.5 * (c.k1[v] + c.k2[v]) - predicted;
    sum += r * r;
    ++counted;
  }
  return counted ? sum / static_cast<double>(counted) : 0.0;
}

}  // namespace

Status validateNeighbourhoodOptions(const NeighbourhoodOptions& o) {
  if (!std::isfinite(o.radius) || o.radius < 0.0)
    return Status::fail("radius must be a finite number >= 0 (got " + std::to_string(o.radius) + ")");
  if (o.radius == 0.0 && (o.rings < 1 || o.rings > 4))
    return Status::fail("rings must be 1, 2, 3 or 4 (got " + std::to_string(o.rings) + ")");
  if (o.minNeighbours < 3 || o.minNeighbours > 64)
    return Status::fail("minNeighbours must be in 3..64 (got " + std::to_string(o.minNeighbours) + ")");
  return Status::ok();
}

Result<PrincipalCurvatures> principalCurvatures(const TriangleMesh& mesh, const MeshAdjacency& adjacency,
                                                const CurvatureOptions& options, Progress progress) {
  if (Status s = validateNeighbourhoodOptions(options.neighbourhood); !s)
    return Result<PrincipalCurvatures>::failFrom(s);
  if (options.fitOrder < 2 || options.fitOrder > 4)
    return Result<PrincipalCurvatures>::fail("fitOrder must be 2, 3 or 4 (got " +
                                             std::to_string(options.fitOrder) + ")");
  if (options.fit != CurvatureFit::kInterpolate && options.fitOrder != 2)
    return Result<PrincipalCurvatures>::fail(
        "fitOrder must be 2 with the approximating or automatic fit (got " +
        std::to_string(options.fitOrder) + ")");
  if (options.fit == CurvatureFit::kAuto) {
    // Both candidates in full, the smoother H field kept (see the header).
    CurvatureOptions interpolate = options, approximate = options;
    interpolate.fit = CurvatureFit::kInterpolate;
    interpolate.fitOrder = 4;
    approximate.fit = CurvatureFit::kApproximate;
    auto rI = principalCurvatures(mesh, adjacency, interpolate, progress);
    if (!rI) return rI;
    auto rA = principalCurvatures(mesh, adjacency, approximate, progress);
    if (!rA) return rA;
    const double roughI = curvatureRoughness(mesh, *rI, adjacency), roughA = curvatureRoughness(mesh, *rA, adjacency);
    auto r = roughI < roughA ? std::move(rI) : std::move(rA);
    r->noiseSigma = autoNoiseSigma(mesh, adjacency, options, vertexNormals(mesh, options.normalWeighting));
    r->roughnessInterpolate = roughI;
    r->roughnessApproximate = roughA;
    return r;
  }
  const int nv = static_cast<int>(mesh.vertices.size());
  PrincipalCurvatures out;
  out.chosenFit = options.fit;
  out.k1.resize(nv);
  out.k2.resize(nv);
  out.direction1.resize(3 * static_cast<size_t>(nv));
  out.direction2.resize(3 * static_cast<size_t>(nv));
  out.normal.resize(3 * static_cast<size_t>(nv));
  out.neighbourCount.resize(nv);
  out.flags.resize(nv);

  const VertexNormals normals = vertexNormals(mesh, options.normalWeighting);
  const NeighbourhoodOptions& hood = options.neighbourhood;
  // One ring that is large enough is the adjacency list itself (the
  // collector would copy it in the same order): no copy, no visit stamps.
  const bool plainOneRing = !(hood.radius > 0.0) && hood.rings == 1;
  NeighbourhoodCollector collector(mesh, adjacency, hood);
  std::vector<int> collected;
  LocalPoints lp;
  const int reportEvery = std::max(1, nv / 20);
  for (int v = 0; v < nv; ++v) {
    if (v % reportEvery == 0) progress.report("principal curvatures", static_cast<double>(v) / nv);
    std::uint8_t flags = normals.fallback[v] ? kCurvatureNormalFallback : 0;
    const int* nb;
    size_t count;
    if (plainOneRing && adjacency.valence(v) >= hood.minNeighbours) {
      nb = adjacency.neighboursBegin(v);
      count = static_cast<size_t>(adjacency.valence(v));
    } else {
      if (collector.collect(v, collected) > 0) flags |= kCurvatureGrownNeighbourhood;
      nb = collected.data();
      count = collected.size();
    }
    const Eigen::Vector3d n0(normals.normals[3 * v], normals.normals[3 * v + 1], normals.normals[3 * v + 2]);
    Frame frame = frameFrom(n0);
    VertexCurvature c;
    bool fitted = false;
    if (options.fit == CurvatureFit::kApproximate && count >= 5) {
      // 6 unknowns and count + 1 points, in the plane fit's frame (see the
      // header); a failed fit (rank deficient, steeper than 45 degrees) falls
      // back to the interpolating one below, in the face-normal frame.
      const Frame plane = frameFrom(planeNormal(mesh, v, nb, count, n0));
      toFrame(mesh, v, nb, count, plane, lp);
      if (lp.scale > 0.0 &&
          fitHighOrder<2, true>(mesh, v, nb, count, plane, lp, options.normalRefinement, c)) {
        fitted = true;
        flags |= kCurvatureApproximated;
      }
    }
    if (!fitted) toFrame(mesh, v, nb, count, frame, lp);
    if (!fitted && lp.scale > 0.0 && options.fitOrder > 2) {
      const int order = count >= static_cast<size_t>(kMinNeighboursOrder4)   ? options.fitOrder
                        : count >= static_cast<size_t>(kMinNeighboursOrder3) ? 3
                                                                             : 2;
      int fittedOrder = 2;
      if (order == 4 && fitHighOrder<4>(mesh, v, nb, count, frame, lp, options.normalRefinement, c))
        fittedOrder = 4;
      if (fittedOrder == 2 && order >= 3) {
        if (order == 4) toFrame(mesh, v, nb, count, frame, lp);  // kRefit may have turned it
        if (fitHighOrder<3>(mesh, v, nb, count, frame, lp, options.normalRefinement, c)) fittedOrder = 3;
      }
      fitted = fittedOrder > 2;
      if (fittedOrder < options.fitOrder) flags |= kCurvatureLowerOrder;
      if (!fitted && order >= 3) toFrame(mesh, v, nb, count, frame, lp);
    }
    if (!fitted && lp.scale > 0.0) {
      NormalEquations eq = normalEquations(lp, count);
      if (options.normalRefinement != NormalRefinement::kNone && count >= 5) {
        double c5[5];
        bool deficient = false;
        solveRidge<5>(eq, 0, c5, deficient);
        if (!deficient && !(c5[0] * c5[0] + c5[1] * c5[1] < 1.0) && std::isfinite(c5[0]) &&
            std::isfinite(c5[1])) {
          // Steeper than 45 degrees (a cap triangle, as in fitHighOrder): once
          // more in the fitted graph's normal frame.
          frame = frameFrom((frame.n - c5[0] * frame.b1 - c5[1] * frame.b2).normalized());
          toFrame(mesh, v, nb, count, frame, lp);
          if (lp.scale > 0.0) {
            eq = normalEquations(lp, count);
            solveRidge<5>(eq, 0, c5, deficient);
          }
          if (!(lp.scale > 0.0) || deficient || !(c5[0] * c5[0] + c5[1] * c5[1] < 1.0)) {
            frame = frameFrom(n0);
            toFrame(mesh, v, nb, count, frame, lp);
            eq = normalEquations(lp, count);
            deficient = true;  // no graph fit here: the pure quadratic below
          }
        }
        // Still beyond 45 degrees: the face normal and the fit disagree so
        // much that the neighbourhood is not a graph over P: keep the face frame.
        if (!deficient && c5[0] * c5[0] + c5[1] * c5[1] < 1.0) {
          if (options.normalRefinement == NormalRefinement::kGraph) {
            c = fromGraph(c5, lp.invScale, frame);
            fitted = allFinite(c);
          } else {
            frame = frameFrom((frame.n - c5[0] * frame.b1 - c5[1] * frame.b2).normalized());
            toFrame(mesh, v, nb, count, frame, lp);
            if (lp.scale > 0.0) eq = normalEquations(lp, count);
          }
        }
      }
      if (!fitted && lp.scale > 0.0) {
        double c3[3];
        bool deficient = false;
        solveRidge<3>(eq, 2, c3, deficient);
        if (deficient) flags |= kCurvatureRankDeficient;
        c = fromQuadratic(c3, lp.invScale, frame);
        fitted = allFinite(c);
      }
    }
    if (!fitted) {
      flags |= kCurvatureNoFit;
      c = VertexCurvature();
      c.n = frame.n;
      c.d1 = frame.b1;
      c.d2 = frame.b2;
    }
    out.k1[v] = c.k1;
    out.k2[v] = c.k2;
    for (int k = 0; k < 3; ++k) {
      out.direction1[3 * v + k] = c.d1[k];
      out.direction2[3 * v + k] = c.d2[k];
      out.normal[3 * v + k] = c.n[k];
    }
    out.neighbourCount[v] = static_cast<int>(count);
    out.flags[v] = flags;
  }
  progress.report("principal curvatures", 1.0);
  return out;
}

}  // namespace bf
