// The white and pial surfaces pushed apart; see nesting_repair.h.
#include "anatomy/nesting_repair.h"

#include <algorithm>
#include <array>
#include <memory>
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
#include "surfaces/pseudo_normal_side.h"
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

// Moves `vertices` to `targets`, keeping the mesh free of self-intersections (it is on entry): where a moved
// triangle meets another, its moved vertices go half way back, up to four times, then all the way (a vertex
// that could not move offends again next round, at a greater depth).  The first check lists the triangles near
// the moved ones, within their moves (`near`); each later check, of fewer vertices moving back inside that
// reach, tests against the last one's list only.
Status applyWithoutFolds(TriangleMesh& m, const MeshAdjacency& vt, const std::vector<int>& vertices,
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
  std::vector<int> near;
  // Halving four times, then all the way back until nothing meets: the start was free of intersections.
  for (int attempt = 0; !active.empty(); ++attempt) {
    std::vector<uint8_t> flagged(m.triangles.size(), 0);
    for (int i : active)
      for (int k = vt.triangleOffsets[vertices[i]]; k < vt.triangleOffsets[vertices[i] + 1]; ++k) flagged[vt.vertexTriangles[k]] = 1;
    if (attempt > 0) {
      std::fill(others.begin(), others.end(), 0);
      for (int t : near) others[t] = 1;
    }
    // Where the active vertices can still go: back towards their starts, no farther than they are from them.
    double reach = 0;
    for (int i : active) reach = std::max(reach, (m.vertices[vertices[i]] - start[i]).norm());
    auto hits = selfIntersectingTriangles(m, flagged, others, &near, reach);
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

// The other surface as the measurements see it: its tree and its pseudo-normals, refitted as it moves.
struct Other {
  const TriangleBvh& tree;
  const PseudoNormalSide& side;
};

// Distances of the counted vertices of `m` (#V flags, empty for all) to the other surface, signed positive inside
// it: the closest point's pseudo-normal side, the winding number where that cannot tell (on an edge nearly
// tangent to the way to the point; rare).
// The previous vertex's distance plus the way to this one bounds this one's (a mesh's vertex order is mostly
// local), which prunes most of the tree's descent.
void measureDistances(const TriangleMesh& m, const std::vector<uint8_t>& counted, const Other& other,
                      std::vector<double>& distance) {
  parallelRanges(m.vertices.size(), [&](size_t begin, size_t end, unsigned) {
    int previous = -1;
    double previousDistance = 0;
    for (size_t v = begin; v < end; ++v) {
      if (!counted.empty() && !counted[v]) continue;
      const Eigen::Vector3d& p = m.vertices[v];
      ClosestPoint c;
      if (previous >= 0) {
        const double bound = previousDistance + (p - m.vertices[previous]).norm();
        c = other.tree.closestPoint(p, bound * (1 + 1e-9) + 1e-9);
      }
      if (c.triangle < 0) c = other.tree.closestPoint(p);
      previous = static_cast<int>(v);
      previousDistance = c.distance;
      // On it (the solids' shared boundary, outside the neocortex): no side to ask for.
      if (c.distance <= 1e-6) {
        distance[v] = 0;
        continue;
      }
      int side = other.side.side(p, c);
      if (side == 0) side = other.tree.inside(p) ? 1 : -1;
      distance[v] = side * c.distance;
    }
  });
}

// The crossings of the two surfaces (touching counts): every edge of `m` with both ends counted (#V flags, empty
// for all) against the other's triangles.  Two triangles that meet have an edge of one through the other, so
// with the edges of both surfaces tested every crossing pair is found.  Marks the edge's ends and its two
// triangles in `mine`, the corners and the triangle it crosses in `theirs` (their vertices and triangles; the
// triangle flags may be empty, not kept).
struct CrossingFlags {
  std::vector<uint8_t>& vertices;
  std::vector<uint8_t>& triangles;
};
// An edge both of whose ends are farther from the other surface than the edge is long cannot reach it
// (`distance`: m's signed distances, +-1e300 where not measured, which are tested).  Edges longer than
// `pruneBelowMm` are always tested: the distances are fresh within the repair's reach of every move, and an
// edge longer than that could pass a move beyond it.
void markCrossings(const TriangleMesh& m, const MeshAdjacency& vt, const std::vector<uint8_t>& counted,
                   const std::vector<double>& distance, double pruneBelowMm, const TriangleBvh& other,
                   CrossingFlags mine, CrossingFlags theirs) {
  const TriangleMesh& o = other.mesh();
  std::vector<std::array<int, 3>> hits;  // (a, b, other triangle)
  std::mutex lock;
  parallelRanges(m.triangles.size(), [&](size_t begin, size_t end, unsigned) {
    std::vector<std::array<int, 3>> local;
    std::vector<int> crossed;
    for (size_t t = begin; t < end; ++t)
      for (int c = 0; c < 3; ++c) {
        const int a = m.triangles[t][c], b = m.triangles[t][(c + 1) % 3];
        if (a > b || (!counted.empty() && (!counted[a] || !counted[b]))) continue;  // each edge once (closed mesh)
        const double nearer = std::min(std::abs(distance[a]), std::abs(distance[b]));
        const double length = (m.vertices[a] - m.vertices[b]).norm();
        if (nearer < 1e299 && nearer > length && length < pruneBelowMm) continue;
        other.allHits(m.vertices[a], m.vertices[b], crossed);
        for (int u : crossed) local.push_back({a, b, u});
      }
    std::lock_guard<std::mutex> guard(lock);
    hits.insert(hits.end(), local.begin(), local.end());
  });
  for (const auto& [a, b, u] : hits) {
    mine.vertices[a] = mine.vertices[b] = 1;
    if (!mine.triangles.empty())
      for (int k = vt.triangleOffsets[a]; k < vt.triangleOffsets[a + 1]; ++k) {
        const auto& f = m.triangles[vt.vertexTriangles[k]];
        if (f[0] == b || f[1] == b || f[2] == b) mine.triangles[vt.vertexTriangles[k]] = 1;
      }
    for (int c = 0; c < 3; ++c) theirs.vertices[o.triangles[u][c]] = 1;
    if (!theirs.triangles.empty()) theirs.triangles[u] = 1;
  }
}

}  // namespace

Result<NestingRepair> repairNesting(TriangleMesh& white, TriangleMesh& pial, const std::vector<uint8_t>& whiteRegion,
                                    double marginMm, int maxRounds, double maxOffendingFraction) {
  using R = Result<NestingRepair>;
  NestingRepair repair;
  if (auto s = validateTriangleMesh(white); !s) return R::fail("white surface: " + s.message());
  if (auto s = validateTriangleMesh(pial); !s) return R::fail("pial surface: " + s.message());
  if (white.triangles.empty() || pial.triangles.empty()) return R::fail("nesting repair: a surface has no triangle");
  const TriangleMesh originalWhite = white, originalPial = pial;
  MeshAdjacency whiteAdjacency, pialAdjacency;  // neighbours and the triangles around each vertex
  parallelInvoke({[&] { whiteAdjacency = buildMeshAdjacency(white); }, [&] { pialAdjacency = buildMeshAdjacency(pial); }});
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
  // One tree and one set of pseudo-normals per surface, refitted after each round's moves.
  auto t0 = std::chrono::steady_clock::now();
  std::unique_ptr<TriangleBvh> pialTreeOwner, whiteTreeOwner;
  parallelInvoke({[&] { pialTreeOwner = std::make_unique<TriangleBvh>(pial); },
                  [&] { whiteTreeOwner = std::make_unique<TriangleBvh>(white); }});
  TriangleBvh &pialTree = *pialTreeOwner, &whiteTree = *whiteTreeOwner;
  PseudoNormalSide pialSide(pial, pialAdjacency), whiteSide(white, whiteAdjacency);
  const Other pialOther{pialTree, pialSide}, whiteOther{whiteTree, whiteSide};
  std::vector<uint8_t> whiteCounted, pialCounted = pialMovable;  // the first round: the white whole
  std::vector<double> whiteDistance(white.vertices.size(), 0.0), pialDistance(pial.vertices.size(), -1e300);
  std::vector<uint8_t> whiteCrossing(white.vertices.size(), 0), pialCrossing(pial.vertices.size(), 0);
  std::vector<uint8_t> noTriangles;
  auto restore = [&] {
    white = originalWhite;
    pial = originalPial;
  };
  // Distances and crossings of the counted vertices, both ways (the last values elsewhere), and the white's
  // crossing triangles when asked for (#T, zeros; whole surfaces only).
  auto measure = [&](std::vector<uint8_t>& whiteCrossingTriangles) {
    measureDistances(white, whiteCounted, pialOther, whiteDistance);
    measureDistances(pial, pialCounted, whiteOther, pialDistance);
    for (size_t v = 0; v < white.vertices.size(); ++v)
      if (whiteCounted.empty() || whiteCounted[v]) whiteCrossing[v] = 0;
    for (size_t v = 0; v < pial.vertices.size(); ++v)
      if (pialCounted.empty() || pialCounted[v]) pialCrossing[v] = 0;
    markCrossings(white, whiteAdjacency, whiteCounted, whiteDistance, reach, pialTree,
                  {whiteCrossing, whiteCrossingTriangles}, {pialCrossing, noTriangles});
    markCrossings(pial, pialAdjacency, pialCounted, pialDistance, reach, whiteTree, {pialCrossing, noTriangles},
                  {whiteCrossing, whiteCrossingTriangles});
  };
  // The white against the pial, whole, per vertex and per triangle (the report's before and after): a vertex is
  // on a crossing triangle when any of its triangles crosses.
  auto wholeWhite = [&](std::vector<uint8_t>&& crossingTriangles) {
    SurfaceNesting n;
    n.signedDistanceMm = whiteDistance;
    n.onCrossingTriangle.assign(white.vertices.size(), 0);
    for (size_t t = 0; t < white.triangles.size(); ++t)
      if (crossingTriangles[t])
        for (int c = 0; c < 3; ++c) n.onCrossingTriangle[white.triangles[t][c]] = 1;
    n.crossingTriangle = std::move(crossingTriangles);
    SurfaceNesting summary = restrictNesting(n, white);
    summary.signedDistanceMm = std::move(n.signedDistanceMm);
    summary.onCrossingTriangle = std::move(n.onCrossingTriangle);
    summary.crossingTriangle = std::move(n.crossingTriangle);
    return summary;
  };
  for (int round = 0;; ++round) {
    // Measure both ways where anything may have changed (everywhere in the first round).
    if (round > 0) {
        pialTree.refit();
      whiteTree.refit();
      pialSide.update();
      whiteSide.update();
      measure(noTriangles);
    }
    if (round == 0) {
      std::vector<uint8_t> crossingTriangles(white.triangles.size(), 0);
      measure(crossingTriangles);
      repair.before = wholeWhite(std::move(crossingTriangles));
      for (size_t v = 0; v < pial.vertices.size(); ++v)
        if (!pialMovable[v]) pialDistance[v] = -1e300;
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
    auto folds = applyWithoutFolds(white, whiteAdjacency, whiteOffending, whiteTarget, whiteCounted);
    if (!folds) return restore(), R::failFrom(folds);
    folds = applyWithoutFolds(pial, pialAdjacency, pialOffending, pialTarget, pialCounted);
    if (!folds) return restore(), R::failFrom(folds);
    repair.foldSeconds += secondsSince(t0);
    t0 = std::chrono::steady_clock::now();
  }
  for (size_t v = 0; v < white.vertices.size(); ++v) {
    const double d = (white.vertices[v] - originalWhite.vertices[v]).norm();
    if (d > 0) ++repair.whiteVerticesMoved, repair.maxWhiteDisplacementMm = std::max(repair.maxWhiteDisplacementMm, d);
  }
  for (size_t v = 0; v < pial.vertices.size(); ++v) {
    const double d = (pial.vertices[v] - originalPial.vertices[v]).norm();
    if (d > 0) ++repair.pialVerticesMoved, repair.maxPialDisplacementMm = std::max(repair.maxPialDisplacementMm, d);
  }
  // The final state: the last round measured every vertex near a move since the first; the crossings once more
  // whole, for the white's crossing triangles.  (A vertex farther than `reach` from every move keeps its first
  // distance: its side cannot have changed, its distance only where moved triangles came nearer than that.)
  t0 = std::chrono::steady_clock::now();
  if (repair.rounds == 0) {
    repair.after = repair.before;
  } else {
    std::vector<uint8_t> crossingTriangles(white.triangles.size(), 0), none;
    std::vector<uint8_t> pialVertices(pial.vertices.size(), 0), whiteVertices(white.vertices.size(), 0);
    markCrossings(white, whiteAdjacency, {}, whiteDistance, reach, pialTree, {whiteVertices, crossingTriangles},
                  {pialVertices, none});
    markCrossings(pial, pialAdjacency, {}, pialDistance, reach, whiteTree, {pialVertices, none},
                  {whiteVertices, crossingTriangles});
    repair.after = wholeWhite(std::move(crossingTriangles));
  }
  repair.measureSeconds += secondsSince(t0);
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
  repair.whiteTree = std::move(whiteTreeOwner);
  repair.pialTree = std::move(pialTreeOwner);
  return repair;
}

}  // namespace bf
