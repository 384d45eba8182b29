// corticalColumns and checkColumns (anatomy/cortical_columns.h): Laplace
// streamlines between the white and pial surfaces after Jones, Buchbinder and
// Aharon 2000.
//
// Rasterization: each surface's inside by scan-line parity along x, the
// crossings of a line with a triangle decided in the (y, z) projection by
// edge functions evaluated in a canonical vertex order with a symbolic
// perturbation of the line for exact zeros (Edelsbrunner and Muecke 1990's
// simulation of simplicity, first order), so a line through an edge or a
// vertex crosses a closed mesh an even number of times.  Solve: conjugate
// gradients on the 7-point Laplacian of the shell voxels.  Trace: RK2
// (midpoint) on the unit vector of the central-difference gradient,
// interpolated trilinearly (continuous, so streamlines do not merge); crossings
// are tested on path chords, only where a surface's triangles are near.
#include "anatomy/cortical_columns.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include <Eigen/Geometry>

#include "core/parallel.h"
#include "surfaces/mesh_adjacency.h"
#include "surfaces/triangle_bvh.h"

namespace bf {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

struct Grid {
  Eigen::Vector3d origin;  // centre of voxel (0, 0, 0)
  double h = 1;
  int nx = 0, ny = 0, nz = 0;
  long size() const { return static_cast<long>(nx) * ny * nz; }
  long index(int i, int j, int k) const { return i + static_cast<long>(nx) * (j + static_cast<long>(ny) * k); }
};

// Sign of the edge function of directed edge a -> b at q in the (y, z) plane, the line through q perturbed by
// (eps, eps^2) when q lies on the edge's line; 0 only for an edge that projects to a point.
int edgeSign(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& q, double& value) {
  value = (b[0] - a[0]) * (q[1] - a[1]) - (b[1] - a[1]) * (q[0] - a[0]);
  if (value > 0) return 1;
  if (value < 0) return -1;
  const double dy = -(b[1] - a[1]);
  if (dy != 0) return dy > 0 ? 1 : -1;
  const double dz = b[0] - a[0];
  return dz > 0 ? 1 : dz < 0 ? -1 : 0;
}

// 1 for voxels inside the closed mesh: a voxel centre is inside when an odd number of the mesh's crossings with
// its x-line lie before it.
std::vector<std::uint8_t> rasterizeInside(const TriangleMesh& mesh, const Grid& g) {
  struct Crossing {
    long line;
    double x;
    bool operator<(const Crossing& o) const { return line != o.line ? line < o.line : x < o.x; }
  };
  std::vector<Crossing> crossings;
  crossings.reserve(mesh.triangles.size() * 2);
  for (const auto& t : mesh.triangles) {
    Eigen::Vector2d p[3];
    double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
    for (int c = 0; c < 3; ++c) {
      const Eigen::Vector3d& v = mesh.vertices[t[c]];
      p[c] = {v.y(), v.z()};
      for (int a = 0; a < 2; ++a) lo[a] = std::min(lo[a], p[c][a]), hi[a] = std::max(hi[a], p[c][a]);
    }
    const int j0 = std::max(0, static_cast<int>(std::ceil((lo[0] - g.origin.y()) / g.h)));
    const int j1 = std::min(g.ny - 1, static_cast<int>(std::floor((hi[0] - g.origin.y()) / g.h)));
    const int k0 = std::max(0, static_cast<int>(std::ceil((lo[1] - g.origin.z()) / g.h)));
    const int k1 = std::min(g.nz - 1, static_cast<int>(std::floor((hi[1] - g.origin.z()) / g.h)));
    for (int k = k0; k <= k1; ++k)
      for (int j = j0; j <= j1; ++j) {
        const Eigen::Vector2d q(g.origin.y() + j * g.h, g.origin.z() + k * g.h);
        // Edge opposite corner c runs from corner c+1 to c+2; evaluated from the lower vertex id so that the
        // triangle on the edge's other side computes the same number with the opposite sign.
        int sign[3];
        double w[3];
        for (int c = 0; c < 3; ++c) {
          const int u = (c + 1) % 3, v = (c + 2) % 3;
          if (t[u] < t[v]) {
            sign[c] = edgeSign(p[u], p[v], q, w[c]);
          } else {
            sign[c] = -edgeSign(p[v], p[u], q, w[c]);
            w[c] = -w[c];
          }
        }
        if (sign[0] == 0 || sign[0] != sign[1] || sign[0] != sign[2]) continue;
        const double sum = w[0] + w[1] + w[2];
        double x;
        if (sum != 0) {
          x = (w[0] * mesh.vertices[t[0]].x() + w[1] * mesh.vertices[t[1]].x() + w[2] * mesh.vertices[t[2]].x()) /
              sum;
        } else {
          x = (mesh.vertices[t[0]].x() + mesh.vertices[t[1]].x() + mesh.vertices[t[2]].x()) / 3;
        }
        crossings.push_back({j + static_cast<long>(g.ny) * k, x});
      }
  }
  std::sort(crossings.begin(), crossings.end());
  std::vector<std::uint8_t> inside(g.size(), 0);
  for (size_t s = 0; s + 1 < crossings.size();) {
    size_t e = s;
    while (e < crossings.size() && crossings[e].line == crossings[s].line) ++e;
    // Pairs (x_2m, x_2m+1): voxels with x_2m < x_i <= x_2m+1 have an odd count before them.
    for (size_t c = s; c + 1 < e; c += 2) {
      const double xa = crossings[c].x, xb = crossings[c + 1].x;
      int i0 = std::max(0, static_cast<int>(std::floor((xa - g.origin.x()) / g.h)));
      while (i0 < g.nx && g.origin.x() + i0 * g.h <= xa) ++i0;
      int i1 = std::min(g.nx - 1, static_cast<int>(std::floor((xb - g.origin.x()) / g.h)) + 1);
      while (i1 >= 0 && g.origin.x() + i1 * g.h > xb) --i1;
      const long base = crossings[s].line * g.nx;
      for (int i = i0; i <= i1; ++i) inside[base + i] = 1;
    }
    s = e;
  }
  return inside;
}

// Conjugate gradients on the shell: A = 6 I - (adjacency among unknowns), b = the number of neighbours at u = 1.
// Neighbour codes: >= 0 an unknown, kZero / kOne a Dirichlet voxel.
constexpr int kZero = -1, kOne = -2;

struct Solve {
  std::vector<double> u;
  int iterations = 0;
  double relativeResidual = 0;
};

Solve conjugateGradients(const std::vector<int>& neighbours, const ColumnOptions& options, const Progress& progress) {
  const long n = static_cast<long>(neighbours.size() / 6);
  Solve s;
  s.u.assign(n, 0.5);
  std::vector<double> b(n, 0), r(n), p(n), ap(n);
  for (long i = 0; i < n; ++i)
    for (int d = 0; d < 6; ++d) b[i] += neighbours[6 * i + d] == kOne;
  const int pieces = std::max(1, options.threads);
  // Runs f(begin, end, piece) on `pieces` ranges at once; partial sums per piece.
  auto forRanges = [&](const std::function<void(long, long, int)>& f) {
    std::vector<std::function<void()>> tasks;
    for (int t = 0; t < pieces; ++t) tasks.push_back([&, t] { f(n * t / pieces, n * (t + 1) / pieces, t); });
    parallelInvoke(tasks);
  };
  auto apply = [&](const std::vector<double>& x, std::vector<double>& y, long i0, long i1) {
    for (long i = i0; i < i1; ++i) {
      double sum = 6 * x[i];
      const int* nb = &neighbours[6 * i];
      for (int d = 0; d < 6; ++d)
        if (nb[d] >= 0) sum -= x[nb[d]];
      y[i] = sum;
    }
  };
  std::vector<double> part(pieces);
  auto total = [&] {
    double t = 0;
    for (double v : part) t += v;
    return t;
  };
  forRanges([&](long i0, long i1, int t) {
    apply(s.u, r, i0, i1);
    double rr = 0;
    for (long i = i0; i < i1; ++i) {
      r[i] = b[i] - r[i];
      p[i] = r[i];
      rr += r[i] * r[i];
    }
    part[t] = rr;
  });
  double rr = total();
  double bb = 0;
  for (double v : b) bb += v * v;
  const double stop = options.tolerance * options.tolerance * std::max(bb, 1e-300);
  int it = 0;
  while (it < options.maxIterations && rr > stop) {
    forRanges([&](long i0, long i1, int t) {
      apply(p, ap, i0, i1);
      double pap = 0;
      for (long i = i0; i < i1; ++i) pap += p[i] * ap[i];
      part[t] = pap;
    });
    const double alpha = rr / total();
    forRanges([&](long i0, long i1, int t) {
      double sum = 0;
      for (long i = i0; i < i1; ++i) {
        s.u[i] += alpha * p[i];
        r[i] -= alpha * ap[i];
        sum += r[i] * r[i];
      }
      part[t] = sum;
    });
    const double rrNew = total();
    const double beta = rrNew / rr;
    rr = rrNew;
    forRanges([&](long i0, long i1, int) {
      for (long i = i0; i < i1; ++i) p[i] = r[i] + beta * p[i];
    });
    ++it;
    if (it % 20 == 0) progress.report("columns: Laplace", std::min(1.0, it / 200.0));
  }
  s.iterations = it;
  s.relativeResidual = std::sqrt(rr / std::max(bb, 1e-300));
  return s;
}

// Area-weighted vertex normals (unnormalized directions suffice for a first step).
std::vector<Eigen::Vector3d> vertexNormals(const TriangleMesh& m) {
  std::vector<Eigen::Vector3d> n(m.vertices.size(), Eigen::Vector3d::Zero());
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d a = (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]);
    for (int c = 0; c < 3; ++c) n[t[c]] += a;
  }
  for (auto& v : n) v.normalize();
  return n;
}

