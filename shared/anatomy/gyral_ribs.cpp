// Gyral ribs at the bends of the line of symmetry, and gyralLines() for one
// gyrus (gyral_ribs.h).
#include "anatomy/gyral_ribs.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <optional>
#include <string>

#include <Eigen/Geometry>

#include "anatomy/level_set_polylines.h"
#include "surfaces/surface_diffusion.h"

namespace bf {

namespace {

constexpr double kPi = 3.14159265358979323846;

std::vector<Eigen::Vector3d> vertexNormals(const TriangleMesh& mesh) {
  std::vector<Eigen::Vector3d> n(mesh.vertices.size(), Eigen::Vector3d::Zero());
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d a = (mesh.vertices[t[1]] - mesh.vertices[t[0]]).cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]);
    for (int k : t) n[k] += a;  // area-weighted
  }
  for (auto& v : n)
    if (v.norm() > 0) v.normalize();
  return n;
}

// A polyline with its cumulative arc length, read at any arc length.
struct ArcLength {
  Polyline3 points;
  std::vector<double> s;
  explicit ArcLength(Polyline3 p) : points(std::move(p)), s(points.size(), 0.0) {
    for (size_t i = 1; i < points.size(); ++i) s[i] = s[i - 1] + (points[i] - points[i - 1]).norm();
  }
  double length() const { return s.empty() ? 0 : s.back(); }
  // Segment index i and fraction f with s[i] + f (s[i+1] - s[i]) = at.
  std::pair<size_t, double> locate(double at) const {
    const size_t i = std::min<size_t>(std::upper_bound(s.begin(), s.end(), at) - s.begin(), s.size() - 1);
    const size_t lo = i == 0 ? 0 : i - 1;
    const double ds = s[lo + 1] - s[lo];
    return {lo, ds > 0 ? std::clamp((at - s[lo]) / ds, 0.0, 1.0) : 0.0};
  }
  template <class V>
  V at(const std::vector<V>& perPoint, double a) const {
    const auto [i, f] = locate(a);
    return perPoint[i] + f * (perPoint[i + 1] - perPoint[i]);
  }
};

SurfacePoint toGlobal(const SurfacePoint& p, const std::vector<int>& map) {
  return {map[p.a], p.b < 0 ? -1 : map[p.b], p.t};
}


// The coarse level for the bends (thesis VI-B: the sectional curves are cut
// where the medial axis bends sharply, seen on a very smooth fit): the gyrus
// diffused over `scaleMm`, so that the line's ups and downs over the
// secondary folds and terraces of the white surface do not count as bends.
// The border (the fundi and cuts) stays put: the gyrus relaxes into a smooth
// membrane over it, and a flat gyrus is left as it is; with a free border
// the diffusion would also shrink the gyrus's outline and round the bends of
// a flat one.  Same connectivity, so the line's points carry over.
Result<GyralRegion> membraneCopy(const GyralRegion& region, double scaleMm) {
  std::vector<int> border;
  std::vector<std::array<int, 2>> edges;
  for (const auto& t : region.mesh.triangles)
    for (int k = 0; k < 3; ++k) edges.push_back({std::min(t[k], t[(k + 1) % 3]), std::max(t[k], t[(k + 1) % 3])});
  std::sort(edges.begin(), edges.end());
  for (size_t i = 0; i < edges.size();) {
    size_t j = i;
    while (j < edges.size() && edges[j] == edges[i]) ++j;
    if (j - i == 1) border.push_back(edges[i][0]), border.push_back(edges[i][1]);
    i = j;
  }
  Result<SurfaceDiffusion> diffusion = SurfaceDiffusion::build(region.mesh, scaleMm * scaleMm, border);
  if (!diffusion) return Result<GyralRegion>::failFrom(diffusion);
  GyralRegion coarse = region;
  for (int axis = 0; axis < 3; ++axis) {
    std::vector<double> x(region.mesh.vertices.size());
    for (size_t v = 0; v < x.size(); ++v) x[v] = region.mesh.vertices[v][axis];
    x = diffusion->apply(x);
    for (size_t v = 0; v < x.size(); ++v) coarse.mesh.vertices[v][axis] = x[v];
  }
  return coarse;
}

}  // namespace

