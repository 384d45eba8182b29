// Smoothing-spline contours with intersection/contact correction (see
// contour_smoothing.h for the method and the choice of S).
#include "contours/contour_smoothing.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "contours/contour_nesting.h"
#include "contours/polygon_geometry.h"
#include "splines/bspline_curve.h"
#include "splines/curve_fit.h"

namespace bf {
namespace {

// Halvings of S before falling back to interpolation, then to the raw polygon.
// 2^-8 of the default S allows an RMS deviation of ~0.01 h: below that a
// smoothing fit is practically an interpolation anyway.
constexpr int kHalvings = 8;
constexpr int kInterpolationLevel = kHalvings + 1;
constexpr int kRawLevel = kHalvings + 2;

}  // namespace

double smoothingFor(const Contour& raw, const SmoothingOptions& options) {
  const double sigma = options.relativeSmoothing * options.voxelSize;
  return static_cast<double>(raw.size()) * sigma * sigma;
}

Result<Contour> fitAndResample(const Contour& raw, double smoothing, const SmoothingOptions& options) {
  using R = Result<Contour>;
  const size_t m = raw.size();
  if (m < 3) return R::fail("contour has fewer than 3 points");
  std::vector<double> t(m + 1), values(2 * (m + 1));
  t[0] = 0.0;
  for (size_t i = 0; i <= m; ++i) {
    const Eigen::Vector2d& p = raw[i % m];
    if (i > 0) t[i] = t[i - 1] + (p - raw[i - 1]).norm();
    values[2 * i] = p.x();
    values[2 * i + 1] = p.y();
  }
  CurveFitOptions fitOptions;
  fitOptions.degree = 3;
  fitOptions.periodic = true;
  fitOptions.smoothing = std::max(0.0, smoothing);
  auto fit = fitCurve(t, values, 2, {}, fitOptions);
  if (!fit) return R::failFrom(fit);
  const BSplineCurve& curve = *fit;

  // Arc length by a dense polyline: with 8 samples per data point the chord
  // error is far below the output spacing.
  const double begin = curve.domainBegin(), end = curve.domainEnd();
  const size_t dense = std::max<size_t>(64, 8 * m);
  std::vector<double> param(dense + 1), cumulative(dense + 1, 0.0);
  Eigen::Vector2d previous;
  for (size_t k = 0; k <= dense; ++k) {
    param[k] = begin + (end - begin) * static_cast<double>(k) / dense;
    Eigen::VectorXd p = evaluateCurve(curve, param[k]);
    Eigen::Vector2d q(p[0], p[1]);
    if (!q.allFinite()) return R::fail("spline evaluation is not finite");
    if (k > 0) cumulative[k] = cumulative[k - 1] + (q - previous).norm();
    previous = q;
  }
  const double length = cumulative[dense];
  if (!(length > 0)) return R::fail("fitted spline has zero length");
  const int count = std::max(options.minPoints, static_cast<int>(std::lround(length / options.pointSpacing)));
  Contour out;
  out.reserve(count);
  size_t k = 0;
  for (int j = 0; j < count; ++j) {
    const double target = length * j / count;
    while (k + 1 < dense && cumulative[k + 1] <= target) ++k;
    const double span = cumulative[k + 1] - cumulative[k];
    const double frac = span > 0 ? (target - cumulative[k]) / span : 0.0;
    Eigen::VectorXd p = evaluateCurve(curve, param[k] + frac * (param[k + 1] - param[k]));
    out.emplace_back(p[0], p[1]);
  }
  return out;
}

std::vector<Contour> smoothSectionContours(const std::vector<Contour>& raw, const SmoothingOptions& options,
                                           SmoothingStats* stats) {
  const int n = static_cast<int>(raw.size());
  SmoothingStats local;
  local.contours = n;
  std::vector<int> level(n, 0);
  std::vector<double> baseS(n);
  std::vector<Contour> out(n);
  std::vector<bool> isRaw(n, false);
  std::vector<double> rawArea(n);
  std::vector<int> rawDepth, rawParent;
  computeNesting(raw, rawDepth, rawParent);
  for (int i = 0; i < n; ++i) {
    baseS[i] = smoothingFor(raw[i], options);
    rawArea[i] = signedArea(raw[i]);
  }

  auto build = [&](int i) {
    if (level[i] < kRawLevel) {
      const double s = level[i] >= kInterpolationLevel ? 0.0 : std::ldexp(baseS[i], -level[i]);
      auto fit = fitAndResample(raw[i], s, options);
      if (fit) {
        out[i] = std::move(*fit);
        isRaw[i] = false;
        return;
      }
      ++local.fitFailures;
      level[i] = kRawLevel;
    }
    out[i] = raw[i];
    isRaw[i] = true;
  };
  for (int i = 0; i < n; ++i) build(i);

  ConflictSearchOptions search;
  search.tolerance = kContactToleranceCells * options.sampleSpacing;
  search.maxConflicts = 0;
  search.exactOnly = &isRaw;
  for (;;) {
    std::set<int> bad;
    for (const EdgeConflict& c : findEdgeConflicts(out, search)) {
      bad.insert(c.contourA);
      bad.insert(c.contourB);
    }
    // Smoothing must not change which side of its neighbours a contour is on,
    // nor flip or collapse it.
    std::vector<int> depth, parent;
    computeNesting(out, depth, parent);
    for (int i = 0; i < n; ++i) {
      if (parent[i] != rawParent[i]) {
        bad.insert(i);
        if (parent[i] >= 0) bad.insert(parent[i]);
        if (rawParent[i] >= 0) bad.insert(rawParent[i]);
      }
      const double area = signedArea(out[i]);
      if ((area > 0) != (rawArea[i] > 0) || std::abs(area) < 0.25 * std::abs(rawArea[i])) bad.insert(i);
    }
    bool changed = false;
    for (int i : bad) {
      if (isRaw[i]) continue;
      ++level[i];
      ++local.refits;
      build(i);
      changed = true;
    }
    if (!changed) break;
  }
  for (int i = 0; i < n; ++i) local.rawFallbacks += isRaw[i] ? 1 : 0;
  if (stats) {
    stats->contours += local.contours;
    stats->refits += local.refits;
    stats->rawFallbacks += local.rawFallbacks;
    stats->fitFailures += local.fitFailures;
  }
  return out;
}

}  // namespace bf
