// Face-raster overlap correspondence (see contour_correspondence.h).
#include "contours/contour_correspondence.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace bf {
namespace {

struct Raster {
  double u0 = 0, v0 = 0, step = 1;
  int nx = 0, ny = 0;
};

// Face index (contour whose face covers the pixel centre) or -1 outside all.
std::vector<int> rasterizeFaces(const Section& section, const Raster& r) {
  std::vector<int> face(static_cast<size_t>(r.nx) * r.ny, -1);
  // Crossings per row: for each edge, the rows whose centre line it crosses
  // (half-open in v so that a vertex on a row line counts once).
  std::vector<std::vector<std::pair<double, int>>> rows(r.ny);
  for (int c = 0; c < static_cast<int>(section.contours.size()); ++c) {
    const Contour& poly = section.contours[c];
    const size_t n = poly.size();
    for (size_t e = 0; e < n; ++e) {
      const Eigen::Vector2d& a = poly[e];
      const Eigen::Vector2d& b = poly[(e + 1) % n];
      const double lo = std::min(a.y(), b.y()), hi = std::max(a.y(), b.y());
      // Rows j with centre v_j = v0 + (j+0.5) step in [lo, hi).
      int j0 = static_cast<int>(std::ceil((lo - r.v0) / r.step - 0.5));
      int j1 = static_cast<int>(std::ceil((hi - r.v0) / r.step - 0.5)) - 1;
      j0 = std::max(j0, 0);
      j1 = std::min(j1, r.ny - 1);
      for (int j = j0; j <= j1; ++j) {
        const double v = r.v0 + (j + 0.5) * r.step;
        if (!(v >= lo && v < hi)) continue;
        const double t = (v - a.y()) / (b.y() - a.y());
        rows[j].emplace_back(a.x() + t * (b.x() - a.x()), c);
      }
    }
  }
  std::vector<char> inside(section.contours.size(), 0);
  for (int j = 0; j < r.ny; ++j) {
    auto& xs = rows[j];
    std::sort(xs.begin(), xs.end());
    int current = -1;
    for (size_t q = 0; q < xs.size(); ++q) {
      const int c = xs[q].second;
      inside[c] = !inside[c];
      // Entering contour c puts us on its face; leaving it, back on its parent's.
      current = inside[c] ? c : (c < static_cast<int>(section.parent.size()) ? section.parent[c] : -1);
      if (current < 0 || q + 1 >= xs.size()) continue;
      int i0 = static_cast<int>(std::ceil((xs[q].first - r.u0) / r.step - 0.5));
      int i1 = static_cast<int>(std::ceil((xs[q + 1].first - r.u0) / r.step - 0.5)) - 1;
      i0 = std::max(i0, 0);
      i1 = std::min(i1, r.nx - 1);
      for (int i = i0; i <= i1; ++i) face[static_cast<size_t>(j) * r.nx + i] = current;
    }
    std::fill(inside.begin(), inside.end(), 0);
  }
  return face;
}

}  // namespace

std::vector<ContourLink> linkAdjacentSections(const std::vector<Section>& sections, double rasterStep) {
  std::vector<ContourLink> links;
  if (sections.size() < 2) return links;
  double u0 = std::numeric_limits<double>::infinity(), v0 = u0, u1 = -u0, v1 = -u0;
  for (const Section& s : sections)
    for (const Contour& c : s.contours)
      for (const auto& p : c) {
        u0 = std::min(u0, p.x()), v0 = std::min(v0, p.y());
        u1 = std::max(u1, p.x()), v1 = std::max(v1, p.y());
      }
  if (!(u1 >= u0)) return links;
  constexpr double kMaxPixels = 4e6;
  Raster r;
  r.step = rasterStep > 0 ? rasterStep : 1.0;
  if ((u1 - u0) / r.step * (v1 - v0) / r.step > kMaxPixels) r.step = std::sqrt((u1 - u0) * (v1 - v0) / kMaxPixels);
  r.u0 = u0 - r.step, r.v0 = v0 - r.step;
  r.nx = static_cast<int>(std::ceil((u1 - r.u0) / r.step)) + 2;
  r.ny = static_cast<int>(std::ceil((v1 - r.v0) / r.step)) + 2;

  std::vector<int> below = rasterizeFaces(sections[0], r);
  for (size_t k = 0; k + 1 < sections.size(); ++k) {
    std::vector<int> above = rasterizeFaces(sections[k + 1], r);
    const Section& a = sections[k];
    const Section& b = sections[k + 1];
    const size_t na = a.contours.size(), nb = b.contours.size();
    std::vector<char> linked(na * nb, 0);
    for (size_t p = 0; p < below.size(); ++p) {
      const int fa = below[p], fb = above[p];
      if (fa < 0 || fb < 0) continue;
      const int da = fa < static_cast<int>(a.depth.size()) ? a.depth[fa] : 0;
      const int db = fb < static_cast<int>(b.depth.size()) ? b.depth[fb] : 0;
      if ((da - db) % 2 == 0) linked[static_cast<size_t>(fa) * nb + fb] = 1;
    }
    for (size_t i = 0; i < na; ++i)
      for (size_t j = 0; j < nb; ++j)
        if (linked[i * nb + j]) links.push_back({static_cast<int>(k), static_cast<int>(i), static_cast<int>(j)});
    below = std::move(above);
  }
  return links;
}

}  // namespace bf
