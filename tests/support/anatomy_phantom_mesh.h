// The folded anatomy phantom's meshes: a geodesic icosphere (class I,
// frequency chosen for `targetEdge`) mapped through the profile, with the
// polar angle reparametrised so that meridian arc of the mid-surface
// (h = t / 2) is uniform; white and pial share the connectivity.  Triangles
// counter-clockwise seen from outside.
//
// Fused pial mesh: NOT the white's connectivity (pial vertex v is no longer
// white vertex v's column end, so vertexTheta does not describe it; use
// pialVertexTheta / pialVertexPhi).  Mapping white vertices to the trimmed
// profile would collapse the trimmed band onto the crease, and triangles of a
// geodesic sphere straddling the crease would cut its 92 deg corner by up to
// ~0.2 mm (a 0.65 mm chord across it sags 0.33 cos 46 deg); instead the pial
// is meshed in rings of latitude along its own arc, one ring exactly on the
// crease (fusedPialMesh): its vertices lie on the analytic profile, its edge
// midpoints and centroids within 0.021 mm of it (measured).  The white is
// the non-fused phantom's, vertex for vertex.
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <vector>

#include "anatomy_phantom_fused.h"
#include "anatomy_phantom_profile.h"
#include "core/result.h"
#include "surfaces/triangle_mesh.h"