// The field and the per-cell masks the tracer reads.
struct Field {
  Grid g;
  std::vector<float> grad3;  // per voxel: central-difference gradient of u, x y z interleaved, per voxel spacing
  std::vector<std::uint8_t> near;  // per cell (lower corner voxel): bit 1 within a step of a white triangle, 2 pial

  // Cell of p, or -1 outside the grid's interior.
  long cell(const Eigen::Vector3d& p, Eigen::Vector3d& frac) const {
    const Eigen::Vector3d s = (p - g.origin) / g.h;
    const int i = static_cast<int>(std::floor(s.x())), j = static_cast<int>(std::floor(s.y())),
              k = static_cast<int>(std::floor(s.z()));
    if (i < 0 || j < 0 || k < 0 || i >= g.nx - 1 || j >= g.ny - 1 || k >= g.nz - 1) return -1;
    frac = s - Eigen::Vector3d(i, j, k);
    return g.index(i, j, k);
  }
  // The gradient (per mm) interpolated trilinearly from central differences at the voxels: a continuous field,
  // whose streamlines neither merge nor cross, unlike those of the trilinear interpolant's own gradient, which
  // jumps across cell faces.  False outside the grid.
  bool gradient(const Eigen::Vector3d& p, Eigen::Vector3d& grad) const {
    Eigen::Vector3d f;
    const long c = cell(p, f);
    if (c < 0) return false;
    const long sy = g.nx, sz = static_cast<long>(g.nx) * g.ny;
    const double x = f.x(), y = f.y(), z = f.z();
    const long corner[8] = {c, c + 1, c + sy, c + 1 + sy, c + sz, c + 1 + sz, c + sy + sz, c + 1 + sy + sz};
    const double w[8] = {(1 - x) * (1 - y) * (1 - z), x * (1 - y) * (1 - z), (1 - x) * y * (1 - z), x * y * (1 - z),
                         (1 - x) * (1 - y) * z,       x * (1 - y) * z,       (1 - x) * y * z,       x * y * z};
    double gx = 0, gy = 0, gz = 0;
    for (int i = 0; i < 8; ++i) {
      const float* v = &grad3[3 * corner[i]];
      gx += w[i] * v[0];
      gy += w[i] * v[1];
      gz += w[i] * v[2];
    }
    grad = {gx, gy, gz};
    return true;
  }
  std::uint8_t nearMask(const Eigen::Vector3d& p) const {
    Eigen::Vector3d f;
    const long c = cell(p, f);
    return c < 0 ? 3 : near[c];
  }
};

