// The heat method for geodesic distance (Crane, Weischedel & Wardetzky 2013);
// see heat_geodesics.h.  Notation of the paper: L the cotangent Laplacian
// (here positive semi-definite), A the lumped (barycentric) vertex areas.
#include "surfaces/heat_geodesics.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Geometry>
#include <Eigen/SparseCholesky>

namespace bf {

struct HeatGeodesics::Impl {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> triangles;  // non-degenerate ones only
  std::vector<double> area;                   // per vertex, lumped
  double h = 0;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> heat, poisson;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> monotoneHeat;  // when hasMonotone
  bool hasMonotone = false;
};

namespace {
// The cotangent heat solution is taken as it is where it exceeds this
// fraction of its peak (round-off is ~1e-16 of the peak, amplified by the
// mixed signs of the solve).
constexpr double kReliableHeat = 1e-9;
const double kCosAgree = std::cos(30 * 3.14159265358979323846 / 180);
}  // namespace

HeatGeodesics::HeatGeodesics() : impl_(std::make_unique<Impl>()) {}
HeatGeodesics::~HeatGeodesics() = default;
HeatGeodesics::HeatGeodesics(HeatGeodesics&&) noexcept = default;
HeatGeodesics& HeatGeodesics::operator=(HeatGeodesics&&) noexcept = default;
int HeatGeodesics::vertexCount() const { return static_cast<int>(impl_->vertices.size()); }
double HeatGeodesics::meanEdgeLength() const { return impl_->h; }

Result<HeatGeodesics> HeatGeodesics::build(const TriangleMesh& mesh, const HeatGeodesicsOptions& options) {
  if (Status s = validateTriangleMesh(mesh); !s) return Result<HeatGeodesics>::failFrom(s);
  const int n = static_cast<int>(mesh.vertices.size());
  if (n == 0 || mesh.triangles.empty()) return Result<HeatGeodesics>::fail("heat geodesics: empty mesh");
  HeatGeodesics g;
  Impl& m = *g.impl_;
  m.vertices = mesh.vertices;
  m.area.assign(n, 0.0);
  std::vector<Eigen::Triplet<double>> lt;
  lt.reserve(mesh.triangles.size() * 12);
  double edgeSum = 0;
  long edgeCount = 0;
  for (const auto& tri : mesh.triangles) {
    const Eigen::Vector3d& p0 = mesh.vertices[tri[0]];
    const Eigen::Vector3d& p1 = mesh.vertices[tri[1]];
    const Eigen::Vector3d& p2 = mesh.vertices[tri[2]];
    const double doubleArea = (p1 - p0).cross(p2 - p0).norm();
    edgeSum += (p1 - p0).norm() + (p2 - p1).norm() + (p0 - p2).norm();
    edgeCount += 3;
    // A sliver's cotangents are unbounded; skipping it leaves a tiny hole in
    // the operator instead of an ill-conditioned system.
    const double longest = std::max({(p1 - p0).squaredNorm(), (p2 - p1).squaredNorm(), (p0 - p2).squaredNorm()});
    if (!(doubleArea > 1e-12 * longest) || longest == 0) continue;
    m.triangles.push_back(tri);
    for (int k = 0; k < 3; ++k) {
      const int i = tri[k], j = tri[(k + 1) % 3], o = tri[(k + 2) % 3];
      const Eigen::Vector3d u = mesh.vertices[i] - mesh.vertices[o], v = mesh.vertices[j] - mesh.vertices[o];
      const double w = 0.5 * u.dot(v) / doubleArea;  // cot of the angle at o, halved
      lt.emplace_back(i, j, -w);
      lt.emplace_back(j, i, -w);
      lt.emplace_back(i, i, w);
      lt.emplace_back(j, j, w);
      m.area[tri[k]] += doubleArea / 6;
    }
  }
  m.h = edgeCount ? edgeSum / edgeCount : 0;
  if (m.triangles.empty() || !(m.h > 0)) return Result<HeatGeodesics>::fail("heat geodesics: every triangle is degenerate");
  double meanArea = 0;
  for (double& a : m.area) {
    meanArea += a;
  }
  meanArea /= n;
  std::vector<Eigen::Triplet<double>> mt;
  for (int i = 0; i < n; ++i) {
    // Vertices of skipped triangles only: give them a little mass so both
    // systems stay definite.
    if (m.area[i] <= 0) m.area[i] = 1e-6 * meanArea;
  }
  Eigen::SparseMatrix<double> L(n, n), A(n, n);
  L.setFromTriplets(lt.begin(), lt.end());
  for (int i = 0; i < n; ++i) mt.emplace_back(i, i, m.area[i]);
  A.setFromTriplets(mt.begin(), mt.end());
  const double t = options.timeFactor * m.h * m.h;
  // The heat step only has to give the direction of grad u, but it has to
  // give it where u is tiny: one backward Euler step decays like
  // exp(-d / sqrt(t)), 1e-20 of its peak 20 mm from the source at h = 0.44.
  // With the cotangent weights of obtuse angles (negative: 8 % of the edges
  // of Colin27's white surface) the system is no M-matrix, the solve mixes
  // signs, and beyond ~15 mm u is round-off whose gradient points anywhere
  // (100 mm from the source the distance came out 0.15 of the edge-path
  // length, or negative).  With those weights set to 0 the heat operator is
  // an M-matrix: u > 0 everywhere (discrete maximum principle), computed to
  // full relative precision down to the underflow at d ~ 700 sqrt(t).  That
  // operator is less accurate (it is not the cotangent Laplacian), so with
  // `monotoneHeat` both are factored and each triangle takes the cotangent
  // u's gradient where that u is well above round-off (kReliableHeat of its
  // peak at all three corners), the monotone one's beyond.  The Poisson step
  // keeps the cotangent Laplacian.
  bool anyNegative = false;
  std::vector<Eigen::Triplet<double>> clamped;
  std::vector<double> diagonal(n, 0.0);
  for (int k = 0; k < L.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(L, k); it; ++it) {
      if (it.row() == it.col()) continue;
      const double w = -it.value();
      if (w <= 0) {
        anyNegative |= w < 0;
        continue;
      }
      clamped.emplace_back(it.row(), it.col(), -w);
      diagonal[it.row()] += w;
    }
  for (int i = 0; i < n; ++i) clamped.emplace_back(i, i, diagonal[i]);
  m.heat.compute(A + t * L);
  if (m.heat.info() != Eigen::Success)
    return Result<HeatGeodesics>::fail("heat geodesics: heat system factorisation failed (" + std::to_string(n) +
                                       " vertices)");
  if (options.monotoneHeat && anyNegative) {
    Eigen::SparseMatrix<double> monotoneL(n, n);
    monotoneL.setFromTriplets(clamped.begin(), clamped.end());
    m.monotoneHeat.compute(A + t * monotoneL);
    if (m.monotoneHeat.info() != Eigen::Success)
      return Result<HeatGeodesics>::fail("heat geodesics: monotone heat system factorisation failed (" +
                                         std::to_string(n) + " vertices)");
    m.hasMonotone = true;
  }
  // L is singular (constants); a mass term far below the discretisation
  // error fixes the constant without changing the gradient.
  Eigen::SparseMatrix<double> poisson = L + (1e-9 / (m.h * m.h)) * A;
  m.poisson.compute(poisson);
  if (m.poisson.info() != Eigen::Success)
    return Result<HeatGeodesics>::fail("heat geodesics: Poisson system factorisation failed (" +
                                       std::to_string(n) + " vertices)");
  return g;
}

std::vector<double> HeatGeodesics::distance(const std::vector<int>& sources) const {
  const Impl& m = *impl_;
  const int n = static_cast<int>(m.vertices.size());
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n);
  for (int s : sources) rhs[s] = m.area[s];
  const Eigen::VectorXd u = m.heat.solve(rhs);
  Eigen::VectorXd far;
  double reliable = 0;
  if (m.hasMonotone) {
    far = m.monotoneHeat.solve(rhs);
    reliable = kReliableHeat * u.maxCoeff();
  }
  Eigen::VectorXd div = Eigen::VectorXd::Zero(n);
  for (const auto& tri : m.triangles) {
    const Eigen::Vector3d p[3] = {m.vertices[tri[0]], m.vertices[tri[1]], m.vertices[tri[2]]};
    const Eigen::Vector3d nrm = (p[1] - p[0]).cross(p[2] - p[0]);
    const double doubleArea = nrm.norm();
    const Eigen::Vector3d N = nrm / doubleArea;
    Eigen::Vector3d grad = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) grad += u[tri[k]] * N.cross(p[(k + 2) % 3] - p[(k + 1) % 3]);
    if (m.hasMonotone && !(u[tri[0]] > reliable && u[tri[1]] > reliable && u[tri[2]] > reliable)) {
      // Below the reliable level the cotangent gradient is kept where it
      // agrees with the monotone one (within 30 degrees: a well-shaped mesh,
      // where it stays the more accurate of the two), else replaced.
      Eigen::Vector3d monotoneGrad = Eigen::Vector3d::Zero();
      for (int k = 0; k < 3; ++k) monotoneGrad += far[tri[k]] * N.cross(p[(k + 2) % 3] - p[(k + 1) % 3]);
      const bool positive = u[tri[0]] > 0 && u[tri[1]] > 0 && u[tri[2]] > 0;
      if (!positive || !(grad.dot(monotoneGrad) > kCosAgree * grad.norm() * monotoneGrad.norm()))
        grad = monotoneGrad;
    }
    const double gn = grad.norm();
    if (!(gn > 0)) continue;
    const Eigen::Vector3d X = -grad / gn;
    for (int k = 0; k < 3; ++k) {
      const int i = k, j = (k + 1) % 3, o = (k + 2) % 3;
      // cot of the angle at o weighs the edge i-j in both directions.
      const Eigen::Vector3d a = p[i] - p[o], b = p[j] - p[o];
      const double cotO = a.dot(b) / doubleArea;
      const Eigen::Vector3d e = p[j] - p[i];
      div[tri[i]] += 0.5 * cotO * e.dot(X);
      div[tri[j]] -= 0.5 * cotO * e.dot(X);
    }
  }
  const Eigen::VectorXd phi = m.poisson.solve(-div);
  double shift = 0;
  for (int s : sources) shift += phi[s];
  shift /= std::max<size_t>(1, sources.size());
  std::vector<double> d(n);
  for (int i = 0; i < n; ++i) d[i] = phi[i] - shift;
  return d;
}

}  // namespace bf
