// TriangleBvh (surfaces/triangle_bvh.h).  Closest point on a triangle by
// Ericson's Voronoi-region walk ("Real-Time Collision Detection" 5.1.5);
// segment-triangle by Moller and Trumbore 1997 against boxes by the slab test
// (Kay and Kajiya 1986); traversal nearer child first with an explicit stack,
// so a query costs O(log #T) for points near the surface.
#include "surfaces/triangle_bvh.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>

#include "core/parallel.h"

namespace bf {
namespace {

constexpr int kLeafSize = 4;
constexpr int kStackSize = 128;  // the median split keeps the depth near log2(#T / kLeafSize)
constexpr double kPi = 3.14159265358979323846;

double boxDistanceSquared(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, const Eigen::Vector3d& p) {
  double d = 0;
  for (int a = 0; a < 3; ++a) {
    const double e = std::max({lo[a] - p[a], 0.0, p[a] - hi[a]});
    d += e * e;
  }
  return d;
}

// Ericson 5.1.5: the closest point of triangle (a, a + ab, a + ac) to p, with its barycentric coordinates.
Eigen::Vector3d closestOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& ab,
                                  const Eigen::Vector3d& ac, Eigen::Vector3d& bary) {
  const Eigen::Vector3d ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) {
    bary = {1, 0, 0};
    return a;
  }
  const Eigen::Vector3d bp = ap - ab;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) {
    bary = {0, 1, 0};
    return a + ab;
  }
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double v = d1 / (d1 - d3);
    bary = {1 - v, v, 0};
    return a + v * ab;
  }
  const Eigen::Vector3d cp = ap - ac;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) {
    bary = {0, 0, 1};
    return a + ac;
  }
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double w = d2 / (d2 - d6);
    bary = {1 - w, 0, w};
    return a + w * ac;
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    bary = {0, 1 - w, w};
    return a + ab + w * (ac - ab);
  }
  const double denom = va + vb + vc;
  if (!(denom > 0)) {  // a degenerate triangle that none of the regions above claimed: its vertex a will do
    bary = {1, 0, 0};
    return a;
  }
  const double v = vb / denom, w = vc / denom;
  bary = {1 - v - w, v, w};
  return a + v * ab + w * ac;
}

// The segment's parameter interval inside the box, clipped to [0, tMax]; false when empty.
bool slab(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, const Eigen::Vector3d& a, const Eigen::Vector3d& inv,
          double tMax, double& tEnter) {
  double t0 = 0, t1 = tMax;
  for (int k = 0; k < 3; ++k) {
    double tn = (lo[k] - a[k]) * inv[k], tf = (hi[k] - a[k]) * inv[k];
    if (tn > tf) std::swap(tn, tf);
    // NaN (0 * inf: the segment runs in the slab's plane) must not shrink the interval.
    if (tn > t0) t0 = tn;
    if (tf < t1) t1 = tf;
    if (t0 > t1) return false;
  }
  tEnter = t0;
  return true;
}

// Solid angle of triangle (a, b, c) seen from the origin, signed positive when it is counter-clockwise seen
// from the origin's far side (the origin inside an outward-oriented mesh); van Oosterom and Strackee 1983.
double solidAngle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const double la = a.norm(), lb = b.norm(), lc = c.norm();
  const double num = a.dot(b.cross(c));
  const double den = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
  return 2 * std::atan2(num, den);
}

// Do two axis-aligned boxes overlap (touching counts)?
bool boxesMeet(const Eigen::Vector3d& lo1, const Eigen::Vector3d& hi1, const Eigen::Vector3d& lo2,
               const Eigen::Vector3d& hi2) {
  return lo1.x() <= hi2.x() && lo2.x() <= hi1.x() && lo1.y() <= hi2.y() && lo2.y() <= hi1.y() && lo1.z() <= hi2.z() &&
         lo2.z() <= hi1.z();
}

// Moller and Trumbore 1997: does segment a + t d, t in [0, 1], meet the triangle (inclusive bounds, so that a
// segment through an edge meets both triangles; one in the triangle's plane does not), and at which t.
template <class Tri>
bool segmentMeets(const Tri& tri, const Eigen::Vector3d& a, const Eigen::Vector3d& d, double& t) {
  const Eigen::Vector3d pv = d.cross(tri.ac);
  const double det = tri.ab.dot(pv);
  if (det == 0) return false;
  const double invDet = 1 / det;
  const Eigen::Vector3d tv = a - tri.a;
  const double u = tv.dot(pv) * invDet;
  if (u < 0 || u > 1) return false;
  const Eigen::Vector3d qv = tv.cross(tri.ab);
  const double v = d.dot(qv) * invDet;
  if (v < 0 || u + v > 1) return false;
  t = tri.ac.dot(qv) * invDet;
  return t >= 0 && t <= 1;
}

}  // namespace

