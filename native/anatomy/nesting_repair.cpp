// The white and pial surfaces pushed apart; see nesting_repair.h.
#include "anatomy/nesting_repair.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <tuple>
#include <unordered_map>

#include <Eigen/Geometry>

#include "core/parallel.h"
#include "reconstruct/self_intersection.h"
#include "surfaces/mesh_adjacency.h"
#include "surfaces/triangle_bvh.h"

namespace bf {
namespace {

// The unit normal of a triangle (outward for an outward-oriented surface); zero when degenerate.
Eigen::Vector3d triangleNormal(const TriangleMesh& m, int t) {
  const auto& f = m.triangles[t];
  const Eigen::Vector3d n = (m.vertices[f[1]] - m.vertices[f[0]]).cross(m.vertices[f[2]] - m.vertices[f[0]]);
  const double length = n.norm();
  return length > 0 ? Eigen::Vector3d(n / length) : Eigen::Vector3d::Zero();
}

// Points hashed by cells of side `radius`: "is any of them within `radius` of this vertex?".
class NearPoints {
 public:
  explicit NearPoints(double radius) : radius_(radius) {}
  void add(const Eigen::Vector3d& p) { cells_[key(cellOf(p))].push_back(p); }
  bool near(const Eigen::Vector3d& p) const {
    const auto c = cellOf(p);
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = cells_.find(key({c[0] + dx, c[1] + dy, c[2] + dz}));
          if (it == cells_.end()) continue;
          for (const auto& q : it->second)
            if ((q - p).squaredNorm() < radius_ * radius_) return true;
        }
    return false;
  }

