// Robust planar predicates and the grid-accelerated edge conflict search
// (see polygon_geometry.h for the methods cited).
#include "contours/polygon_geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace bf {
namespace {

// Error-free transformations (Shewchuk 1997, §2): a + b = x + y and a * b = x + y exactly.
inline void twoSum(double a, double b, double& x, double& y) {
  x = a + b;
  double bv = x - a;
  double av = x - bv;
  y = (a - av) + (b - bv);
}
inline void twoProduct(double a, double b, double& x, double& y) {
  x = a * b;
  y = std::fma(a, b, -x);
}

// Sign of the exact sum of `n` doubles, by growing a nonoverlapping expansion
// (Shewchuk's Grow-Expansion with zero elimination); the largest component
// of the expansion carries the sign of the sum.
int exactSignOfSum(const double* terms, int n) {
  double e[32];
  int len = 0;
  for (int t = 0; t < n; ++t) {
    double q = terms[t];
    int out = 0;
    for (int i = 0; i < len; ++i) {
      double x, y;
      twoSum(q, e[i], x, y);
      q = x;
      if (y != 0.0) e[out++] = y;
    }
    if (q != 0.0) e[out++] = q;
    len = out;
  }
  if (len == 0) return 0;
  return e[len - 1] > 0 ? 1 : -1;
}

int orient2dExact(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  // (b-a)x(c-a) expanded into six products so that no rounded difference enters.
  double t[12];
  twoProduct(b.x(), c.y(), t[0], t[1]);
  twoProduct(-b.x(), a.y(), t[2], t[3]);
  twoProduct(-a.x(), c.y(), t[4], t[5]);
  twoProduct(-b.y(), c.x(), t[6], t[7]);
  twoProduct(b.y(), a.x(), t[8], t[9]);
  twoProduct(a.y(), c.x(), t[10], t[11]);
  return exactSignOfSum(t, 12);
}

inline bool onSegmentCollinear(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& p) {
  return std::min(a.x(), b.x()) <= p.x() && p.x() <= std::max(a.x(), b.x()) && std::min(a.y(), b.y()) <= p.y() &&
         p.y() <= std::max(a.y(), b.y());
}

double pointSegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  Eigen::Vector2d ab = b - a;
  double len2 = ab.squaredNorm();
  double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

}  // namespace

int orient2d(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  // Shewchuk's stage-A filter: the rounded determinant has the right sign
  // whenever it exceeds this bound relative to the magnitude of its terms.
  constexpr double kEpsilon = std::numeric_limits<double>::epsilon() * 0.5;
  constexpr double kCcwErrBoundA = (3.0 + 16.0 * kEpsilon) * kEpsilon;
  double detLeft = (a.x() - c.x()) * (b.y() - c.y());
  double detRight = (a.y() - c.y()) * (b.x() - c.x());
  double det = detLeft - detRight;
  double detSum;
  if (detLeft > 0) {
    if (detRight <= 0) return det > 0 ? 1 : (det < 0 ? -1 : 0);
    detSum = detLeft + detRight;
  } else if (detLeft < 0) {
    if (detRight >= 0) return det > 0 ? 1 : (det < 0 ? -1 : 0);
    detSum = -detLeft - detRight;
  } else {
    return orient2dExact(a, b, c);
  }
  double bound = kCcwErrBoundA * detSum;
  if (det >= bound && det > 0) return 1;
  if (-det >= bound && det < 0) return -1;
  return orient2dExact(a, b, c);
}

double signedArea(const Contour& polygon) {
  const size_t n = polygon.size();
  if (n < 3) return 0.0;
  // Relative to the first point, which keeps the sum well conditioned far from the origin.
  const Eigen::Vector2d& o = polygon[0];
  double twice = 0.0;
  for (size_t i = 1; i + 1 < n; ++i) {
    Eigen::Vector2d p = polygon[i] - o, q = polygon[i + 1] - o;
    twice += p.x() * q.y() - p.y() * q.x();
  }
  return 0.5 * twice;
}

double perimeter(const Contour& polygon) {
  double length = 0.0;
  for (size_t i = 0, n = polygon.size(); i < n; ++i) length += (polygon[(i + 1) % n] - polygon[i]).norm();
  return length;
}