TriangleBvh::TriangleBvh(const TriangleMesh& mesh) : mesh_(mesh) {
  const int n = static_cast<int>(mesh.triangles.size());
  order_.resize(n);
  std::vector<Eigen::Vector3d> centroid(n);
  for (int t = 0; t < n; ++t) {
    order_[t] = t;
    const auto& tri = mesh.triangles[t];
    centroid[t] = (mesh.vertices[tri[0]] + mesh.vertices[tri[1]] + mesh.vertices[tri[2]]) / 3;
  }
  if (n == 0) return;
  nodes_.reserve(2 * (n / kLeafSize + 1));
  nodes_.push_back({});
  nodes_[0].first = 0;
  nodes_[0].count = n;
  // Top-down: a node holds its range while pending; splitting turns it inner (count 0) with two new children.
  std::vector<int> pending = {0};
  while (!pending.empty()) {
    const int id = pending.back();
    pending.pop_back();
    const int first = nodes_[id].first, count = nodes_[id].count;
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    Eigen::Vector3d clo = lo, chi = hi;
    for (int i = first; i < first + count; ++i) {
      for (int k : mesh.triangles[order_[i]]) {
        lo = lo.cwiseMin(mesh.vertices[k]);
        hi = hi.cwiseMax(mesh.vertices[k]);
      }
      clo = clo.cwiseMin(centroid[order_[i]]);
      chi = chi.cwiseMax(centroid[order_[i]]);
    }
    nodes_[id].lo = lo;
    nodes_[id].hi = hi;
    if (count <= kLeafSize) continue;
    int axis = 0;
    (chi - clo).maxCoeff(&axis);
    const int mid = first + count / 2;
    std::nth_element(order_.begin() + first, order_.begin() + mid, order_.begin() + first + count,
                     [&](int x, int y) { return centroid[x][axis] < centroid[y][axis]; });
    const int left = static_cast<int>(nodes_.size());
    nodes_.push_back({});
    nodes_.push_back({});
    nodes_[left].first = first;
    nodes_[left].count = mid - first;
    nodes_[left + 1].first = mid;
    nodes_[left + 1].count = first + count - mid;
    nodes_[id].first = left;
    nodes_[id].count = 0;
    pending.push_back(left + 1);
    pending.push_back(left);
  }
  tris_.resize(n);
  for (int i = 0; i < n; ++i) {
    const auto& tri = mesh.triangles[order_[i]];
    const Eigen::Vector3d& a = mesh.vertices[tri[0]];
    tris_[i] = {a, mesh.vertices[tri[1]] - a, mesh.vertices[tri[2]] - a};
  }
}

TriangleBvh::~TriangleBvh() = default;

void TriangleBvh::refit() {
  parallelFor(tris_.size(), [&](size_t i) {
    const auto& tri = mesh_.triangles[order_[i]];
    const Eigen::Vector3d& a = mesh_.vertices[tri[0]];
    tris_[i] = {a, mesh_.vertices[tri[1]] - a, mesh_.vertices[tri[2]] - a};
  });
  // The leaves at once, then the inner nodes: children come after their parent (top-down build), so a reverse
  // sweep sees them first.
  parallelFor(nodes_.size(), [&](size_t id) {
    Node& node = nodes_[id];
    if (node.count == 0) return;
    node.lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
    node.hi = -node.lo;
    for (int i = node.first; i < node.first + node.count; ++i) {
      const Tri& t = tris_[i];
      for (const Eigen::Vector3d& v : {t.a, Eigen::Vector3d(t.a + t.ab), Eigen::Vector3d(t.a + t.ac)}) {
        node.lo = node.lo.cwiseMin(v);
        node.hi = node.hi.cwiseMax(v);
      }
    }
  });
  for (int id = static_cast<int>(nodes_.size()) - 1; id >= 0; --id) {
    Node& node = nodes_[id];
    if (node.count > 0) continue;
    node.lo = nodes_[node.first].lo.cwiseMin(nodes_[node.first + 1].lo);
    node.hi = nodes_[node.first].hi.cwiseMax(nodes_[node.first + 1].hi);
  }
  expansionsBuilt_.store(false, std::memory_order_release);
}