TurningProfile turningProfile(const GyralRegion& region, const std::vector<SurfacePoint>& line, double windowMm,
                              double stepMm) {
  TurningProfile out;
  if (line.size() < 2) return out;
  const ArcLength arc(positionsOf(line, region.mesh.vertices));
  const Polyline3 normals = positionsOf(line, vertexNormals(region.mesh));
  // The plane the turning is measured in: the mean of the surface normals
  // along the line over the whole window, not the normal at p(s).  On a
  // terraced white surface (0.7 mm sections) one vertex normal can lie
  // nearly along the line, and the tangents projected onto its plane then
  // point anywhere: 180-degree "bends" on Colin27 where the line is straight.
  Polyline3 normalSum(normals.size(), Eigen::Vector3d::Zero());
  for (size_t i = 1; i < normals.size(); ++i)
    normalSum[i] = normalSum[i - 1] + 0.5 * (arc.s[i] - arc.s[i - 1]) * (normals[i] + normals[i - 1]);
  const double half = windowMm / 2, delta = windowMm / 8;
  // Each tangent is a chord over 2 delta, which averages out the zig-zag of
  // a line traced through triangles.
  auto tangent = [&](double s) { return Eigen::Vector3d(arc.at(arc.points, s + delta) - arc.at(arc.points, s - delta)); };
  for (double s = half + delta; s <= arc.length() - half - delta + 1e-9; s += stepMm) {
    Eigen::Vector3d n = arc.at(normalSum, s + half + delta) - arc.at(normalSum, s - half - delta);
    n = n.norm() > 0 ? n.normalized() : arc.at(normals, s).normalized();
    Eigen::Vector3d in = tangent(s - half), outTangent = tangent(s + half);
    in -= n * n.dot(in);
    outTangent -= n * n.dot(outTangent);
    out.atMm.push_back(s);
    out.turningDeg.push_back(std::atan2(n.dot(in.cross(outTangent)), in.dot(outTangent)) * 180 / kPi);
  }
  return out;
}

