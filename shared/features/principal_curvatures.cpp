// Hamann's osculating-paraboloid curvature estimate with normal refinement
// (see principal_curvatures.h).  B. Hamann 1993, "Curvature approximation for
// triangulated surfaces"; thesis Chapter III-B, steps 1-8.
#include "features/principal_curvatures.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

namespace bf {
namespace {

struct Frame {
  Eigen::Vector3d n, b1, b2;
};

// Step 3: two unit vectors spanning the plane P with normal n.  b1 comes from
// the coordinate axis least aligned with n, so the cross product is never small.
Frame frameFrom(const Eigen::Vector3d& n) {
  const double ax = std::abs(n.x()), ay = std::abs(n.y()), az = std::abs(n.z());
  const Eigen::Vector3d axis = ax <= ay && ax <= az ? Eigen::Vector3d::UnitX()
                               : ay <= az           ? Eigen::Vector3d::UnitY()
                                                    : Eigen::Vector3d::UnitZ();
  Frame f;
  f.n = n;
  f.b1 = n.cross(axis).normalized();
  f.b2 = n.cross(f.b1);
  return f;
}

// Eigen-pairs of the symmetric [[p, q], [q, r]]: e1 >= e2, (c, s) the unit eigenvector of e1.
void symmetricEigen2(double p, double q, double r, double& e1, double& e2, double& c, double& s) {
  const double m = 0.5 * (p + r), h = std::hypot(0.5 * (p - r), q);
  e1 = m + h;
  e2 = m - h;
  const double theta = 0.5 * std::atan2(2.0 * q, p - r);
  c = std::cos(theta);
  s = std::sin(theta);
}

// Steps 4-6: neighbours in the frame, scaled by their RMS tangential distance
// so that the normal equations are well conditioned at any mesh size.
struct LocalPoints {
  std::vector<double> u, v, d;
  double scale = 0.0;
};

void toFrame(const TriangleMesh& mesh, int vertex, const std::vector<int>& nb, const Frame& f, LocalPoints& lp) {
  const size_t n = nb.size();
  lp.u.resize(n);
  lp.v.resize(n);
  lp.d.resize(n);
  const Eigen::Vector3d& p = mesh.vertices[vertex];
  double sum = 0.0;
  for (size_t j = 0; j < n; ++j) {
    const Eigen::Vector3d x = mesh.vertices[nb[j]] - p;
    lp.u[j] = x.dot(f.b1);
    lp.v[j] = x.dot(f.b2);
    lp.d[j] = x.dot(f.n);
    sum += lp.u[j] * lp.u[j] + lp.v[j] * lp.v[j];
  }
  lp.scale = n ? std::sqrt(sum / static_cast<double>(n)) : 0.0;
  if (!(lp.scale > 0.0) || !std::isfinite(lp.scale)) {
    lp.scale = 0.0;
    return;
  }
  const double inv = 1.0 / lp.scale;
  for (size_t j = 0; j < n; ++j) {
    lp.u[j] *= inv;
    lp.v[j] *= inv;
    lp.d[j] *= inv;
  }
}

// Step 7: least squares with a relative ridge of 1e-10 (invisible for a
// well-posed fit, decisive for a rank-deficient one).  `rankDeficient` is set
// when a pivot of the Cholesky factor is below 1e-8 of the diagonal.
template <int N>
Eigen::Matrix<double, N, 1> solveRidge(Eigen::Matrix<double, N, N>& m, const Eigen::Matrix<double, N, 1>& rhs,
                                       bool& rankDeficient) {
  const double trace = m.trace();
  const double ridge = 1e-10 * (trace > 0.0 ? trace / N : 1.0);
  const double maxDiag = m.diagonal().maxCoeff();
  m.diagonal().array() += ridge;
  Eigen::LLT<Eigen::Matrix<double, N, N>> llt(m);
  const auto& l = llt.matrixLLT();
  double minPivot = l(0, 0) * l(0, 0);
  for (int i = 1; i < N; ++i) minPivot = std::min(minPivot, l(i, i) * l(i, i));
  rankDeficient = llt.info() != Eigen::Success || minPivot < 1e-8 * maxDiag;
  if (llt.info() != Eigen::Success) return Eigen::Matrix<double, N, 1>::Zero();
  return llt.solve(rhs);
}

// d = 1/2 (c20 u^2 + 2 c11 uv + c02 v^2): returns (c20, c11, c02) in scaled units.
Eigen::Vector3d fitQuadratic(const LocalPoints& lp, bool& rankDeficient) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  for (size_t j = 0; j < lp.u.size(); ++j) {
    const Eigen::Vector3d row(0.5 * lp.u[j] * lp.u[j], lp.u[j] * lp.v[j], 0.5 * lp.v[j] * lp.v[j]);
    m.selfadjointView<Eigen::Lower>().rankUpdate(row);
    rhs += row * lp.d[j];
  }
  m = m.selfadjointView<Eigen::Lower>();
  return solveRidge<3>(m, rhs, rankDeficient);
}

// d = a u + b v + 1/2 (c20 u^2 + 2 c11 uv + c02 v^2): returns (a, b, c20, c11, c02), scaled units.
Eigen::Matrix<double, 5, 1> fitQuadraticWithSlope(const LocalPoints& lp, bool& rankDeficient) {
  using Vec5 = Eigen::Matrix<double, 5, 1>;
  Eigen::Matrix<double, 5, 5> m = Eigen::Matrix<double, 5, 5>::Zero();
  Vec5 rhs = Vec5::Zero();
  for (size_t j = 0; j < lp.u.size(); ++j) {
    Vec5 row;
    row << lp.u[j], lp.v[j], 0.5 * lp.u[j] * lp.u[j], lp.u[j] * lp.v[j], 0.5 * lp.v[j] * lp.v[j];
    m.selfadjointView<Eigen::Lower>().rankUpdate(row);
    rhs += row * lp.d[j];
  }
  m = m.selfadjointView<Eigen::Lower>();
  return solveRidge<5>(m, rhs, rankDeficient);
}

struct VertexCurvature {
  double k1 = 0.0, k2 = 0.0;
  Eigen::Vector3d d1, d2, n;
};

// Step 8 for the pure quadratic: k = eigenvalues of -C (outward normal, convex positive).
VertexCurvature fromQuadratic(const Eigen::Vector3d& c, double scale, const Frame& f) {
  VertexCurvature out;
  double cs, sn;
  symmetricEigen2(-c[0] / scale, -c[1] / scale, -c[2] / scale, out.k1, out.k2, cs, sn);
  out.d1 = cs * f.b1 + sn * f.b2;
  out.n = f.n;
  out.d2 = f.n.cross(out.d1);
  return out;
}

// Curvatures of the graph d = f(u, v) at the origin with slope (a, b): shape
// operator in an orthonormal basis (e1, e2) of the graph's tangent plane.
VertexCurvature fromGraph(const Eigen::Matrix<double, 5, 1>& c, double scale, const Frame& f) {
  const double a = c[0], b = c[1];
  const double w = std::sqrt(1.0 + a * a + b * b);
  const Eigen::Vector3d t1 = f.b1 + a * f.n, t2 = f.b2 + b * f.n;
  const double l11 = t1.norm();
  const Eigen::Vector3d e1 = t1 / l11;
  const double l12 = t2.dot(e1);
  const Eigen::Vector3d t2o = t2 - l12 * e1;
  const double l22 = t2o.norm();
  const Eigen::Vector3d e2 = t2o / l22;
  // Parameter-space second fundamental form against the graph normal, then
  // II_e = P^-T II_w P^-1 with P = [[l11, l12], [0, l22]] (t = E P).
  Eigen::Matrix2d iiW;
  iiW << c[2], c[3], c[3], c[4];
  iiW /= (w * scale);
  Eigen::Matrix2d pInv;
  pInv << 1.0 / l11, -l12 / (l11 * l22), 0.0, 1.0 / l22;
  const Eigen::Matrix2d iiE = pInv.transpose() * iiW * pInv;
  VertexCurvature out;
  double cs, sn;
  symmetricEigen2(-iiE(0, 0), -0.5 * (iiE(0, 1) + iiE(1, 0)), -iiE(1, 1), out.k1, out.k2, cs, sn);
  out.n = (f.n - a * f.b1 - b * f.b2) / w;
  out.d1 = cs * e1 + sn * e2;
  out.d2 = out.n.cross(out.d1);
  return out;
}

bool allFinite(const VertexCurvature& c) {
  return std::isfinite(c.k1) && std::isfinite(c.k2) && c.d1.allFinite() && c.d2.allFinite() && c.n.allFinite();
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
  const int nv = static_cast<int>(mesh.vertices.size());
  PrincipalCurvatures out;
  out.k1.assign(nv, 0.0);
  out.k2.assign(nv, 0.0);
  out.direction1.assign(3 * static_cast<size_t>(nv), 0.0);
  out.direction2.assign(3 * static_cast<size_t>(nv), 0.0);
  out.normal.assign(3 * static_cast<size_t>(nv), 0.0);
  out.neighbourCount.assign(nv, 0);
  out.flags.assign(nv, 0);

  const VertexNormals normals = vertexNormals(mesh, options.normalWeighting);
  NeighbourhoodCollector collector(mesh, adjacency, options.neighbourhood);
  std::vector<int> nb;
  LocalPoints lp;
  const int reportEvery = std::max(1, nv / 20);
  for (int v = 0; v < nv; ++v) {
    if (v % reportEvery == 0) progress.report("principal curvatures", static_cast<double>(v) / nv);
    std::uint8_t flags = normals.fallback[v] ? kCurvatureNormalFallback : 0;
    if (collector.collect(v, nb) > 0) flags |= kCurvatureGrownNeighbourhood;
    const Eigen::Vector3d n0(normals.normals[3 * v], normals.normals[3 * v + 1], normals.normals[3 * v + 2]);
    Frame frame = frameFrom(n0);
    VertexCurvature c;
    c.n = frame.n;
    c.d1 = frame.b1;
    c.d2 = frame.b2;
    toFrame(mesh, v, nb, frame, lp);
    bool fitted = false;
    if (lp.scale > 0.0) {
      bool deficient = false;
      if (options.normalRefinement != NormalRefinement::kNone && nb.size() >= 5) {
        const auto c5 = fitQuadraticWithSlope(lp, deficient);
        // A slope beyond 45 degrees means the face normal and the fit disagree
        // so much that the neighbourhood is not a graph over P: keep the face frame.
        if (!deficient && c5[0] * c5[0] + c5[1] * c5[1] < 1.0) {
          if (options.normalRefinement == NormalRefinement::kGraph) {
            c = fromGraph(c5, lp.scale, frame);
            fitted = allFinite(c);
          } else {
            frame = frameFrom((frame.n - c5[0] * frame.b1 - c5[1] * frame.b2).normalized());
            toFrame(mesh, v, nb, frame, lp);
          }
        }
      }
      if (!fitted && lp.scale > 0.0) {
        deficient = false;
        const Eigen::Vector3d c3 = fitQuadratic(lp, deficient);
        if (deficient) flags |= kCurvatureRankDeficient;
        c = fromQuadratic(c3, lp.scale, frame);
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
    out.neighbourCount[v] = static_cast<int>(nb.size());
    out.flags[v] = flags;
  }
  progress.report("principal curvatures", 1.0);
  return out;
}

}  // namespace bf