ClosestPoint TriangleBvh::closestPoint(const Eigen::Vector3d& p, double maxDistance) const {
  ClosestPoint best;
  if (nodes_.empty()) return best;
  double bestD2 = maxDistance < 1e150 ? maxDistance * maxDistance : std::numeric_limits<double>::infinity();
  int bestI = -1;
  Eigen::Vector3d bestPoint = Eigen::Vector3d::Zero(), bestBary = Eigen::Vector3d::Zero();
  std::pair<int, double> stack[kStackSize];
  int top = 0;
  stack[top++] = {0, boxDistanceSquared(nodes_[0].lo, nodes_[0].hi, p)};
  while (top > 0) {
    const auto [id, d2] = stack[--top];
    if (d2 >= bestD2) continue;
    const Node& node = nodes_[id];
    if (node.count > 0) {
      for (int i = node.first; i < node.first + node.count; ++i) {
        Eigen::Vector3d bary;
        const Eigen::Vector3d q = closestOnTriangle(p, tris_[i].a, tris_[i].ab, tris_[i].ac, bary);
        const double e2 = (q - p).squaredNorm();
        if (e2 < bestD2) {
          bestD2 = e2;
          bestI = i;
          bestPoint = q;
          bestBary = bary;
        }
      }
      continue;
    }
    const int l = node.first, r = node.first + 1;
    const double dl = boxDistanceSquared(nodes_[l].lo, nodes_[l].hi, p);
    const double dr = boxDistanceSquared(nodes_[r].lo, nodes_[r].hi, p);
    // Nearer child on top so it is searched first and prunes the other.
    if (dl <= dr) {
      if (dr < bestD2) stack[top++] = {r, dr};
      if (dl < bestD2) stack[top++] = {l, dl};
    } else {
      if (dl < bestD2) stack[top++] = {l, dl};
      if (dr < bestD2) stack[top++] = {r, dr};
    }
  }
  if (bestI < 0) return best;
  best.point = bestPoint;
  best.triangle = order_[bestI];
  best.distance = std::sqrt(bestD2);
  best.barycentric = bestBary;
  return best;
}

SegmentHit TriangleBvh::firstHit(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                 const std::vector<int>& skip) const {
  SegmentHit best;
  if (nodes_.empty()) return best;
  const Eigen::Vector3d d = b - a;
  const Eigen::Vector3d inv(1 / d.x(), 1 / d.y(), 1 / d.z());
  // The segment's own box rejects most nodes before the slab test (a column's chord is far shorter than a node).
  const Eigen::Vector3d lo = a.cwiseMin(b), hi = a.cwiseMax(b);
  double bestT = 1;
  int bestI = -1;
  std::pair<int, double> stack[kStackSize];
  int top = 0;
  double t0;
  if (!slab(nodes_[0].lo, nodes_[0].hi, a, inv, bestT, t0)) return best;
  stack[top++] = {0, t0};
  while (top > 0) {
    const auto [id, tEnter] = stack[--top];
    if (tEnter > bestT) continue;
    const Node& node = nodes_[id];
    if (node.count > 0) {
      for (int i = node.first; i < node.first + node.count; ++i) {
        double t;
        if (!segmentMeets(tris_[i], a, d, t) || t > bestT) continue;
        if (t == bestT && bestI >= 0 && order_[i] > order_[bestI]) continue;  // ties: the lower id, for determinism
        if (!skip.empty() && std::find(skip.begin(), skip.end(), order_[i]) != skip.end()) continue;
        bestT = t;
        bestI = i;
      }
      continue;
    }
    const int l = node.first, r = node.first + 1;
    double tl, tr;
    const bool hl = boxesMeet(nodes_[l].lo, nodes_[l].hi, lo, hi) && slab(nodes_[l].lo, nodes_[l].hi, a, inv, bestT, tl);
    const bool hr = boxesMeet(nodes_[r].lo, nodes_[r].hi, lo, hi) && slab(nodes_[r].lo, nodes_[r].hi, a, inv, bestT, tr);
    if (hl && hr) {
      if (tl <= tr) {
        stack[top++] = {r, tr};
        stack[top++] = {l, tl};
      } else {
        stack[top++] = {l, tl};
        stack[top++] = {r, tr};
      }
    } else if (hl) {
      stack[top++] = {l, tl};
    } else if (hr) {
      stack[top++] = {r, tr};
    }
  }
  if (bestI < 0) return best;
  best.t = bestT;
  best.triangle = order_[bestI];
  return best;
}

