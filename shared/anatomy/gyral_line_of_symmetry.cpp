// The gyral line of symmetry as the set of points equidistant from the two
// sides of the gyrus, with the ends refined from the coarse line's feet
// (gyral_line_of_symmetry.h).  Geodesic distances: Crane et al. 2013 (heat method).
#include "anatomy/gyral_line_of_symmetry.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include <Eigen/LU>

#include "anatomy/level_set_polylines.h"

namespace bf {

namespace {

// The border arc from loop index `from` to `to` (both included), going forwards.
std::vector<int> borderArc(const std::vector<int>& loop, int from, int to) {
  const int n = static_cast<int>(loop.size());
  std::vector<int> arc;
  for (int k = from;; k = (k + 1) % n) {
    arc.push_back(loop[k]);
    if (k == to) break;
  }
  return arc;
}

// The longest open chain with both ends on the border; failing that the longest open chain.
const LevelSetChain* spanningChain(const std::vector<LevelSetChain>& chains,
                                   const std::vector<Eigen::Vector3d>& pos) {
  const LevelSetChain* best = nullptr;
  double bestScore = -1;
  for (const LevelSetChain& c : chains) {
    if (c.closed || c.points.size() < 2) continue;
    double score = polylineLength(positionsOf(c.points, pos));
    if (c.startOnBorder && c.endOnBorder) score += 1e9;
    if (score > bestScore) bestScore = score, best = &c;
  }
  return best;
}

int nearerVertex(const SurfacePoint& p) { return p.b < 0 || p.t < 0.5 ? p.a : p.b; }

// The unit chord of a side over 1.5 mm either way of arc[k]: its direction there, jags averaged out.
Eigen::Vector3d sideDirection(const std::vector<int>& arc, const std::vector<Eigen::Vector3d>& pos,
                              const std::vector<double>& along, int k) {
  const int n = static_cast<int>(arc.size());
  int lo = k, hi = k;
  while (lo > 0 && along[k] - along[lo] < 1.5) --lo;
  while (hi + 1 < n && along[hi] - along[k] < 1.5) ++hi;
  return (pos[arc[hi]] - pos[arc[lo]]).normalized();
}

std::vector<double> arcLengths(const std::vector<int>& arc, const std::vector<Eigen::Vector3d>& pos) {
  std::vector<double> along(arc.size(), 0.0);
  for (size_t k = 1; k < arc.size(); ++k) along[k] = along[k - 1] + (pos[arc[k]] - pos[arc[k - 1]]).norm();
  return along;
}

const double kCosCornerTurn = std::cos(45 * 3.14159265358979323846 / 180);

// From a foot, the side goes on towards the end of the gyrus along it (it
// still faces the other side across the crest) until it turns into the cap
// (by more than 45 degrees from its direction at the foot: the corner of a
// cut) or for at most maxMm.  Keeping that stretch in the side keeps the zero
// set on the crest up to the cap: without it, past the feet the zero set is
// the geodesic bisector of the two feet, which leaves a crest that is not a
// geodesic (gyral_line_of_symmetry.h).
int cornerPastFoot(const std::vector<int>& arc, const std::vector<Eigen::Vector3d>& pos, int foot, int step,
                   double maxMm) {
  const int n = static_cast<int>(arc.size());
  const std::vector<double> along = arcLengths(arc, pos);
  const Eigen::Vector3d footDirection = sideDirection(arc, pos, along, foot);
  int k = foot;
  while (k + step >= 0 && k + step < n && std::abs(along[k + step] - along[foot]) <= maxMm &&
         sideDirection(arc, pos, along, k + step).dot(footDirection) >= kCosCornerTurn)
    k += step;
  return k;
}

// The foot of the geodesic perpendicular from q to a side: the minimum of
// the distance from q along the side, from a parabola fitted by least squares
// to it over `halfWindowMm` of the side either way of `start` (the side's
// vertex nearest the cross-section plane), recentred twice.  The plane alone
// tilts with the line it is taken across, and near an end, where that line
// bends, the two feet then land at different places along the gyrus and their
// bisector bends further (the line drifts off the crest); the nearest vertex
// alone is wherever a jag of the border sticks out.  The window stops where
// the side has turned by more than 45 degrees from its direction at `start`,
// so that it does not run round a corner onto a cap nearer q than the side.
int footOfPerpendicular(const std::vector<int>& arc, const std::vector<Eigen::Vector3d>& pos,
                        const std::vector<double>& dq, int start, double halfWindowMm) {
  const int n = static_cast<int>(arc.size());
  if (n < 3) return start;
  const std::vector<double> along = arcLengths(arc, pos);
  auto direction = [&](int k) { return sideDirection(arc, pos, along, k); };
  const double cosMaxTurn = kCosCornerTurn;
  const Eigen::Vector3d startDirection = direction(start);
  int lo = start, hi = start;
  while (lo > 0 && along[start] - along[lo - 1] <= halfWindowMm &&
         direction(lo - 1).dot(startDirection) >= cosMaxTurn)
    --lo;
  while (hi + 1 < n && along[hi + 1] - along[start] <= halfWindowMm &&
         direction(hi + 1).dot(startDirection) >= cosMaxTurn)
    ++hi;
  int centre = start;
  for (int iteration = 0; iteration < 2; ++iteration) {
    const double s0 = along[centre];
    Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
    Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
    int count = 0;
    for (int k = lo; k <= hi; ++k) {
      const double s = along[k] - s0;
      if (std::abs(s) > halfWindowMm) continue;
      const Eigen::Vector3d basis(s * s, s, 1);
      normal += basis * basis.transpose(), rhs += basis * dq[arc[k]], ++count;
    }
    if (count < 3) break;
    const Eigen::Vector3d c = normal.inverse() * rhs;
    if (!(c[0] > 0)) break;
    const double best = std::clamp(s0 - c[1] / (2 * c[0]), along[lo], along[hi]);
    int next = lo;
    for (int k = lo; k <= hi; ++k)
      if (std::abs(along[k] - best) < std::abs(along[next] - best)) next = k;
    if (next == centre) break;
    centre = next;
  }
  return centre;
}

}  // namespace

std::array<int, 2> gyralEnds(const GyralRegion& region, const HeatGeodesics& geodesics, double coreDepthFraction) {
  const std::vector<int>& loop = region.border;
  const int nb = static_cast<int>(loop.size()), n = static_cast<int>(region.mesh.vertices.size());
  // The core: the vertices deeper inside the gyrus than `coreDepthFraction`
  // of the median depth (distance from the border) over the gyrus.  On a
  // strip of width w the median depth is w/4, so the core drops the strips
  // narrower than w/2 (at 1) and keeps the body.
  const std::vector<double> depth = geodesics.distance(loop);
  std::vector<double> sorted = depth;
  std::nth_element(sorted.begin(), sorted.begin() + n / 2, sorted.end());
  const double minDepth = coreDepthFraction * sorted[n / 2];
  std::vector<int> core;
  for (int v = 0; v < n; ++v)
    if (depth[v] >= minDepth && depth[v] > 0) core.push_back(v);
  auto farthestOf = [](const std::vector<int>& among, const std::vector<double>& d) {
    int best = among[0];
    for (int v : among)
      if (d[v] > d[best]) best = v;
    return best;
  };
  std::array<int, 2> ends{};
  if (core.size() < 2 || !(minDepth > 0)) {
    // No body to speak of (a thin sliver): the double sweep over the border.
    const int a = farthestOf(loop, geodesics.distance({loop[0]}));
    const int b = farthestOf(loop, geodesics.distance({a}));
    for (int k = 0; k < nb; ++k) {
      if (loop[k] == a) ends[0] = k;
      if (loop[k] == b) ends[1] = k;
    }
    return ends;
  }
  // The double sweep over the core finds its two extremities c1, c2 (the
  // body's long axis, whatever its curvature); over the border itself it
  // would find the tips of whatever narrow appendage the labelling left.
  std::vector<int> deepest{core[0]};
  for (int v : core)
    if (depth[v] > depth[deepest[0]]) deepest[0] = v;
  const std::vector<double> fromDeepest = geodesics.distance(deepest);
  const int c1 = farthestOf(core, fromDeepest);
  const std::vector<double> d1 = geodesics.distance({c1});
  const int c2 = farthestOf(core, d1);
  const std::vector<double> d2 = geodesics.distance({c2});
  // Each end is the border point beyond its extremity as seen from the
  // other: the maximum of d2 - d1 (of d1 - d2) over the border, the
  // along-gyrus coordinate through c1 and c2.  It is flat (= |c1 c2|) along
  // the geodesic from c2 through c1 and lower off it, so a side branch next
  // to the end does not win over the cap straight ahead.
  ends = {0, 0};
  for (int k = 1; k < nb; ++k) {
    const int v = loop[k];
    if (d2[v] - d1[v] > d2[loop[ends[0]]] - d1[loop[ends[0]]]) ends[0] = k;
    if (d1[v] - d2[v] > d1[loop[ends[1]]] - d2[loop[ends[1]]]) ends[1] = k;
  }
  return ends;
}

Result<GyralSymmetry> gyralLineOfSymmetry(const GyralRegion& region, const HeatGeodesics& geodesics,
                                          const GyralLinesOptions& options) {
  const auto& pos = region.mesh.vertices;
  const std::vector<int>& loop = region.border;
  const int nb = static_cast<int>(loop.size());
  const std::string name = "line of symmetry (gyrus of " + std::to_string(pos.size()) + " vertices)";
  if (nb < 4) return Result<GyralSymmetry>::fail(name + ": border of " + std::to_string(nb) + " vertices");

  const auto [i1, i2] = gyralEnds(region, geodesics, options.coreDepthFraction);
  if (i1 == i2) return Result<GyralSymmetry>::fail(name + ": the double sweep found a single border point");

  GyralSymmetry out;
  out.farthestPair = {loop[i1], loop[i2]};
  const std::vector<int> sideA = borderArc(loop, i1, i2), sideB = borderArc(loop, i2, i1);
  std::vector<double> dA = geodesics.distance(sideA), dB = geodesics.distance(sideB);

  // The zero set of a - b from border to border, from the end nearer the first of the farthest pair.
  auto zeroSetOf = [&](const std::vector<double>& a,
                       const std::vector<double>& b) -> std::optional<LevelSetChain> {
    std::vector<double> f(a.size());
    for (size_t i = 0; i < f.size(); ++i) f[i] = a[i] - b[i];
    const std::vector<LevelSetChain> chains = levelSetPolylines(region.mesh, f);
    const LevelSetChain* c = spanningChain(chains, pos);
    if (!c) return std::nullopt;
    LevelSetChain chain = *c;
    const Eigen::Vector3d& first = pos[out.farthestPair[0]];
    if ((positionOf(chain.points.back(), pos) - first).norm() <
        (positionOf(chain.points.front(), pos) - first).norm()) {
      std::reverse(chain.points.begin(), chain.points.end());
      std::swap(chain.startOnBorder, chain.endOnBorder);
    }
    return chain;
  };
  const std::optional<LevelSetChain> coarse = zeroSetOf(dA, dB);
  if (!coarse) return Result<GyralSymmetry>::fail(name + ": d_A - d_B has no zero set between the sides");
  std::vector<SurfacePoint> line = coarse->points;
  {
    std::vector<double> widths;
    for (const SurfacePoint& p : line) widths.push_back(valueOf(p, dA) + valueOf(p, dB));
    std::nth_element(widths.begin(), widths.begin() + widths.size() / 2, widths.end());
    out.widthMm = widths[widths.size() / 2];
  }

  // Step 2, twice: from the first line's points `trim` in from its ends, then
  // from the refined line's points closer to the ends, so that the part of
  // the line past the feet (the geodesic bisector of the two feet, which
  // leaves the crest where the crest is not a geodesic) is short.
  auto refine = [&](const std::vector<SurfacePoint>& current, double trim) -> bool {
    const Polyline3 points = positionsOf(current, pos);
    const size_t m = current.size();
    std::array<std::array<int, 2>, 2> footIndex{};
    for (int end = 0; end < 2; ++end) {
      double run = 0;
      size_t k = 0;
      for (; k + 1 < m; ++k) {
        const size_t i = end == 0 ? k : m - 1 - k, j = end == 0 ? k + 1 : m - 2 - k;
        run += (points[j] - points[i]).norm();
        if (run >= trim) break;
      }
      const size_t qi = end == 0 ? std::min(k + 1, m - 1) : m - 1 - std::min(k + 1, m - 1);
      const Eigen::Vector3d q = points[qi];
      // The feet lie in the cross-section through q, perpendicular to the
      // line (the plane through q with the line's tangent as normal): the
      // nearest side vertex by distance alone would be wherever the jagged
      // border of a labelled region happens to stick out, up to ~2 mm along.
      size_t lo = qi, hi = qi;
      while (lo > 0 && (points[lo] - q).norm() < 0.2 * out.widthMm) --lo;
      while (hi + 1 < m && (points[hi] - q).norm() < 0.2 * out.widthMm) ++hi;
      const Eigen::Vector3d tangent = (points[hi] - points[lo]).normalized();
      const std::vector<double> dq = geodesics.distance({nearerVertex(current[qi])});
      for (int side = 0; side < 2; ++side) {
        const std::vector<int>& arc = side == 0 ? sideA : sideB;
        int best = -1, nearest = 0;
        for (int a = 0; a < static_cast<int>(arc.size()); ++a) {
          if (dq[arc[a]] < dq[arc[nearest]]) nearest = a;
          // Only the side's stretch across from q: a curved gyrus's side
          // crosses the plane again far away.
          if (dq[arc[a]] > 1.5 * out.widthMm) continue;
          if (best < 0 ||
              std::abs((pos[arc[a]] - q).dot(tangent)) < std::abs((pos[arc[best]] - q).dot(tangent)))
            best = a;
        }
        footIndex[end][side] =
            footOfPerpendicular(arc, pos, dq, best < 0 ? nearest : best, 0.15 * out.widthMm);
      }
    }
    auto trimmed = [&](const std::vector<int>& arc, int footAtStart, int footAtEnd) {
      const int lo = std::min(footAtStart, footAtEnd), hi = std::max(footAtStart, footAtEnd);
      const int from = cornerPastFoot(arc, pos, lo, -1, 2 * trim),
                to = cornerPastFoot(arc, pos, hi, +1, 2 * trim);
      return std::vector<int>(arc.begin() + from, arc.begin() + to + 1);
    };
    const std::vector<int> trimmedA = trimmed(sideA, footIndex[0][0], footIndex[1][0]);
    const std::vector<int> trimmedB = trimmed(sideB, footIndex[0][1], footIndex[1][1]);
    if (trimmedA.size() < 2 || trimmedB.size() < 2) return false;
    const std::optional<LevelSetChain> fine =
        zeroSetOf(geodesics.distance(trimmedA), geodesics.distance(trimmedB));
    if (!fine || !fine->startOnBorder || !fine->endOnBorder) return false;
    line = fine->points;
    for (int end = 0; end < 2; ++end)
      for (int side = 0; side < 2; ++side)
        out.feet[end][side] = (side == 0 ? sideA : sideB)[footIndex[end][side]];
    return true;
  };
  const double coarseLength = polylineLength(positionsOf(line, pos));
  const double trim = options.endTrimWidths * out.widthMm;
  if (trim > 0 && coarseLength > 2 * trim + 0.5 * out.widthMm && refine(line, trim)) {
    out.endsRefined = true;
    refine(std::vector<SurfacePoint>(line), options.finalTrimWidths * out.widthMm);
  }
  out.line = std::move(line);
  out.lengthMm = polylineLength(positionsOf(out.line, pos));
  return out;
}

}  // namespace bf