 private:
  std::array<int64_t, 3> cellOf(const Eigen::Vector3d& p) const {
    return {static_cast<int64_t>(std::floor(p.x() / radius_)), static_cast<int64_t>(std::floor(p.y() / radius_)),
            static_cast<int64_t>(std::floor(p.z() / radius_))};
  }
  static uint64_t key(const std::array<int64_t, 3>& c) {
    return (static_cast<uint64_t>(c[0] & 0x1fffff) << 42) | (static_cast<uint64_t>(c[1] & 0x1fffff) << 21) |
           static_cast<uint64_t>(c[2] & 0x1fffff);
  }
  double radius_;
  std::unordered_map<uint64_t, std::vector<Eigen::Vector3d>> cells_;
};

// Flags (#V) of the vertices of `mesh` within about `radius` of a moved point, grown by one ring so that their
// triangles are whole in the measurement.
std::vector<uint8_t> nearMoved(const TriangleMesh& mesh, const MeshAdjacency& adjacency, const NearPoints& cells) {
  const size_t nv = mesh.vertices.size();
  std::vector<uint8_t> near(nv, 0), grown(nv, 0);
  parallelFor(nv, [&](size_t v) { near[v] = cells.near(mesh.vertices[v]); });
  for (size_t v = 0; v < nv; ++v) {
    if (!near[v]) continue;
    grown[v] = 1;
    for (const int* w = adjacency.neighboursBegin(static_cast<int>(v)); w != adjacency.neighboursEnd(static_cast<int>(v)); ++w)
      grown[*w] = 1;
  }
  return grown;
}

// The 99.9th percentile of the edge lengths: the reach of all but the rare long triangles (the final
// measurement, of every vertex, sees those).
double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double longEdgeMm(const TriangleMesh& m) {
  std::vector<double> lengths;
  lengths.reserve(m.triangles.size());
  for (const auto& f : m.triangles) lengths.push_back((m.vertices[f[0]] - m.vertices[f[1]]).norm());
  if (lengths.empty()) return 0;
  const size_t k = lengths.size() * 999 / 1000;
  std::nth_element(lengths.begin(), lengths.begin() + static_cast<long>(k), lengths.end());
  return lengths[k];
}

// The triangles around each vertex (CSR).
struct VertexTriangles {
  std::vector<int> offsets, triangles;
};
VertexTriangles vertexTriangles(const TriangleMesh& m) {
  VertexTriangles vt;
  vt.offsets.assign(m.vertices.size() + 1, 0);
  for (const auto& f : m.triangles)
    for (int c = 0; c < 3; ++c) ++vt.offsets[f[c] + 1];
  for (size_t v = 0; v < m.vertices.size(); ++v) vt.offsets[v + 1] += vt.offsets[v];
  vt.triangles.resize(vt.offsets.back());
  std::vector<int> next(vt.offsets.begin(), vt.offsets.end() - 1);
  for (size_t t = 0; t < m.triangles.size(); ++t)
    for (int c = 0; c < 3; ++c) vt.triangles[next[m.triangles[t][c]]++] = static_cast<int>(t);
  return vt;
}

// Moves `vertices` to `targets`, keeping the mesh free of self-intersections (it is on entry): where a moved
// triangle meets another, its moved vertices go half way back, up to four times, then all the way (a vertex
// that could not move offends again next round, at a greater depth).
Status applyWithoutFolds(TriangleMesh& m, const VertexTriangles& vt, const std::vector<int>& vertices,
                         const std::vector<Eigen::Vector3d>& targets, const std::vector<uint8_t>& nearVertices) {
  // The triangles that can meet a moved one: those with a vertex near a move.
  std::vector<uint8_t> others(m.triangles.size(), 0);
  for (size_t t = 0; t < m.triangles.size(); ++t)
    for (int c = 0; c < 3; ++c) others[t] |= nearVertices[m.triangles[t][c]];
  std::vector<Eigen::Vector3d> start(vertices.size());
  std::vector<int> slot(m.vertices.size(), -1);
  for (size_t i = 0; i < vertices.size(); ++i) {
    start[i] = m.vertices[vertices[i]];
    slot[vertices[i]] = static_cast<int>(i);
    m.vertices[vertices[i]] = targets[i];
  }
  std::vector<int> active(vertices.size());
  for (size_t i = 0; i < vertices.size(); ++i) active[i] = static_cast<int>(i);
  // Halving four times, then all the way back until nothing meets: the start was free of intersections.
  for (int attempt = 0; !active.empty(); ++attempt) {
    std::vector<uint8_t> flagged(m.triangles.size(), 0);
    for (int i : active)
      for (int k = vt.offsets[vertices[i]]; k < vt.offsets[vertices[i] + 1]; ++k) flagged[vt.triangles[k]] = 1;
    auto hits = selfIntersectingTriangles(m, flagged, others);
    if (!hits) return Status::fail("nesting repair: self-intersection check: " + hits.message());
    active.clear();
    for (int t : *hits)
      for (int c = 0; c < 3; ++c)
        if (const int i = slot[m.triangles[t][c]]; i >= 0 && m.vertices[vertices[i]] != start[i]) active.push_back(i);
    std::sort(active.begin(), active.end());
    active.erase(std::unique(active.begin(), active.end()), active.end());
    for (int i : active) {
      Eigen::Vector3d& p = m.vertices[vertices[i]];
      p = attempt < 4 ? Eigen::Vector3d(start[i] + 0.5 * (p - start[i])) : start[i];
    }
  }
  return Status::ok();
}

// The moves extended to the movable neighbours of the moved vertices, each by half the mean move of its moved
// neighbours: a patch moved together folds far less than single vertices pulled by their own closest points.
void addFollowers(const TriangleMesh& m, const MeshAdjacency& adjacency, const std::vector<uint8_t>& movable,
                  std::vector<int>& vertices, std::vector<Eigen::Vector3d>& targets) {
  std::vector<int> slot(m.vertices.size(), -1);
  for (size_t i = 0; i < vertices.size(); ++i) slot[vertices[i]] = static_cast<int>(i);
  const size_t leaders = vertices.size();
  std::vector<Eigen::Vector3d> sum;
  std::vector<int> count;
  std::vector<int> follower(m.vertices.size(), -1);
  for (size_t i = 0; i < leaders; ++i) {
    const Eigen::Vector3d move = targets[i] - m.vertices[vertices[i]];
    for (const int* w = adjacency.neighboursBegin(vertices[i]); w != adjacency.neighboursEnd(vertices[i]); ++w) {
      if (slot[*w] >= 0 || !movable[*w]) continue;
      if (follower[*w] < 0) {
        follower[*w] = static_cast<int>(sum.size());
        sum.emplace_back(Eigen::Vector3d::Zero());
        count.push_back(0);
        vertices.push_back(*w);
      }
      sum[follower[*w]] += move;
      ++count[follower[*w]];
    }
  }
  for (size_t k = 0; k < sum.size(); ++k) targets.push_back(m.vertices[vertices[leaders + k]] + 0.5 * sum[k] / count[k]);
}

// Distances of the counted vertices of `m` (#V flags) to the other surface, signed positive inside it: by the
// winding number where the last distance was within `keep` of it, else by the last sign (nothing moved farther).
void measureAgainst(const TriangleMesh& m, const std::vector<uint8_t>& counted, const TriangleBvh& other,
                    std::vector<double>& distance, double keep) {
  parallelFor(m.vertices.size(), [&](size_t v) {
    if (!counted[v]) return;
    const double d = other.closestPoint(m.vertices[v]).distance;
    const bool inside = std::abs(distance[v]) < keep ? other.inside(m.vertices[v]) : distance[v] > 0;
    distance[v] = inside ? d : -d;
  });
}

// Marks the vertices of the counted edges of `m` that cross the other surface, and the corners of the other's
// triangle they cross (touching counts).  Two triangles that meet have an edge of one through the other, so
// with the edges of both surfaces tested every crossing pair is found (each edge reports its first crossing;
// the rounds find the rest).
void markCrossings(const TriangleMesh& m, const std::vector<uint8_t>& counted, const TriangleBvh& other,
                   std::vector<uint8_t>& mine, std::vector<uint8_t>& theirs) {
  const TriangleMesh& o = other.mesh();
  std::vector<std::array<int, 3>> hits;  // (a, b, other triangle)
  std::mutex lock;
  parallelRanges(m.triangles.size(), [&](size_t begin, size_t end, unsigned) {
    std::vector<std::array<int, 3>> local;
    for (size_t t = begin; t < end; ++t)
      for (int c = 0; c < 3; ++c) {
        const int a = m.triangles[t][c], b = m.triangles[t][(c + 1) % 3];
        if (a > b || (!counted.empty() && (!counted[a] || !counted[b]))) continue;  // each edge once (closed mesh)
        const SegmentHit hit = other.firstHit(m.vertices[a], m.vertices[b]);
        if (hit.triangle >= 0) local.push_back({a, b, hit.triangle});
      }
    std::lock_guard<std::mutex> guard(lock);
    hits.insert(hits.end(), local.begin(), local.end());
  });
  for (const auto& [a, b, t] : hits) {
    mine[a] = mine[b] = 1;
    for (int c = 0; c < 3; ++c) theirs[o.triangles[t][c]] = 1;
  }
}

}  // namespace