void TriangleBvh::buildExpansions() const {
  expansions_.resize(nodes_.size());
  std::vector<double> area(nodes_.size(), 0);
  // Children come after their parent (top-down build), so a reverse sweep sees children first.
  for (int id = static_cast<int>(nodes_.size()) - 1; id >= 0; --id) {
    const Node& node = nodes_[id];
    Expansion& e = expansions_[id];
    if (node.count > 0) {
      Eigen::Vector3d c = Eigen::Vector3d::Zero(), n = Eigen::Vector3d::Zero();
      double total = 0;
      for (int i = node.first; i < node.first + node.count; ++i) {
        const Tri& t = tris_[i];
        const Eigen::Vector3d an = 0.5 * t.ab.cross(t.ac);
        const double ar = an.norm();
        n += an;
        c += ar * (t.a + (t.ab + t.ac) / 3);
        total += ar;
      }
      e.center = total > 0 ? Eigen::Vector3d(c / total) : Eigen::Vector3d(tris_[node.first].a);
      e.areaNormal = n;
      e.firstMoment.setZero();
      e.radius = 0;
      for (int i = node.first; i < node.first + node.count; ++i) {
        const Tri& t = tris_[i];
        const Eigen::Vector3d an = 0.5 * t.ab.cross(t.ac);
        e.firstMoment += an * (t.a + (t.ab + t.ac) / 3 - e.center).transpose();
        for (const Eigen::Vector3d& v : {t.a, Eigen::Vector3d(t.a + t.ab), Eigen::Vector3d(t.a + t.ac)})
          e.radius = std::max(e.radius, (v - e.center).norm());
      }
      area[id] = total;
      continue;
    }
    const int l = node.first, r = node.first + 1;
    const Expansion &el = expansions_[l], &er = expansions_[r];
    const double total = area[l] + area[r];
    e.center = total > 0 ? Eigen::Vector3d((area[l] * el.center + area[r] * er.center) / total)
                         : Eigen::Vector3d(0.5 * (el.center + er.center));
    e.areaNormal = el.areaNormal + er.areaNormal;
    // Moments shift like a parallel-axis theorem: sum a_i n_i (c_i - center)^T over both children.
    e.firstMoment = el.firstMoment + el.areaNormal * (el.center - e.center).transpose() + er.firstMoment +
                    er.areaNormal * (er.center - e.center).transpose();
    e.radius = std::max((el.center - e.center).norm() + el.radius, (er.center - e.center).norm() + er.radius);
    area[id] = total;
  }
}

double TriangleBvh::windingNumber(const Eigen::Vector3d& p) const {
  if (nodes_.empty()) return 0;
  if (!expansionsBuilt_.load(std::memory_order_acquire)) {
    std::lock_guard<std::mutex> guard(expansionsLock_);
    if (!expansionsBuilt_.load(std::memory_order_relaxed)) {
      buildExpansions();
      expansionsBuilt_.store(true, std::memory_order_release);
    }
  }
  constexpr double kBeta = 2;  // Barill et al.'s accuracy parameter: expand nodes farther than beta radii
  double omega = 0;
  int stack[kStackSize];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const int id = stack[--top];
    const Node& node = nodes_[id];
    const Expansion& e = expansions_[id];
    const Eigen::Vector3d r = e.center - p;
    const double r2 = r.squaredNorm();
    if (r2 > kBeta * kBeta * e.radius * e.radius) {
      // Dipole field K(r) = r / |r|^3 and its Jacobian J = I / |r|^3 - 3 r r^T / |r|^5, contracted with the
      // zeroth and first moments of the area-weighted normals.
      const double inv = 1 / std::sqrt(r2), inv3 = inv * inv * inv, inv5 = inv3 * inv * inv;
      omega += e.areaNormal.dot(r) * inv3;
      omega += inv3 * e.firstMoment.trace() - 3 * inv5 * r.dot(e.firstMoment * r);
      continue;
    }
    if (node.count > 0) {
      for (int i = node.first; i < node.first + node.count; ++i) {
        const Tri& t = tris_[i];
        const Eigen::Vector3d a = t.a - p;
        omega += solidAngle(a, a + t.ab, a + t.ac);
      }
      continue;
    }
    stack[top++] = node.first;
    stack[top++] = node.first + 1;
  }
  return omega / (4 * kPi);
}

bool TriangleBvh::inside(const Eigen::Vector3d& p) const { return windingNumber(p) > 0.5; }

void TriangleBvh::allHits(const Eigen::Vector3d& a, const Eigen::Vector3d& b, std::vector<int>& out) const {
  out.clear();
  if (nodes_.empty()) return;
  const Eigen::Vector3d d = b - a;
  const Eigen::Vector3d inv(1 / d.x(), 1 / d.y(), 1 / d.z());
  int stack[kStackSize];
  int top = 0;
  double enter;
  if (!slab(nodes_[0].lo, nodes_[0].hi, a, inv, 1, enter)) return;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (node.count > 0) {
      for (int i = node.first; i < node.first + node.count; ++i) {
        double t;
        if (segmentMeets(tris_[i], a, d, t)) out.push_back(order_[i]);
      }
      continue;
    }
    for (int child = node.first; child < node.first + 2; ++child)
      if (slab(nodes_[child].lo, nodes_[child].hi, a, inv, 1, enter)) stack[top++] = child;
  }
  std::sort(out.begin(), out.end());
}

}  // namespace bf