Result<std::vector<GyralRibLine>> gyralRibs(const GyralRegion& region, const HeatGeodesics& geodesics,
                                            const std::vector<SurfacePoint>& symmetry,
                                            const GyralLinesOptions& options, const GyralRegion* coarse, double widthMm) {
  const auto& pos = region.mesh.vertices;
  // The window is at least a gyral width: a bend of the gyrus, not a wiggle
  // of its crest within its own width.
  const double w = std::max(options.bendWindowMm, options.bendWindowWidths * widthMm);
  if (!(w > 0)) return Result<std::vector<GyralRibLine>>::fail("gyral ribs: bend window must be positive");
  std::vector<GyralRibLine> ribs;
  if (symmetry.size() < 2) return ribs;
  const double step = std::min(0.25, w / 16);
  // The bends are those of the line on the coarse copy (when given); each
  // profile position is carried to the line on the surface through the
  // line's points, which both copies share.
  const GyralRegion& bendRegion = coarse ? *coarse : region;
  TurningProfile profile = turningProfile(bendRegion, symmetry, w, step);
  if (coarse) {
    const ArcLength onCoarse(positionsOf(symmetry, coarse->mesh.vertices));
    const ArcLength onSurface(positionsOf(symmetry, region.mesh.vertices));
    for (double& at : profile.atMm) at = onCoarse.at(onSurface.s, at);
  }
  const std::vector<double>& th = profile.turningDeg;
  // A bend stands out of the line's own, even turning: a gyrus that curves evenly (a band about a pole, a
  // cingulate arc) has no bend to cut at, however far it turns in all.
  std::vector<double> magnitude;
  for (double t : th) magnitude.push_back(std::abs(t));
  double even = 0;
  if (!magnitude.empty()) {
    std::nth_element(magnitude.begin(), magnitude.begin() + magnitude.size() / 2, magnitude.end());
    even = magnitude[magnitude.size() / 2];
  }
  std::vector<size_t> peaks;
  for (size_t j = 0; j < th.size(); ++j) {
    const double a = std::abs(th[j]);
    if (a < std::max(options.bendThresholdDeg, even + options.bendThresholdDeg / 3)) continue;
    if ((j > 0 && std::abs(th[j - 1]) > a) || (j + 1 < th.size() && std::abs(th[j + 1]) >= a)) continue;
    peaks.push_back(j);
  }
  std::sort(peaks.begin(), peaks.end(), [&](size_t x, size_t y) { return std::abs(th[x]) > std::abs(th[y]); });
  std::vector<size_t> kept;
  for (size_t j : peaks) {
    bool near = false;
    for (size_t k : kept) near |= std::abs(profile.atMm[j] - profile.atMm[k]) < w;
    if (!near) kept.push_back(j);
  }
  if (kept.empty()) return ribs;
  // A bend sharper than the window turns the line by its full angle wherever
  // the window spans it: a plateau, whose middle is the bend.
  std::vector<double> ribAt;
  for (size_t j : kept) {
    const double level = 0.95 * std::abs(th[j]);
    size_t lo = j, hi = j;
    while (lo > 0 && std::abs(th[lo - 1]) >= level && th[lo - 1] * th[j] > 0) --lo;
    while (hi + 1 < th.size() && std::abs(th[hi + 1]) >= level && th[hi + 1] * th[j] > 0) ++hi;
    ribAt.push_back(0.5 * (profile.atMm[lo] + profile.atMm[hi]));
  }
  std::vector<size_t> order(kept.size());
  for (size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](size_t x, size_t y) { return ribAt[x] < ribAt[y]; });

  auto sourcesOf = [](const SurfacePoint& p) { return p.b < 0 ? std::vector<int>{p.a} : std::vector<int>{p.a, p.b}; };
  const std::vector<double> d1 = geodesics.distance(sourcesOf(symmetry.front()));
  const std::vector<double> d2 = geodesics.distance(sourcesOf(symmetry.back()));
  std::vector<double> u(d1.size()), uLine;
  for (size_t i = 0; i < u.size(); ++i) u[i] = d1[i] - d2[i];
  for (const SurfacePoint& p : symmetry) uLine.push_back(valueOf(p, u));
  const ArcLength arc(positionsOf(symmetry, pos));
  const Polyline3 normals = positionsOf(symmetry, vertexNormals(region.mesh));

  for (size_t k : order) {
    const size_t j = kept[k];
    const double s = ribAt[k];
    const Eigen::Vector3d p = arc.at(arc.points, s);
    const double u0 = arc.at(uLine, s);
    std::vector<double> f(u.size());
    for (size_t i = 0; i < f.size(); ++i) f[i] = u[i] - u0;
    const std::vector<LevelSetChain> chains = levelSetPolylines(region.mesh, f);
    const LevelSetChain* best = nullptr;
    double bestDistance = 0;
    for (const LevelSetChain& c : chains) {
      if (c.closed) continue;
      double nearest = std::numeric_limits<double>::infinity();
      for (const SurfacePoint& q : c.points) nearest = std::min(nearest, (positionOf(q, pos) - p).norm());
      if (!best || nearest < bestDistance) best = &c, bestDistance = nearest;
    }
    if (!best) continue;
    GyralRibLine rib;
    rib.line = best->points;
    // Left of the line of symmetry seen from outside: n x tangent.
    const Eigen::Vector3d tangent = arc.at(arc.points, std::min(arc.length(), s + step)) -
                                    arc.at(arc.points, std::max(0.0, s - step));
    const Eigen::Vector3d left = arc.at(normals, s).cross(tangent);
    if ((positionOf(rib.line.front(), pos) - p).dot(left) < (positionOf(rib.line.back(), pos) - p).dot(left))
      std::reverse(rib.line.begin(), rib.line.end());
    rib.bendDeg = std::abs(th[j]);
    rib.atMm = s;
    rib.at = p;
    ribs.push_back(std::move(rib));
  }
  return ribs;
}

