// offsetPial, invalidPrisms and shrinkOffset (anatomy/pial_offset.h): the pial
// surface as the white pushed outward along smoothed normals, its thickness
// limited by the input pial, the sulcal midline and a slope, and every prism
// between the two surfaces kept positive.
#include "anatomy/pial_offset.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <queue>
#include <string>

#include <Eigen/Geometry>

#include "core/parallel.h"
#include "features/vertex_normals.h"

namespace bf {
namespace {

using V3 = Eigen::Vector3d;

// q = p + s d is on p's own side of the white surface: p is (nearly) its closest point there.  On the own side
// the distance from q to the white is s cos(a), a the direction's angle to the surface normal (a little less
// where the surface is concave); past the sulcal midline (the other bank nearer) or past a concave fold's focal
// point it falls below that.  `cosine`: cos(a) less a margin.  The closest point being half the ray's length or
// more ahead of p also says the other bank, where the distances alone would still pass.
bool ownSide(const TriangleBvh& whiteTree, const V3& p, const V3& d, double s, double cosine) {
  const V3 q = p + s * d;
  const ClosestPoint c = whiteTree.closestPoint(q, s * 1.0001 + 1e-9);
  if (c.triangle < 0) return true;  // nothing nearer than p itself
  return c.distance >= cosine * s && (c.point - p).dot(d) < 0.5 * s;
}

// Level triangles of the prism over triangle f keep the orientation of each corner's direction.
bool prismValid(const TriangleMesh& white, const PialOffset& o, int f) {
  const auto& tri = white.triangles[f];
  V3 p[3], e[3];
  for (int c = 0; c < 3; ++c) p[c] = white.vertices[tri[c]], e[c] = o.thicknessMm[tri[c]] * o.directions[tri[c]];
  const V3 n0 = (p[1] - p[0]).cross(p[2] - p[0]);
  for (double w : {0.0, 0.25, 0.5, 0.75, 1.0}) {
    const V3 a = p[0] + w * e[0], b = p[1] + w * e[1], c = p[2] + w * e[2];
    const V3 n = (b - a).cross(c - a);
    for (int k = 0; k < 3; ++k)
      if (!(n.dot(o.directions[tri[k]]) > 0)) return false;
    if (w == 1.0 && !(n.dot(n0) > 0)) return false;
  }
  return true;
}

// One shrink step of vertex v; false when it is already at the least thickness.
bool shrinkVertex(PialOffset& o, int v, const PialOffsetOptions& options) {
  const double t = std::max(options.leastThicknessMm, o.thicknessMm[v] * options.shrink);
  if (!(t < o.thicknessMm[v])) return false;
  o.thicknessMm[v] = t;
  o.shrunk[v] = 1;
  return true;
}

// Shrinks the vertices of failing prisms until none fails or the rounds run out.
void validityPass(const TriangleMesh& white, PialOffset& o, const PialOffsetOptions& options) {
  for (int round = 0; round < options.maxShrinkRounds; ++round) {
    std::vector<int> bad = invalidPrisms(white, o);
    o.invalidPrisms = static_cast<int>(bad.size());
    if (bad.empty()) return;
    bool changed = false;
    std::vector<uint8_t> seen(white.vertices.size(), 0);
    for (int f : bad)
      for (int v : white.triangles[f])
        if (!seen[v]) seen[v] = 1, changed |= shrinkVertex(o, v, options);
    ++o.shrinkRounds;
    if (!changed) return;
  }
  o.invalidPrisms = static_cast<int>(invalidPrisms(white, o).size());
}

}  // namespace

std::vector<Eigen::Vector3d> PialOffset::pialVertices(const std::vector<Eigen::Vector3d>& white) const {
  std::vector<V3> out(white.size());
  for (size_t v = 0; v < white.size(); ++v) out[v] = white[v] + thicknessMm[v] * directions[v];
  return out;
}

std::vector<int> invalidPrisms(const TriangleMesh& white, const PialOffset& offset) {
  std::vector<uint8_t> bad(white.triangles.size(), 0);
  parallelFor(white.triangles.size(), [&](size_t f) { bad[f] = !prismValid(white, offset, static_cast<int>(f)); });
  std::vector<int> out;
  for (size_t f = 0; f < bad.size(); ++f)
    if (bad[f]) out.push_back(static_cast<int>(f));
  return out;
}

std::vector<int> shrinkOffset(const TriangleMesh& white, PialOffset& offset, const std::vector<int>& vertices,
                              const PialOffsetOptions& options) {
  const std::vector<double> before = offset.thicknessMm;
  for (int v : vertices) shrinkVertex(offset, v, options);
  validityPass(white, offset, options);
  std::vector<int> changed;
  for (size_t v = 0; v < before.size(); ++v)
    if (offset.thicknessMm[v] != before[v]) changed.push_back(static_cast<int>(v));
  return changed;
}

Result<PialOffset> offsetPial(const TriangleMesh& white, const MeshAdjacency& adjacency,
                              const std::vector<Eigen::Vector3d>& smoothWhite, const TriangleBvh& whiteTree,
                              const TriangleBvh& inputPialTree, const PialOffsetOptions& options) {
  using R = Result<PialOffset>;
  const auto start = std::chrono::steady_clock::now();
  const size_t n = white.vertices.size();
  if (smoothWhite.size() != n || adjacency.neighbourOffsets.size() != n + 1)
    return R::fail("pial offset: " + std::to_string(smoothWhite.size()) + " smoothed positions and an adjacency of " +
                   std::to_string(adjacency.neighbourOffsets.size() - 1) + " vertices for a white surface of " +
                   std::to_string(n));
  if (!(options.minThicknessMm > 0 && options.maxThicknessMm > options.minThicknessMm && options.shrink > 0 &&
        options.shrink < 1 && options.slope > 0 && options.gapMm >= 0))
    return R::fail("pial offset: invalid options");
  PialOffset o;

  // Directions: smoothed normals, averaged over neighbours.
  const VertexNormals own = vertexNormals(white);
  const VertexNormals smooth = vertexNormals(TriangleMesh{smoothWhite, white.triangles});
  std::vector<V3> d(n), next(n);
  for (size_t v = 0; v < n; ++v) d[v] = V3(smooth.normals[3 * v], smooth.normals[3 * v + 1], smooth.normals[3 * v + 2]);
  for (int round = 0; round < options.directionSmoothing; ++round) {
    parallelFor(n, [&](size_t v) {
      V3 sum = d[v];
      for (const int* u = adjacency.neighboursBegin(static_cast<int>(v)); u != adjacency.neighboursEnd(static_cast<int>(v)); ++u)
        sum += d[*u];
      next[v] = sum.norm() > 0 ? V3(sum.normalized()) : d[v];
    });
    std::swap(d, next);
  }
  // Out of every incident triangle, or blended toward the vertex's own normal until it is.
  std::vector<uint8_t> blended(n, 0);
  parallelFor(n, [&](size_t v) {
    const V3 nv(own.normals[3 * v], own.normals[3 * v + 1], own.normals[3 * v + 2]);
    auto outOfAll = [&](const V3& dir) {
      for (int k = adjacency.triangleOffsets[v]; k < adjacency.triangleOffsets[v + 1]; ++k) {
        const auto& tri = white.triangles[adjacency.vertexTriangles[k]];
        const V3 fn = (white.vertices[tri[1]] - white.vertices[tri[0]]).cross(white.vertices[tri[2]] - white.vertices[tri[0]]);
        if (fn.squaredNorm() > 0 && !(fn.dot(dir) > 0)) return false;
      }
      return true;
    };
    if (outOfAll(d[v])) return;
    blended[v] = 1;
    for (double a : {0.25, 0.5, 0.75, 1.0}) {
      const V3 b = ((1 - a) * d[v] + a * nv).normalized();
      if (outOfAll(b)) {
        d[v] = b;
        return;
      }
    }
    // A fan no blend clears (a vertex of very unequal corner angles): the unit normals of the faces it fails
    // added until it clears them all (a perceptron on the fan's face normals, which a direction separates
    // whenever the fan is a graph over some plane).
    V3 b = nv;
    for (int iteration = 0; iteration < 50 && !outOfAll(b); ++iteration) {
      V3 push = V3::Zero();
      for (int k = adjacency.triangleOffsets[v]; k < adjacency.triangleOffsets[v + 1]; ++k) {
        const auto& tri = white.triangles[adjacency.vertexTriangles[k]];
        const V3 fn = (white.vertices[tri[1]] - white.vertices[tri[0]]).cross(white.vertices[tri[2]] - white.vertices[tri[0]]);
        if (fn.squaredNorm() > 0 && !(fn.dot(b) > 1e-3 * fn.norm())) push += fn.normalized();
      }
      b = (b + 0.5 * push).normalized();
    }
    d[v] = b;
  });
  for (uint8_t b : blended) o.directionsBlended += b;
  o.directions = d;

  // Thickness: the least of the limits along each ray.
  o.thicknessMm.assign(n, 0);
  o.limit.assign(n, OffsetLimit::maximum);
  o.shrunk.assign(n, 0);
  std::vector<uint8_t> noHit(n, 0);
  const double step = 0.25;
  parallelForDynamic((n + 1023) / 1024, [&](size_t chunk) {
    std::vector<int> skip;
    for (size_t v = chunk * 1024; v < std::min(n, (chunk + 1) * 1024); ++v) {
      const V3& p = white.vertices[v];
      const V3& dir = d[v];
      const V3 nv(own.normals[3 * v], own.normals[3 * v + 1], own.normals[3 * v + 2]);
      const double cosine = std::max(0.5, nv.dot(dir)) - options.midlineTolerance;
      double t = options.maxThicknessMm;
      OffsetLimit why = OffsetLimit::maximum;
      const SegmentHit pial = inputPialTree.firstHit(p, p + options.maxThicknessMm * dir);
      if (pial.triangle >= 0) t = pial.t * options.maxThicknessMm, why = OffsetLimit::pial;
      else noHit[v] = 1;
      skip.assign(adjacency.vertexTriangles.begin() + adjacency.triangleOffsets[v],
                  adjacency.vertexTriangles.begin() + adjacency.triangleOffsets[v + 1]);
      // The white again along the ray (a thin gyral blade, the far wall of a slot): half way there at most.
      const SegmentHit again = whiteTree.firstHit(p, p + t * dir, skip);
      if (again.triangle >= 0) t = 0.5 * again.t * t, why = OffsetLimit::white;
      // The midline: the first sample off P's side, refined by bisection.
      if (t > 0 && !ownSide(whiteTree, p, dir, t, cosine)) {
        double lo = 0, hi = t;
        for (double s = step; s < t; s += step) {
          if (!ownSide(whiteTree, p, dir, s, cosine)) {
            hi = s;
            break;
          }
          lo = s;
        }
        for (int i = 0; i < 6; ++i) {
          const double mid = 0.5 * (lo + hi);
          (ownSide(whiteTree, p, dir, mid, cosine) ? lo : hi) = mid;
        }
        const double m = lo - 0.5 * options.gapMm;
        if (m < t) t = m, why = OffsetLimit::midline;
      }
      if (t < options.minThicknessMm) t = options.minThicknessMm, why = OffsetLimit::minimum;
      o.thicknessMm[v] = t;
      o.limit[v] = why;
    }
  });
  for (uint8_t h : noHit) o.noPialHit += h;

  // Slope limit: t_v <= t_u + slope |P_u - P_v|, the least fixed point by Dijkstra from the thinnest.
  {
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
    for (size_t v = 0; v < n; ++v) queue.emplace(o.thicknessMm[v], static_cast<int>(v));
    std::vector<uint8_t> done(n, 0);
    while (!queue.empty()) {
      const auto [t, v] = queue.top();
      queue.pop();
      if (done[v] || t > o.thicknessMm[v]) continue;
      done[v] = 1;
      for (const int* u = adjacency.neighboursBegin(v); u != adjacency.neighboursEnd(v); ++u) {
        const double bound = t + options.slope * (white.vertices[*u] - white.vertices[v]).norm();
        if (!done[*u] && bound < o.thicknessMm[*u]) {
          o.thicknessMm[*u] = bound;
          o.limit[*u] = OffsetLimit::slope;
          queue.emplace(bound, *u);
        }
      }
    }
  }

  validityPass(white, o, options);
  o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return o;
}

}  // namespace bf
