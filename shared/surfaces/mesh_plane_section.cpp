// Mesh-plane section by edge crossings chained through triangles, with
// symbolic perturbation of on-plane vertices; see mesh_plane_section.h.
#include "surfaces/mesh_plane_section.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>

namespace bf {

namespace {

std::uint64_t edgeKey(int a, int b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b);
}

}  // namespace

double polylineLength(const SectionPolyline& polyline) {
  const auto& p = polyline.points;
  double length = 0;
  for (size_t i = 1; i < p.size(); ++i) length += (p[i] - p[i - 1]).norm();
  if (polyline.closed && p.size() > 1) length += (p.front() - p.back()).norm();
  return length;
}

Result<MeshPlaneSection> slice(const TriangleMesh& mesh, const Eigen::Vector3d& planePoint,
                               const Eigen::Vector3d& planeNormal) {
  using R = Result<MeshPlaneSection>;
  if (Status s = validateTriangleMesh(mesh); !s) return R::failFrom(s);
  if (!planePoint.allFinite()) return R::fail("slice: the plane point must be finite");
  if (!planeNormal.allFinite() || planeNormal.squaredNorm() == 0.0)
    return R::fail("slice: the plane normal must be finite and non-zero");

  // Signed distances; d == 0 counts as positive (symbolic perturbation).
  const size_t nv = mesh.vertices.size();
  std::vector<double> d(nv);
  std::vector<char> positive(nv);
  for (size_t v = 0; v < nv; ++v) {
    d[v] = planeNormal.dot(mesh.vertices[v] - planePoint);
    positive[v] = d[v] >= 0.0;
  }

  // Crossing edges become nodes (one point each); triangles become segments from node to node.
  std::unordered_map<std::uint64_t, int> nodeOf;
  std::vector<Eigen::Vector3d> nodePoint;
  auto node = [&](int a, int b) {
    const auto [it, inserted] = nodeOf.emplace(edgeKey(a, b), static_cast<int>(nodePoint.size()));
    if (inserted) {
      if (a > b) std::swap(a, b);
      // Signs differ, so d[a] != d[b]; an on-plane end is its own crossing point, exactly.
      const Eigen::Vector3d &pa = mesh.vertices[a], &pb = mesh.vertices[b];
      nodePoint.push_back(d[a] == 0.0 ? pa : d[b] == 0.0 ? pb : Eigen::Vector3d(pa + d[a] / (d[a] - d[b]) * (pb - pa)));
    }
    return it->second;
  };
  struct Segment {
    int from, to;
  };
  std::vector<Segment> segments;
  for (const auto& t : mesh.triangles) {
    int from = -1, to = -1;
    for (int e = 0; e < 3; ++e) {
      const int a = t[e], b = t[(e + 1) % 3];
      if (positive[a] == positive[b]) continue;
      if (positive[a]) from = node(a, b);
      else to = node(a, b);
    }
    if (from >= 0 && to >= 0) segments.push_back({from, to});
  }

  // Node -> incident segments.
  const int nn = static_cast<int>(nodePoint.size());
  std::vector<int> start(nn + 1, 0), incident(2 * segments.size());
  for (const auto& s : segments) ++start[s.from + 1], ++start[s.to + 1];
  for (int i = 0; i < nn; ++i) start[i + 1] += start[i];
  {
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (size_t i = 0; i < segments.size(); ++i) {
      incident[fill[segments[i].from]++] = static_cast<int>(i);
      incident[fill[segments[i].to]++] = static_cast<int>(i);
    }
  }
  std::vector<char> used(segments.size(), 0);
  auto unusedAt = [&](int n) {
    for (int k = start[n]; k < start[n + 1]; ++k)
      if (!used[incident[k]]) return incident[k];
    return -1;
  };

  MeshPlaneSection section;
  // Walks from node n along unused segments; returns the node sequence.
  auto walk = [&](int n, bool& backwards) {
    std::vector<int> nodes{n};
    bool first = true;
    for (int s = unusedAt(n); s >= 0; s = unusedAt(n)) {
      used[s] = 1;
      const bool forward = segments[s].from == n;
      if (first) backwards = !forward, first = false;
      n = forward ? segments[s].to : segments[s].from;
      nodes.push_back(n);
    }
    return nodes;
  };
  auto emit = [&](std::vector<int> nodes, bool backwards) {
    SectionPolyline p;
    p.closed = nodes.size() > 2 && nodes.front() == nodes.back();
    if (p.closed) nodes.pop_back();
    if (backwards) std::reverse(nodes.begin(), nodes.end());
    for (int n : nodes)
      if (p.points.empty() || p.points.back() != nodePoint[n]) p.points.push_back(nodePoint[n]);
    if (p.closed && p.points.size() > 1 && p.points.back() == p.points.front()) p.points.pop_back();
    if (p.closed && p.points.size() < 3) return;  // collapsed to a point: touches the plane only
    section.polylines.push_back(std::move(p));
  };
  // Open polylines first: from nodes with an odd number of segments (boundary edges).
  for (int n = 0; n < nn; ++n)
    if ((start[n + 1] - start[n]) % 2 == 1 && unusedAt(n) >= 0) {
      bool backwards = false;
      emit(walk(n, backwards), backwards);
    }
  // Then the closed loops.
  for (int n = 0; n < nn; ++n)
    while (unusedAt(n) >= 0) {
      bool backwards = false;
      emit(walk(n, backwards), backwards);
    }
  return section;
}

}  // namespace bf