void markNear(const TriangleMesh& m, Field& field, double pad, std::uint8_t bit) {
  const Grid& g = field.g;
  for (const auto& t : m.triangles) {
    Eigen::Vector3d lo = m.vertices[t[0]], hi = lo;
    for (int c = 1; c < 3; ++c) lo = lo.cwiseMin(m.vertices[t[c]]), hi = hi.cwiseMax(m.vertices[t[c]]);
    const Eigen::Vector3d a = (lo.array() - pad - g.origin.array()) / g.h;
    const Eigen::Vector3d b = (hi.array() + pad - g.origin.array()) / g.h;
    const int i0 = std::max(0, static_cast<int>(std::floor(a.x()))), i1 = std::min(g.nx - 1, static_cast<int>(b.x()));
    const int j0 = std::max(0, static_cast<int>(std::floor(a.y()))), j1 = std::min(g.ny - 1, static_cast<int>(b.y()));
    const int k0 = std::max(0, static_cast<int>(std::floor(a.z()))), k1 = std::min(g.nz - 1, static_cast<int>(b.z()));
    for (int k = k0; k <= k1; ++k)
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) field.near[g.index(i, j, k)] |= bit;
  }
}

// A traced end farther than this from the surface it hit is a failed trace (mm; hits are within ~1e-12).
constexpr double kEndOnSurfaceMm = 1e-6;

