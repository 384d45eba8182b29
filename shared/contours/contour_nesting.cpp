// Even-odd nesting and orientation normalization (see contour_nesting.h).
#include "contours/contour_nesting.h"

#include <algorithm>
#include <limits>

#include "contours/polygon_geometry.h"

namespace bf {
namespace {

struct Box {
  double x0, y0, x1, y1;
  bool contains(const Box& o) const { return x0 <= o.x0 && y0 <= o.y0 && o.x1 <= x1 && o.y1 <= y1; }
};

Box boxOf(const Contour& c) {
  Box b{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
        -std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (const auto& p : c) {
    b.x0 = std::min(b.x0, p.x());
    b.y0 = std::min(b.y0, p.y());
    b.x1 = std::max(b.x1, p.x());
    b.y1 = std::max(b.y1, p.y());
  }
  return b;
}

}  // namespace

void computeNesting(const std::vector<Contour>& contours, std::vector<int>& depth, std::vector<int>& parent) {
  const int n = static_cast<int>(contours.size());
  depth.assign(n, 0);
  parent.assign(n, -1);
  std::vector<Box> boxes(n);
  for (int i = 0; i < n; ++i) boxes[i] = boxOf(contours[i]);
  std::vector<std::vector<int>> containers(n);
  for (int i = 0; i < n; ++i) {
    if (contours[i].empty()) continue;
    for (int j = 0; j < n; ++j) {
      if (i == j || contours[j].size() < 3 || !boxes[j].contains(boxes[i])) continue;
      if (pointInPolygon(contours[i][0], contours[j])) containers[i].push_back(j);
    }
    depth[i] = static_cast<int>(containers[i].size());
  }
  // The enclosing contours of i form a chain; the innermost is the one
  // enclosed by all the others, i.e. the one of depth depth[i] - 1.
  for (int i = 0; i < n; ++i)
    for (int j : containers[i])
      if (depth[j] == depth[i] - 1) parent[i] = j;
}

void normalizeSection(Section& section) {
  computeNesting(section.contours, section.depth, section.parent);
  for (size_t i = 0; i < section.contours.size(); ++i) {
    Contour& c = section.contours[i];
    const bool wantCcw = section.depth[i] % 2 == 0;
    if ((signedArea(c) > 0) != wantCcw && c.size() > 1) std::reverse(c.begin() + 1, c.end());
  }
}

}  // namespace bf