bool pointInPolygon(const Eigen::Vector2d& p, const Contour& polygon) {
  bool inside = false;
  const size_t n = polygon.size();
  for (size_t i = 0, j = n - 1; i < n; j = i++) {
    const Eigen::Vector2d& a = polygon[j];
    const Eigen::Vector2d& b = polygon[i];
    if ((a.y() > p.y()) != (b.y() > p.y())) {
      // The edge straddles the horizontal line through p; it crosses the ray
      // to +x when p is on the left of the upward-directed edge.
      int o = a.y() < b.y() ? orient2d(a, b, p) : orient2d(b, a, p);
      if (o > 0) inside = !inside;
    }
  }
  return inside;
}

bool segmentsIntersect(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                       const Eigen::Vector2d& d, bool* proper) {
  if (proper) *proper = false;
  // Cheap rejection first: disjoint bounding boxes.
  if (std::max(a.x(), b.x()) < std::min(c.x(), d.x()) || std::max(c.x(), d.x()) < std::min(a.x(), b.x()) ||
      std::max(a.y(), b.y()) < std::min(c.y(), d.y()) || std::max(c.y(), d.y()) < std::min(a.y(), b.y()))
    return false;
  int o1 = orient2d(a, b, c), o2 = orient2d(a, b, d);
  int o3 = orient2d(c, d, a), o4 = orient2d(c, d, b);
  if (o1 * o2 < 0 && o3 * o4 < 0) {
    if (proper) *proper = true;
    return true;
  }
  if (o1 == 0 && onSegmentCollinear(a, b, c)) return true;
  if (o2 == 0 && onSegmentCollinear(a, b, d)) return true;
  if (o3 == 0 && onSegmentCollinear(c, d, a)) return true;
  if (o4 == 0 && onSegmentCollinear(c, d, b)) return true;
  return false;
}

double segmentDistance(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                       const Eigen::Vector2d& d) {
  if (segmentsIntersect(a, b, c, d)) return 0.0;
  return std::min(std::min(pointSegmentDistance(a, c, d), pointSegmentDistance(b, c, d)),
                  std::min(pointSegmentDistance(c, a, b), pointSegmentDistance(d, a, b)));
}