enum Why { kTraced = 0, kCrossedStart, kTooLong, kLeftGrid, kNoGradient, kEndOffSurface };

struct Trace {
  bool ok = false;
  Why why = kTooLong;
  Eigen::Vector3d end;
  int triangle = -1;
  double length = 0;
};

// A streamline of sign * grad u from vertex v of `from` until it crosses `to`.  Fails when it crosses `from`
// first, leaves the grid, loses the gradient, or runs longer than maxLengthMm.  Crossings are tested on the
// chord of every checkEveryMm of path (the path bends little over it, and one test per chord instead of per step
// is most of the speed); a chord is tested against a surface only when a cell within a chord of that surface's
// triangles holds its start.
Trace trace(const Field& field, int v, const TriangleMesh& from, const TriangleBvh& fromBvh,
            const MeshAdjacency& fromAdj, const Eigen::Vector3d& normal, const TriangleBvh& toBvh, double sign,
            std::uint8_t fromBit, std::uint8_t toBit, const ColumnOptions& o) {
  Trace out;
  const double h = o.stepMm;
  const int chunk = std::max(1, static_cast<int>(std::ceil(o.checkEveryMm / h)));
  const std::vector<int> skip(fromAdj.vertexTriangles.begin() + fromAdj.triangleOffsets[v],
                              fromAdj.vertexTriangles.begin() + fromAdj.triangleOffsets[v + 1]);
  static const std::vector<int> none;
  Eigen::Vector3d p = from.vertices[v];
  Eigen::Vector3d chordStart = p;
  double lengthAtChord = 0, chordPath = 0;
  bool firstChord = true;
  std::vector<Eigen::Vector3d> points = {p};  // the path since chordStart
  points.reserve(chunk + 1);
  // Tests the chord chordStart -> q: 1 when it reaches `to` (out filled), -1 when it crosses `from` first.
  auto testChord = [&](const Eigen::Vector3d& q) {
    const std::uint8_t mask = field.nearMask(chordStart);
    SegmentHit toHit, fromHit;
    if (mask & toBit) toHit = toBvh.firstHit(chordStart, q);
    if (mask & fromBit) fromHit = fromBvh.firstHit(chordStart, q, firstChord ? skip : none);
    if (fromHit.triangle >= 0 && (toHit.triangle < 0 || fromHit.t < toHit.t)) return -1;
    if (toHit.triangle >= 0) {
      out.ok = true;
      out.why = kTraced;
      out.end = chordStart + toHit.t * (q - chordStart);
      out.triangle = toHit.triangle;
      out.length = lengthAtChord + toHit.t * chordPath;
      // The end and length of the path itself: its first step that crosses `to` (the chord's hit when, bent,
      // none does).
      double along = lengthAtChord;
      for (size_t i = 0; i + 1 < points.size(); ++i) {
        const SegmentHit s = toBvh.firstHit(points[i], points[i + 1]);
        const double len = (points[i + 1] - points[i]).norm();
        if (s.triangle >= 0) {
          out.end = points[i] + s.t * (points[i + 1] - points[i]);
          out.triangle = s.triangle;
          out.length = along + s.t * len;
          break;
        }
        along += len;
      }
      return 1;
    }
    firstChord = false;
    chordStart = q;
    points.assign(1, q);
    lengthAtChord += chordPath;
    chordPath = 0;
    return 0;
  };
  // On giving up, the path since the last chord may still have crossed `to` (the gradient vanishes beyond it).
  auto giveUp = [&](Why why) {
    if (chordPath > 0) {
      const int r = testChord(p);
      if (r == 1) return;
      if (r == -1) why = kCrossedStart;
    }
    out.why = why;
  };
  const int maxSteps = static_cast<int>(std::ceil(o.maxLengthMm / h));
  for (int step = 0; step < maxSteps && lengthAtChord + chordPath < o.maxLengthMm; ++step) {
    Eigen::Vector3d g1, g2;
    if (!field.gradient(p, g1)) {
      giveUp(kLeftGrid);
      return out;
    }
    double n1 = g1.norm();
    if (!(n1 > 1e-9)) {
      // At the start a cell wholly on one side of the surface has no gradient; the surface normal leads out.
      if (step > 0) {
        giveUp(kNoGradient);
        return out;
      }
      g1 = normal;  // both surfaces face the rising u
      n1 = 1;
    }
    // Away from both surfaces (no triangle within a chord) the field is smooth and nothing can be crossed:
    // longer steps there.
    const double hs = field.nearMask(p) == 0 ? std::max(h, o.farStepMm) : h;
    const Eigen::Vector3d d1 = sign * g1 / n1;
    const Eigen::Vector3d mid = p + 0.5 * hs * d1;
    Eigen::Vector3d d2 = d1;
    if (field.gradient(mid, g2) && g2.norm() > 1e-9) d2 = sign * g2.normalized();
    p += hs * d2;
    chordPath += hs;
    points.push_back(p);
    if (chordPath >= o.checkEveryMm - 1e-9) {
      const int r = testChord(p);
      if (r == 1) return out;
      if (r == -1) {
        out.why = kCrossedStart;
        return out;
      }
    }
  }
  giveUp(kTooLong);
  return out;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

}  // namespace