Result<NestingRepair> repairNesting(TriangleMesh& white, TriangleMesh& pial, const std::vector<uint8_t>& whiteRegion,
                                    double marginMm, int maxRounds, double maxOffendingFraction) {
  using R = Result<NestingRepair>;
  NestingRepair repair;
  const TriangleMesh originalWhite = white, originalPial = pial;
  const MeshAdjacency whiteAdjacency = buildMeshAdjacency(white), pialAdjacency = buildMeshAdjacency(pial);
  const VertexTriangles whiteTriangles = vertexTriangles(white), pialTriangles = vertexTriangles(pial);
  // A vertex can start or stop offending only where the other surface, or a neighbour of its own, moved: within
  // the deepest move plus the margin plus a triangle's reach.
  const double maxStepMm = 0.25;
  const double reach = maxStepMm + marginMm + std::max(longEdgeMm(white), longEdgeMm(pial));
  // The region that may move: the white region grown by a few rings, and the pial near it.
  std::vector<uint8_t> whiteMovable(white.vertices.size(), 1), pialMovable(pial.vertices.size(), 1);
  if (!whiteRegion.empty()) {
    if (whiteRegion.size() != white.vertices.size()) return R::fail("nesting repair: the region has the wrong size");
    whiteMovable = whiteRegion;
    for (int ring = 0; ring < 3; ++ring) {
      std::vector<uint8_t> grown = whiteMovable;
      for (size_t v = 0; v < white.vertices.size(); ++v)
        if (whiteMovable[v])
          for (const int* w = whiteAdjacency.neighboursBegin(static_cast<int>(v)); w != whiteAdjacency.neighboursEnd(static_cast<int>(v)); ++w)
            grown[*w] = 1;
      whiteMovable.swap(grown);
    }
    // The pial within 2 mm of the region's white: the sheets that can cross it within the deepest move.
    NearPoints nearRegion(2.0);
    for (size_t v = 0; v < white.vertices.size(); ++v)
      if (whiteMovable[v]) nearRegion.add(white.vertices[v]);
    parallelFor(pial.vertices.size(), [&](size_t v) { pialMovable[v] = nearRegion.near(pial.vertices[v]); });
  }
  std::vector<uint8_t> whiteCounted, pialCounted;  // empty: every vertex (the first round)
  std::vector<double> whiteDistance(white.vertices.size(), 1e300), pialDistance(pial.vertices.size(), -1e300);
  std::vector<uint8_t> whiteCrossing(white.vertices.size(), 0), pialCrossing(pial.vertices.size(), 0);
  auto restore = [&] {
    white = originalWhite;
    pial = originalPial;
  };
  for (int round = 0;; ++round) {
    // Measure both ways where anything may have changed; keep the last value elsewhere.  The first round
    // measures both with CGAL (the white whole: the report's `before`), the later ones with this round's trees.
    auto t0 = std::chrono::steady_clock::now();
    const TriangleBvh pialTree(pial), whiteTree(white);
    if (round == 0) {
      auto w = measureNesting(white, pial, {}, 1e-4, true);
      if (!w) return restore(), R::failFrom(*&w);
      auto p = measureNesting(pial, white, pialMovable, 1e-4, true);
      if (!p) return restore(), R::failFrom(*&p);
      whiteDistance = w->signedDistanceMm;
      whiteCrossing = w->onCrossingTriangle;
      pialDistance = p->signedDistanceMm;
      pialCrossing = p->onCrossingTriangle;
      for (size_t v = 0; v < pial.vertices.size(); ++v)
        if (!pialMovable[v]) pialDistance[v] = -1e300;
      repair.before = std::move(*w);
    } else {
      // Nothing moved by more than a step each, so a vertex farther than two steps from the other surface kept
      // its side; only the nearer ones ask the winding number.
      const double keep = 2 * maxStepMm + marginMm;
      measureAgainst(white, whiteCounted, pialTree, whiteDistance, keep);
      measureAgainst(pial, pialCounted, whiteTree, pialDistance, keep);
      for (size_t v = 0; v < white.vertices.size(); ++v)
        if (whiteCounted[v]) whiteCrossing[v] = 0;
      for (size_t v = 0; v < pial.vertices.size(); ++v)
        if (pialCounted[v]) pialCrossing[v] = 0;
      markCrossings(white, whiteCounted, pialTree, whiteCrossing, pialCrossing);
      markCrossings(pial, pialCounted, whiteTree, pialCrossing, whiteCrossing);
    }
    repair.measureSeconds += secondsSince(t0);
    std::vector<int> whiteOffending, pialOffending;
    for (size_t v = 0; v < white.vertices.size(); ++v)
      if (whiteMovable[v] && (whiteDistance[v] < marginMm || whiteCrossing[v])) whiteOffending.push_back(static_cast<int>(v));
    for (size_t v = 0; v < pial.vertices.size(); ++v)
      if (pialMovable[v] && (pialDistance[v] > -1e-4 || pialCrossing[v])) pialOffending.push_back(static_cast<int>(v));
    if (round == 0) {
      for (size_t v = 0; v < pial.vertices.size(); ++v) repair.pialInsideBefore += pialDistance[v] > -1e-4;
      if (whiteOffending.size() > maxOffendingFraction * white.vertices.size()) {
        char buf[200];
        std::snprintf(buf, sizeof buf, "%zu of %zu white vertices are outside or within %.2f mm of the pial surface",
                      whiteOffending.size(), white.vertices.size(), marginMm);
        return R::fail(buf);
      }
    }
    if ((whiteOffending.empty() && pialOffending.empty()) || round == maxRounds) break;
    repair.rounds = round + 1;
    // Each round goes a little deeper, so that vertices moved onto a fold of the other surface come off it.  Both
    // surfaces move against the other's position at the start of the round: the white inwards, the pial
    // outwards, so the two moves only separate them further.
    const double depth = std::min(marginMm * (1.5 + round), 4 * marginMm);
    t0 = std::chrono::steady_clock::now();
    std::vector<Eigen::Vector3d> whiteTarget(whiteOffending.size()), pialTarget(pialOffending.size());
    parallelFor(whiteOffending.size(), [&](size_t i) {
      const int v = whiteOffending[i];
      whiteTarget[i] = white.vertices[v];
      const ClosestPoint cp = pialTree.closestPoint(white.vertices[v]);
      if (cp.triangle < 0) return;
      const Eigen::Vector3d normal = triangleNormal(pial, cp.triangle);
      whiteTarget[i] = whiteDistance[v] < marginMm ? Eigen::Vector3d(cp.point - depth * normal)
                                                   : Eigen::Vector3d(white.vertices[v] - depth * normal);
    });
    parallelFor(pialOffending.size(), [&](size_t i) {
      const int v = pialOffending[i];
      pialTarget[i] = pial.vertices[v];
      const ClosestPoint cp = whiteTree.closestPoint(pial.vertices[v]);
      if (cp.triangle < 0) return;
      const Eigen::Vector3d normal = triangleNormal(white, cp.triangle);
      pialTarget[i] = pialDistance[v] > -1e-4 ? Eigen::Vector3d(cp.point + depth * normal)
                                                  : Eigen::Vector3d(pial.vertices[v] + depth * normal);
    });
    // At most maxStepMm a round: a sheet retracting from the other surface moves as a whole, its deepest
    // vertices not leaping over the shallower ones.
    auto cap = [&](const TriangleMesh& m, const std::vector<int>& vs, std::vector<Eigen::Vector3d>& targets) {
      for (size_t i = 0; i < vs.size(); ++i) {
        const Eigen::Vector3d step = targets[i] - m.vertices[vs[i]];
        if (step.norm() > maxStepMm) targets[i] = m.vertices[vs[i]] + maxStepMm * step.normalized();
      }
    };
    cap(white, whiteOffending, whiteTarget);
    cap(pial, pialOffending, pialTarget);
    addFollowers(white, whiteAdjacency, whiteMovable, whiteOffending, whiteTarget);
    addFollowers(pial, pialAdjacency, pialMovable, pialOffending, pialTarget);
    NearPoints moved(reach);
    for (size_t i = 0; i < whiteOffending.size(); ++i) {
      moved.add(white.vertices[whiteOffending[i]]);
      moved.add(whiteTarget[i]);
    }
    for (size_t i = 0; i < pialOffending.size(); ++i) {
      moved.add(pial.vertices[pialOffending[i]]);
      moved.add(pialTarget[i]);
    }
    whiteCounted = nearMoved(white, whiteAdjacency, moved);
    pialCounted = nearMoved(pial, pialAdjacency, moved);
    repair.moveSeconds += secondsSince(t0);
    t0 = std::chrono::steady_clock::now();
    auto folds = applyWithoutFolds(white, whiteTriangles, whiteOffending, whiteTarget, whiteCounted);
    if (!folds) return restore(), R::failFrom(folds);
    folds = applyWithoutFolds(pial, pialTriangles, pialOffending, pialTarget, pialCounted);
    if (!folds) return restore(), R::failFrom(folds);
    repair.foldSeconds += secondsSince(t0);
  }
  for (size_t v = 0; v < white.vertices.size(); ++v) {
    const double d = (white.vertices[v] - originalWhite.vertices[v]).norm();
    if (d > 0) ++repair.whiteVerticesMoved, repair.maxWhiteDisplacementMm = std::max(repair.maxWhiteDisplacementMm, d);
  }
  for (size_t v = 0; v < pial.vertices.size(); ++v) {
    const double d = (pial.vertices[v] - originalPial.vertices[v]).norm();
    if (d > 0) ++repair.pialVerticesMoved, repair.maxPialDisplacementMm = std::max(repair.maxPialDisplacementMm, d);
  }
  // The final state, measured whole: the caller's region summary comes from it.
  if (repair.rounds == 0) {
    repair.after = repair.before;
  } else {
    auto w = measureNesting(white, pial, {}, 1e-4, true);
    if (!w) return restore(), R::failFrom(*&w);
    repair.after = std::move(*w);
  }
  // Every move was kept free of intersections by applyWithoutFolds; checked once more over the triangles of the
  // moved vertices (the rest is the input, which a file's float rounding may already have crossed).
  for (auto [mesh, original, name] : {std::tuple{&white, &originalWhite, "white"}, std::tuple{&pial, &originalPial, "pial"}}) {
    std::vector<uint8_t> movedTriangle(mesh->triangles.size(), 0);
    bool any = false;
    for (size_t t = 0; t < mesh->triangles.size(); ++t)
      for (int c = 0; c < 3; ++c)
        if (mesh->vertices[mesh->triangles[t][c]] != original->vertices[mesh->triangles[t][c]]) movedTriangle[t] = 1, any = true;
    if (!any) continue;
    auto hits = selfIntersectingTriangles(*mesh, movedTriangle);
    if (!hits) return restore(), R::fail(std::string("nesting repair: self-intersection check: ") + hits.message());
    if (!hits->empty())
      return restore(), R::fail(std::string("nesting repair: the repaired ") + name +
                                " surface would intersect itself (guarantee self_intersection_free)");
  }
  repair.selfIntersectionFree = true;
  return repair;
}

}  // namespace bf