namespace bf::test {

namespace phantom_detail {

// Class I geodesic sphere of frequency n: every icosahedron face split into
// n^2 triangles, points projected to the unit sphere (Kenner, Geodesic Math
// and How to Use It, 1976: method 1); vertices on shared
// edges are keyed by their barycentric weights so they are made once.
inline TriangleMesh geodesicSphere(int n) {
  const double p = (1 + std::sqrt(5.0)) / 2;
  const std::vector<Eigen::Vector3d> ico = {{-1, p, 0}, {1, p, 0}, {-1, -p, 0}, {1, -p, 0},
                                            {0, -1, p}, {0, 1, p}, {0, -1, -p}, {0, 1, -p},
                                            {p, 0, -1}, {p, 0, 1}, {-p, 0, -1}, {-p, 0, 1}};
  const int faces[20][3] = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                            {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                            {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                            {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  // A generic turn, so that no vertex lies on the phantom's fundus or crest
  // circles by the icosahedron's symmetry (their gyrus would be a tie).
  const Eigen::Matrix3d turn =
      Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  TriangleMesh m;
  std::map<std::array<int, 4>, int> shared;  // (u, wu, v, wv) with u < v, or (u, n, -1, 0) for a corner
  for (const auto& f : faces) {
    const int c[3] = {f[0], f[1], f[2]};
    std::vector<int> id((n + 1) * (n + 2) / 2);
    auto at = [&](int i, int j) -> int& { return id[j * (n + 1) - j * (j - 1) / 2 + i]; };
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i + j <= n; ++i) {
        const int w[3] = {n - i - j, i, j};
        std::vector<std::pair<int, int>> nz;
        for (int k = 0; k < 3; ++k)
          if (w[k]) nz.push_back({c[k], w[k]});
        std::sort(nz.begin(), nz.end());
        const int v = static_cast<int>(m.vertices.size());
        if (nz.size() < 3) {
          const std::array<int, 4> key =
              nz.size() == 1 ? std::array<int, 4>{nz[0].first, n, -1, 0}
                             : std::array<int, 4>{nz[0].first, nz[0].second, nz[1].first, nz[1].second};
          const auto [it, made] = shared.emplace(key, v);
          if (!made) {
            at(i, j) = it->second;
            continue;
          }
        }
        Eigen::Vector3d x = Eigen::Vector3d::Zero();
        for (int k = 0; k < 3; ++k) x += w[k] * ico[c[k]];
        m.vertices.push_back(turn * x.normalized());
        at(i, j) = v;
      }
    for (int j = 0; j < n; ++j)
      for (int i = 0; i + j < n; ++i) {
        m.triangles.push_back({at(i, j), at(i + 1, j), at(i, j + 1)});
        if (i + j + 1 < n) m.triangles.push_back({at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)});
      }
  }
  return m;
}

// The fused pial (anatomy_phantom_fused.h): a surface of revolution
// meshed in rings of latitude along its kept meridian profile, arc-uniform
// on each bank, one ring exactly on the crease so that no triangle cuts its
// corner; each ring has about 2 pi rho / targetEdge vertices (at least 6) at
// a generic phase, rings targetEdge sqrt(3) / 2 apart, consecutive rings
// zipped (the next triangle takes the ring whose next vertex comes first in
// azimuth), fans at the poles.  Counter-clockwise seen from outside: north
// ring a, south ring b: (a_i, b_k, a_i+1) and (a_i, b_k, b_k+1).
inline TriangleMesh fusedPialMesh(const AnatomyPhantom& ph, std::vector<double>& vertexTheta,
                                  std::vector<double>& vertexPhi) {
  const double tj = ph.fusedTheta(), tc = ph.fusedCreaseTheta, e = ph.options.targetEdge;
  const double spacing = e * std::sqrt(3.0) / 2;
  // Rings' white parameters: the upper bank theta in (0, theta_c], the lower [2 theta_j - theta_c, pi).
  std::vector<double> ringTheta;
  for (int bank = 0; bank < 2; ++bank) {
    const double a = bank == 0 ? 0 : 2 * tj - tc, b = bank == 0 ? tc : M_PI;
    const int M = 40000;
    std::vector<double> s(M + 1, 0.0);
    for (int i = 0; i < M; ++i)
      s[i + 1] =
          s[i] + (ph.thickOffset(a + (b - a) * (i + 1) / M) - ph.thickOffset(a + (b - a) * i / M)).norm();
    const int K = std::max(2, static_cast<int>(std::lround(s[M] / spacing)));
    for (int k = bank == 0 ? 1 : 0; k <= (bank == 0 ? K : K - 1); ++k) {
      if (bank == 1 && k == 0) continue;  // the crease ring is the upper bank's last
      const double target = s[M] * k / K;
      const int i = std::min<int>(M - 1, std::upper_bound(s.begin(), s.end(), target) - s.begin() - 1);
      const double f = s[i + 1] > s[i] ? (target - s[i]) / (s[i + 1] - s[i]) : 0;
      ringTheta.push_back(a + (b - a) * (i + f) / M);
    }
  }
  TriangleMesh m;
  auto add = [&](double th, double phi) {
    const Eigen::Vector2d q = ph.thickOffset(th);
    m.vertices.push_back(ph.options.centre +
                         Eigen::Vector3d(q.x() * std::cos(phi), q.x() * std::sin(phi), q.y()));
    return static_cast<int>(m.vertices.size()) - 1;
  };
  std::vector<double> thetas, phis;
  auto vertex = [&](double th, double phi) {
    thetas.push_back(th);
    phis.push_back(phi);
    return add(th, phi);
  };
  const int north = vertex(0, 0);
  std::vector<std::vector<int>> rings;
  std::vector<std::vector<double>> ringPhi;
  for (size_t k = 0; k < ringTheta.size(); ++k) {
    const double rho = ph.thickOffset(ringTheta[k]).x();
    const int n = std::max(6, static_cast<int>(std::lround(2 * M_PI * rho / e)));
    const double golden = 0.6180339887498949 * (k + 1);
    const double phase = 2 * M_PI / n * (golden - std::floor(golden)) + 0.1234567;
    rings.emplace_back();
    ringPhi.emplace_back();
    for (int i = 0; i < n; ++i) {
      const double phi = std::remainder(phase + 2 * M_PI * i / n, 2 * M_PI);
      rings.back().push_back(vertex(ringTheta[k], phi));
      ringPhi.back().push_back(phase + 2 * M_PI * i / n);  // unwrapped, increasing
    }
  }
  const int south = vertex(M_PI, 0);
  const std::vector<int>& first = rings.front();
  for (size_t i = 0; i < first.size(); ++i)
    m.triangles.push_back({north, first[i], first[(i + 1) % first.size()]});
  for (size_t k = 0; k + 1 < rings.size(); ++k) {
    const std::vector<int>&a = rings[k], &b = rings[k + 1];
    const std::vector<double>&pa = ringPhi[k], &pb = ringPhi[k + 1];
    const size_t na = a.size(), nb = b.size();
    size_t i = 0, j = 0;
    while (i < na || j < nb) {
      const double nextA = i < na ? (i + 1 < na ? pa[i + 1] : pa[0] + 2 * M_PI) : HUGE_VAL;
      const double nextB = j < nb ? (j + 1 < nb ? pb[j + 1] : pb[0] + 2 * M_PI) : HUGE_VAL;
      if (nextA <= nextB) {
        m.triangles.push_back({a[i % na], b[j % nb], a[(i + 1) % na]});
        ++i;
      } else {
        m.triangles.push_back({a[i % na], b[j % nb], b[(j + 1) % nb]});
        ++j;
      }
    }
  }
  const std::vector<int>& last = rings.back();
  for (size_t i = 0; i < last.size(); ++i)
    m.triangles.push_back({last[i], south, last[(i + 1) % last.size()]});
  vertexTheta = thetas;
  vertexPhi = phis;
  return m;
}

// Fills white, pial and the per-vertex parameters; fails when the fused pial
// mesh is invalid.
inline Status meshSurfaces(AnatomyPhantom& ph) {
  const PhantomOptions& options = ph.options;
  const double t = options.thickness;
  // Meshes: the mid-surface's meridian arc is spread uniformly over the
  // sphere's polar angle, which balances the white's stretch at the fundi
  // against the pial's at the crests.
  const double hMid = 0.5 * t, total = ph.arc(M_PI, hMid);
  const double rhoEff = std::sqrt(total / M_PI * options.radius);
  // (1.24: the measured mean edge of this map at frequency n is ~rhoEff / n / 1.24 at the defaults.)
  const int freq = std::max(2, static_cast<int>(std::lround(1.24 * rhoEff / options.targetEdge)));
  TriangleMesh sphere = phantom_detail::geodesicSphere(freq);
  ph.white.triangles = sphere.triangles;
  ph.pial.triangles = sphere.triangles;
  ph.white.vertices.resize(sphere.vertices.size());
  ph.pial.vertices.resize(sphere.vertices.size());
  for (size_t v = 0; v < sphere.vertices.size(); ++v) {
    const Eigen::Vector3d& u = sphere.vertices[v];
    const double th0 = std::atan2(std::hypot(u.x(), u.y()), u.z()), phi = std::atan2(u.y(), u.x());
    const double th = ph.thetaOfArc(th0 / M_PI * total, hMid);
    ph.vertexTheta.push_back(th);
    ph.vertexPhi.push_back(phi);
    ph.white.vertices[v] = ph.pointAt(th, phi, 0);
    ph.pial.vertices[v] = ph.pointAt(th, phi, t);
  }
  ph.pialVertexTheta = ph.vertexTheta;
  ph.pialVertexPhi = ph.vertexPhi;
  if (ph.fused()) {
    ph.pial = phantom_detail::fusedPialMesh(ph, ph.pialVertexTheta, ph.pialVertexPhi);
    if (Status s = validateTriangleMesh(ph.pial); !s)
      return Status::fail("phantom: fused pial mesh: " + s.message());
  }
  return Status::ok();
}

}  // namespace phantom_detail

}  // namespace bf::test