std::vector<EdgeConflict> findEdgeConflicts(const std::vector<Contour>& contours,
                                            const ConflictSearchOptions& options) {
  std::vector<EdgeConflict> conflicts;
  struct Edge {
    int contour, index;
    double x0, y0, x1, y1;  // bounding box, grown by half the tolerance
    int cx0, cy0, cx1, cy1; // covered grid cells
  };
  const double tol = std::max(0.0, options.tolerance);
  const double grow = 0.5 * tol;
  std::vector<Edge> edges;
  size_t total = 0;
  for (const auto& c : contours) total += c.size();
  edges.reserve(total);
  double minX = std::numeric_limits<double>::infinity(), minY = minX, maxX = -minX, maxY = -minX;
  double lengthSum = 0.0;
  for (int ci = 0; ci < static_cast<int>(contours.size()); ++ci) {
    const Contour& c = contours[ci];
    const int n = static_cast<int>(c.size());
    if (n < 2) continue;
    for (int e = 0; e < n; ++e) {
      const Eigen::Vector2d& p = c[e];
      const Eigen::Vector2d& q = c[(e + 1) % n];
      Edge edge{ci, e, std::min(p.x(), q.x()) - grow, std::min(p.y(), q.y()) - grow,
                std::max(p.x(), q.x()) + grow, std::max(p.y(), q.y()) + grow, 0, 0, 0, 0};
      minX = std::min(minX, edge.x0);
      minY = std::min(minY, edge.y0);
      maxX = std::max(maxX, edge.x1);
      maxY = std::max(maxY, edge.y1);
      lengthSum += (q - p).norm();
      edges.push_back(edge);
    }
  }
  if (edges.size() < 2) return conflicts;

  // Cells about twice the mean edge length keep each edge in a few cells and
  // each cell to a few edges; the cell count is capped near the edge count.
  const double width = std::max(maxX - minX, 1e-300), height = std::max(maxY - minY, 1e-300);
  double cell = std::max(2.0 * lengthSum / edges.size(), tol);
  const double maxCells = 4.0 * edges.size() + 16.0;
  if (cell <= 0 || (width / cell + 1) * (height / cell + 1) > maxCells)
    cell = std::sqrt(width * height / maxCells) + std::max(width, height) / maxCells;
  const int nx = std::max(1, static_cast<int>(std::ceil(width / cell)));
  const int ny = std::max(1, static_cast<int>(std::ceil(height / cell)));
  auto cellX = [&](double x) { return std::clamp(static_cast<int>((x - minX) / cell), 0, nx - 1); };
  auto cellY = [&](double y) { return std::clamp(static_cast<int>((y - minY) / cell), 0, ny - 1); };
  std::vector<int> start(static_cast<size_t>(nx) * ny + 1, 0);
  for (auto& e : edges) {
    e.cx0 = cellX(e.x0), e.cx1 = cellX(e.x1), e.cy0 = cellY(e.y0), e.cy1 = cellY(e.y1);
    for (int y = e.cy0; y <= e.cy1; ++y)
      for (int x = e.cx0; x <= e.cx1; ++x) ++start[static_cast<size_t>(y) * nx + x + 1];
  }
  for (size_t i = 1; i < start.size(); ++i) start[i] += start[i - 1];
  std::vector<int> bucket(start.back());
  {
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (int i = 0; i < static_cast<int>(edges.size()); ++i) {
      const Edge& e = edges[i];
      for (int y = e.cy0; y <= e.cy1; ++y)
        for (int x = e.cx0; x <= e.cx1; ++x) bucket[fill[static_cast<size_t>(y) * nx + x]++] = i;
    }
  }

  auto exactOnly = [&](int ca, int cb) {
    return options.exactOnly && ca < static_cast<int>(options.exactOnly->size()) &&
           cb < static_cast<int>(options.exactOnly->size()) && (*options.exactOnly)[ca] && (*options.exactOnly)[cb];
  };
  // Returns true when the pair conflicts and fills `out`.
  auto test = [&](const Edge& ea, const Edge& eb, EdgeConflict& out) {
    const Edge& e1 = (ea.contour < eb.contour || (ea.contour == eb.contour && ea.index < eb.index)) ? ea : eb;
    const Edge& e2 = (&e1 == &ea) ? eb : ea;
    const Contour& c1 = contours[e1.contour];
    const Contour& c2 = contours[e2.contour];
    const int n1 = static_cast<int>(c1.size()), n2 = static_cast<int>(c2.size());
    const Eigen::Vector2d& a = c1[e1.index];
    const Eigen::Vector2d& b = c1[(e1.index + 1) % n1];
    const Eigen::Vector2d& c = c2[e2.index];
    const Eigen::Vector2d& d = c2[(e2.index + 1) % n2];
    out = EdgeConflict{e1.contour, e1.index, e2.contour, e2.index, false};
    if (e1.contour == e2.contour) {
      const int i = e1.index, j = e2.index;
      const bool nextTo = (j == i + 1) || (i == 0 && j == n1 - 1);
      if (nextTo) {
        // Edges sharing a vertex meet elsewhere only when they fold back onto each other.
        const Eigen::Vector2d& prev = (j == i + 1) ? a : c;
        const Eigen::Vector2d& shared = (j == i + 1) ? b : a;
        const Eigen::Vector2d& next = (j == i + 1) ? d : b;
        return orient2d(prev, shared, next) == 0 && (prev - shared).dot(next - shared) > 0;
      }
    }
    bool proper = false;
    if (segmentsIntersect(a, b, c, d, &proper)) {
      out.crossing = proper;
      return true;
    }
    if (tol > 0 && !exactOnly(e1.contour, e2.contour)) return segmentDistance(a, b, c, d) < tol;
    return false;
  };

  for (int y = 0; y < ny; ++y) {
    for (int x = 0; x < nx; ++x) {
      const size_t cellIndex = static_cast<size_t>(y) * nx + x;
      for (int s = start[cellIndex]; s < start[cellIndex + 1]; ++s) {
        const Edge& ea = edges[bucket[s]];
        for (int r = s + 1; r < start[cellIndex + 1]; ++r) {
          const Edge& eb = edges[bucket[r]];
          // Test each pair once: in the lowest cell both edges cover.
          if (std::max(ea.cx0, eb.cx0) != x || std::max(ea.cy0, eb.cy0) != y) continue;
          if (ea.x1 < eb.x0 || eb.x1 < ea.x0 || ea.y1 < eb.y0 || eb.y1 < ea.y0) continue;
          EdgeConflict conflict;
          if (test(ea, eb, conflict)) {
            conflicts.push_back(conflict);
            if (options.maxConflicts && conflicts.size() >= options.maxConflicts) return conflicts;
          }
        }
      }
    }
  }
  return conflicts;
}

}  // namespace bf