Result<GyralLines> gyralLines(const TriangleMesh& mesh, const MeshAdjacency& adjacency, const std::vector<int>& labels,
                              int gyrus, const std::vector<double>& depth, const GyralLinesOptions& options) {
  Result<GyralRegion> region = gyralRegion(mesh, adjacency, labels, gyrus);
  if (!region) return Result<GyralLines>::failFrom(region);
  Result<HeatGeodesics> geodesics = HeatGeodesics::build(region->mesh, options.heat);
  if (!geodesics) return Result<GyralLines>::fail("gyrus " + std::to_string(gyrus) + ": " + geodesics.message());
  Result<GyralSymmetry> symmetry = gyralLineOfSymmetry(*region, *geodesics, options);
  if (!symmetry) return Result<GyralLines>::fail("gyrus " + std::to_string(gyrus) + ": " + symmetry.message());
  // The gyrus across the border at each end of the line (0: the non-neocortex), by a vote of the labels
  // within two rings of the end's vertex.
  auto acrossEnd = [&](const SurfacePoint& p) {
    std::map<int, int> votes;
    std::vector<int> ring{region->toGlobal[p.a]}, seen = ring;
    for (int step = 0; step < 2; ++step) {
      std::vector<int> next;
      for (int v : ring)
        for (const int* w = adjacency.neighboursBegin(v); w != adjacency.neighboursEnd(v); ++w) {
          if (std::find(seen.begin(), seen.end(), *w) != seen.end()) continue;
          seen.push_back(*w);
          next.push_back(*w);
          if (labels[*w] != gyrus) ++votes[labels[*w]];
        }
      ring = std::move(next);
    }
    int best = -1, count = 0;
    for (const auto& [label, n] : votes)
      if (n > count) best = label, count = n;
    return best;
  };
  GyralLines out;
  out.widthMm = symmetry->widthMm;
  out.lengthMm = symmetry->lengthMm;
  out.regionVertices = static_cast<int>(region->toGlobal.size());
  out.holeCount = region->holeCount;
  out.islandVertices = region->islandVertices;
  if (!symmetry->line.empty()) {
    const int first = acrossEnd(symmetry->line.front()), last = acrossEnd(symmetry->line.back());
    // A dome (a polar cap): the line would run from one neighbour back to the same one, a diameter of a
    // gyrus whose crest is a point.  Its ends would be T-nodes on that neighbour's border, which the
    // macro-element layout can only split about a centre into long twisted elements.
    out.dome = first > 0 && first == last;
    if (out.dome) return out;
  }
  std::optional<GyralRegion> coarse;
  if (options.ribSmoothingWidths > 0 && symmetry->widthMm > 0) {
    Result<GyralRegion> c = membraneCopy(*region, options.ribSmoothingWidths * symmetry->widthMm);
    if (!c) return Result<GyralLines>::fail("gyrus " + std::to_string(gyrus) + ": " + c.message());
    coarse.emplace(std::move(*c));
  }
  Result<std::vector<GyralRibLine>> ribs =
      gyralRibs(*region, *geodesics, symmetry->line, options, coarse ? &*coarse : nullptr, symmetry->widthMm);
  if (!ribs) return Result<GyralLines>::fail("gyrus " + std::to_string(gyrus) + ": " + ribs.message());
  for (const SurfacePoint& p : symmetry->line) out.symmetry.push_back(toGlobal(p, region->toGlobal));
  for (GyralRibLine& rib : *ribs) {
    for (SurfacePoint& p : rib.line) p = toGlobal(p, region->toGlobal);
    out.ribs.push_back(std::move(rib));
  }
  out.endsRefined = symmetry->endsRefined;
  out.farthestPair = {region->toGlobal[symmetry->farthestPair[0]], region->toGlobal[symmetry->farthestPair[1]]};
  return out;
}

}  // namespace bf