Result<CorticalColumns> corticalColumns(const TriangleMesh& white, const TriangleMesh& pial,
                                        const ColumnOptions& options, const Progress& progress, SurfaceTrees trees) {
  if (Status s = validateTriangleMesh(white); !s) return Result<CorticalColumns>::fail("white surface: " + s.message());
  if (Status s = validateTriangleMesh(pial); !s) return Result<CorticalColumns>::fail("pial surface: " + s.message());
  if (white.triangles.empty() || pial.triangles.empty())
    return Result<CorticalColumns>::fail(std::string(white.triangles.empty() ? "white" : "pial") +
                                         " surface: no triangles");
  if (!(options.voxelMm > 0) || !(options.stepMm > 0) || !(options.maxLengthMm > 0))
    return Result<CorticalColumns>::fail("column options: voxelMm, stepMm and maxLengthMm must be positive");

  CorticalColumns out;
  Field field;
  Grid& g = field.g;
  {
    Eigen::Vector3d lo = pial.vertices[0], hi = lo;
    for (const TriangleMesh* m : {&white, &pial})
      for (const auto& v : m->vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
    g.h = options.voxelMm;
    g.origin = lo - Eigen::Vector3d::Constant(2 * g.h);  // two voxels of outside around everything
    const Eigen::Vector3d n = ((hi - g.origin) / g.h).array().ceil() + 3;
    if (n.prod() > 2147483647.0)
      return Result<CorticalColumns>::fail("column options: a " + std::to_string(options.voxelMm) +
                                           " mm grid over the surfaces exceeds 2^31 voxels");
    g.nx = static_cast<int>(n.x());
    g.ny = static_cast<int>(n.y());
    g.nz = static_cast<int>(n.z());
  }
  out.gridDims = {g.nx, g.ny, g.nz};
  out.gridOrigin = g.origin;

  auto t0 = Clock::now();
  progress.report("columns: rasterize", 0);
  std::vector<std::uint8_t> inWhite, inPial;
  parallelInvoke({[&] { inWhite = rasterizeInside(white, g); }, [&] { inPial = rasterizeInside(pial, g); }});
  // The pial sheet itself made u = 1: where the two banks of a sulcus touch, no voxel centre lies between their
  // pial surfaces, and without it the field would join the banks into one slab and lead columns along the sulcus.
  std::unique_ptr<TriangleBvh> whiteTree, pialTree;
  parallelInvoke({[&] { if (!trees.white) whiteTree = std::make_unique<TriangleBvh>(white); },
                  [&] { if (!trees.pial) pialTree = std::make_unique<TriangleBvh>(pial); }});
  const TriangleBvh &whiteBvh = trees.white ? *trees.white : *whiteTree,
                    &pialBvh = trees.pial ? *trees.pial : *pialTree;
  if (options.pialSheetVoxels > 0) {
    const double radius = options.pialSheetVoxels * g.h;
    const long size = g.size();
    const int pieces = std::max(1, options.threads);
    std::vector<std::function<void()>> tasks;
    for (int t = 0; t < pieces; ++t)
      tasks.push_back([&, t] {
        for (long i = size * t / pieces; i < size * (t + 1) / pieces; ++i) {
          if (!inPial[i] || inWhite[i]) continue;
          const long k = i / (static_cast<long>(g.nx) * g.ny), j = (i / g.nx) % g.ny, x = i % g.nx;
          const Eigen::Vector3d c = g.origin + g.h * Eigen::Vector3d(x, j, k);
          if (pialBvh.closestPoint(c, radius).triangle >= 0) inPial[i] = 0;
        }
      });
    parallelInvoke(tasks);
  }
  out.rasterizeSeconds = since(t0);

  // Unknowns: inside the pial, outside the white.  A white voxel outside the pial (the surfaces not nested)
  // stays u = 0, so the field still points from the white to the pial there.
  t0 = Clock::now();
  const long size = g.size();
  std::vector<int> unknownOf(size, -1);
  long n = 0;
  for (long i = 0; i < size; ++i)
    if (inPial[i] && !inWhite[i]) unknownOf[i] = static_cast<int>(n++);
  out.shellVoxels = n;
  std::vector<int> neighbours(6 * n);
  {
    const long stride[3] = {1, g.nx, static_cast<long>(g.nx) * g.ny};
    for (long i = 0; i < size; ++i) {
      const int id = unknownOf[i];
      if (id < 0) continue;
      // Shell voxels are inside the pial, so never on the grid's outer layer: every neighbour exists.
      for (int a = 0; a < 3; ++a)
        for (int s = 0; s < 2; ++s) {
          const long j = s ? i + stride[a] : i - stride[a];
          neighbours[6L * id + 2 * a + s] = unknownOf[j] >= 0 ? unknownOf[j] : inWhite[j] ? kZero : kOne;
        }
    }
  }
  Solve solve = conjugateGradients(neighbours, options, progress);
  neighbours = {};
  out.iterations = solve.iterations;
  out.relativeResidual = solve.relativeResidual;
  {
    std::vector<float> u(size, 1.0f);
    for (long i = 0; i < size; ++i) {
      if (unknownOf[i] >= 0) u[i] = static_cast<float>(solve.u[unknownOf[i]]);
      else if (inWhite[i]) u[i] = 0;
    }
    // Central differences; the grid's outer layer (all outside, u = 1) keeps a zero gradient.
    field.grad3.assign(3 * size, 0.0f);
    const long stride[3] = {1, g.nx, static_cast<long>(g.nx) * g.ny};
    const float scale = static_cast<float>(0.5 / g.h);
    for (int k = 1; k < g.nz - 1; ++k)
      for (int j = 1; j < g.ny - 1; ++j)
        for (int i = 1; i < g.nx - 1; ++i) {
          const long v = g.index(i, j, k);
          for (int a = 0; a < 3; ++a) field.grad3[3 * v + a] = scale * (u[v + stride[a]] - u[v - stride[a]]);
        }
  }
  unknownOf = {};
  inWhite = {};
  inPial = {};
  solve.u = {};
  out.solveSeconds = since(t0);

  t0 = Clock::now();
  progress.report("columns: trace", 0);
  field.near.assign(size, 0);
  // A chord is shorter than checkEveryMm plus one step.
  const double pad = options.checkEveryMm + std::max(options.stepMm, options.farStepMm) + 1e-6;
  markNear(white, field, pad, 1);
  markNear(pial, field, pad, 2);
  const MeshAdjacency whiteAdj = buildMeshAdjacency(white), pialAdj = buildMeshAdjacency(pial);
  const std::vector<Eigen::Vector3d> whiteNormals = vertexNormals(white), pialNormals = vertexNormals(pial);

  auto traceAll = [&](const TriangleMesh& from, const TriangleBvh& fromBvh, const MeshAdjacency& fromAdj,
                      const std::vector<Eigen::Vector3d>& normals, const TriangleBvh& toBvh, double sign,
                      std::uint8_t fromBit, std::uint8_t toBit, std::vector<Eigen::Vector3d>& ends,
                      std::vector<int>& triangles, std::vector<double>& lengths, std::vector<unsigned char>& fell) {
    const int nv = static_cast<int>(from.vertices.size());
    ends.resize(nv);
    triangles.resize(nv);
    lengths.resize(nv);
    fell.assign(nv, 0);
    const int pieces = std::max(1, options.threads);
    std::array<std::atomic<int>, 6> why{};
    // Blocks of vertices handed out as the threads finish theirs: the columns' cost varies along the surface
    // (a fallback runs its whole maxLengthMm), so halves of the vertex list take unequal times.
    constexpr int kBlock = 2048;
    std::atomic<int> nextBlock{0};
    std::vector<std::function<void()>> tasks;
    for (int t = 0; t < pieces; ++t)
      tasks.push_back([&] {
        for (int block; (block = nextBlock.fetch_add(kBlock)) < nv;) {
          for (int v = block; v < std::min(nv, block + kBlock); ++v) {
            Trace r = trace(field, v, from, fromBvh, fromAdj, normals[v], toBvh, sign, fromBit, toBit, options);
            // A traced end is a hit's point on `to`; one that is not (once in a million pial columns on Colin27,
            // 0.44 mm off the white) is not trusted: the column falls back.
            if (r.ok) {
              const ClosestPoint on = toBvh.closestPoint(r.end, 2 * kEndOnSurfaceMm);
              if (on.triangle < 0 || on.distance > kEndOnSurfaceMm) r.ok = false, r.why = kEndOffSurface;
            }
            if (!r.ok) {
              const ClosestPoint c = toBvh.closestPoint(from.vertices[v]);
              r.end = c.point;
              r.triangle = c.triangle;
              r.length = c.distance;
              fell[v] = 1;
            }
            why[r.why].fetch_add(1, std::memory_order_relaxed);
            ends[v] = r.end;
            triangles[v] = r.triangle;
            lengths[v] = r.length;
          }
        }
      });
    parallelInvoke(tasks);
    out.fallbackCrossedStart += why[kCrossedStart];
    out.fallbackTooLong += why[kTooLong];
    out.fallbackLeftGrid += why[kLeftGrid];
    out.fallbackNoGradient += why[kNoGradient];
    out.fallbackEndOffSurface += why[kEndOffSurface];
  };
  traceAll(white, whiteBvh, whiteAdj, whiteNormals, pialBvh, 1, 1, 2, out.whiteToPial, out.whiteToPialTriangle,
           out.whiteLengthMm, out.whiteFellBack);
  progress.report("columns: trace", 0.5);
  traceAll(pial, pialBvh, pialAdj, pialNormals, whiteBvh, -1, 2, 1, out.pialToWhite, out.pialToWhiteTriangle,
           out.pialLengthMm, out.pialFellBack);
  for (unsigned char f : out.whiteFellBack) out.whiteFallbacks += f;
  for (unsigned char f : out.pialFellBack) out.pialFallbacks += f;
  out.fallbacks = out.whiteFallbacks + out.pialFallbacks;
  out.traceSeconds = since(t0);
  progress.report("columns: trace", 1);
  return out;
}

ColumnCheck checkColumns(const TriangleMesh& white, const TriangleMesh& pial, const CorticalColumns& columns,
                         SurfaceTrees trees) {
  ColumnCheck check;
  std::unique_ptr<TriangleBvh> whiteTree, pialTree;
  parallelInvoke({[&] { if (!trees.white) whiteTree = std::make_unique<TriangleBvh>(white); },
                  [&] { if (!trees.pial) pialTree = std::make_unique<TriangleBvh>(pial); }});
  const TriangleBvh &whiteBvh = trees.white ? *trees.white : *whiteTree,
                    &pialBvh = trees.pial ? *trees.pial : *pialTree;
  const MeshAdjacency whiteAdj = buildMeshAdjacency(white), pialAdj = buildMeshAdjacency(pial);
  std::vector<double> distances;
  auto triangleNormal = [](const TriangleMesh& m, int t) {
    const auto& tri = m.triangles[t];
    return Eigen::Vector3d(
        (m.vertices[tri[1]] - m.vertices[tri[0]]).cross(m.vertices[tri[2]] - m.vertices[tri[0]]).normalized());
  };
  // One direction: columns from `from`'s vertices ending on `to`.
  auto one = [&](const TriangleMesh& from, const TriangleBvh& fromBvh, const MeshAdjacency& fromAdj,
                 const TriangleMesh& to, const TriangleBvh& toBvh, const std::vector<Eigen::Vector3d>& ends,
                 const std::vector<int>& endTriangles, int& crossFrom, int& crossTo, int& folded) {
    const int nv = static_cast<int>(from.vertices.size());
    if (static_cast<int>(ends.size()) != nv || static_cast<int>(endTriangles.size()) != nv) {
      folded = static_cast<int>(from.triangles.size());
      return;
    }
    const size_t first = distances.size();
    distances.resize(first + nv);
    const unsigned parts = parallelParts();
    std::vector<int> partFrom(parts, 0), partTo(parts, 0), partFolded(parts, 0);
    parallelRanges(static_cast<size_t>(nv), [&](size_t begin, size_t end, unsigned part) {
      std::vector<int> own;
      for (size_t v = begin; v < end; ++v) {
        distances[first + v] = toBvh.closestPoint(ends[v]).distance;
        const Eigen::Vector3d a = from.vertices[v], b = ends[v];
        const double len = (b - a).norm();
        if (len < 1e-9) continue;
        own.assign(fromAdj.vertexTriangles.begin() + fromAdj.triangleOffsets[v],
                   fromAdj.vertexTriangles.begin() + fromAdj.triangleOffsets[v + 1]);
        // Crossing its own surface after leaving the vertex (hits within a micrometre of the start are the start).
        const SegmentHit hf = fromBvh.firstHit(a, b, own);
        if (hf.triangle >= 0 && hf.t * len > 1e-3) ++partFrom[part];
        // Crossing the other surface before the end: the end's own triangle and hits within a micrometre of the
        // end do not count.
        const Eigen::Vector3d stop = a + (b - a) * std::max(0.0, 1 - 1e-3 / len);
        const SegmentHit ht = toBvh.firstHit(a, stop, {endTriangles[v]});
        if (ht.triangle >= 0) ++partTo[part];
      }
    });
    parallelRanges(from.triangles.size(), [&](size_t begin, size_t end, unsigned part) {
      for (size_t i = begin; i < end; ++i) {
        const auto& t = from.triangles[i];
        const Eigen::Vector3d image = (ends[t[1]] - ends[t[0]]).cross(ends[t[2]] - ends[t[0]]);
        Eigen::Vector3d reference = Eigen::Vector3d::Zero();
        for (int c = 0; c < 3; ++c)
          if (endTriangles[t[c]] >= 0) reference += triangleNormal(to, endTriangles[t[c]]);
        if (!(image.dot(reference) > 0)) ++partFolded[part];
      }
    });
    for (unsigned k = 0; k < parts; ++k) crossFrom += partFrom[k], crossTo += partTo[k], folded += partFolded[k];
  };
  int whiteCrossWhite = 0, whiteCrossPial = 0, pialCrossPial = 0, pialCrossWhite = 0;
  one(white, whiteBvh, whiteAdj, pial, pialBvh, columns.whiteToPial, columns.whiteToPialTriangle, whiteCrossWhite,
      whiteCrossPial, check.foldedTriangles);
  one(pial, pialBvh, pialAdj, white, whiteBvh, columns.pialToWhite, columns.pialToWhiteTriangle, pialCrossPial,
      pialCrossWhite, check.foldedPialTriangles);
  check.crossingWhite = whiteCrossWhite + pialCrossWhite;
  check.crossingPial = whiteCrossPial + pialCrossPial;
  check.maxEndDistanceMm = distances.empty() ? 0 : *std::max_element(distances.begin(), distances.end());
  check.p95EndDistanceMm = percentile(distances, 0.95);
  check.lengthP50Mm = percentile(columns.whiteLengthMm, 0.5);
  check.lengthP95Mm = percentile(columns.whiteLengthMm, 0.95);
  return check;
}

}  // namespace bf
