// Lines of symmetry and ribs as mesh edge chains, and the faces they cut
// (see gyral_faces.h).  Shortest edge paths (Dijkstra) between the vertices
// nearest to the line's points follow the line to within an edge; the ends
// are continued to the border by the path that best keeps the line's
// direction (path length minus half its advance along the end tangent).
#include "macro/gyral_faces.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <unordered_map>
#include <unordered_set>

#include "core/edge_key.h"
#include "surfaces/mesh_adjacency.h"

namespace bf {
namespace {

constexpr double kSampleSpacingMm = 1.0;

class EdgePaths {
 public:
  EdgePaths(const TriangleMesh& mesh, const MeshAdjacency& adj)
      : adj_(adj), dist_(mesh.vertices.size()), prev_(mesh.vertices.size()),
        stamp_(mesh.vertices.size(), 0) {}

  // Shortest path from `from` over vertices with allowed(v) until stop(v) holds for a popped vertex
  // (scored by score(v, d) among those reached before the best score can no longer improve).
  template <class Allowed, class Cost, class Stop>
  std::vector<int> search(int from, Allowed allowed, Cost cost, Stop stop, double slack) {
    ++current_;
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> heap;
    set(from, 0, -1);
    heap.push({0, from});
    int best = -1;
    double bestScore = std::numeric_limits<double>::infinity(), firstHit = -1;
    while (!heap.empty()) {
      auto [d, v] = heap.top();
      heap.pop();
      if (d > dist_[v]) continue;
      if (firstHit >= 0 && d > firstHit + slack) break;
      double score;
      if (v != from && stop(v, d, score)) {
        if (firstHit < 0) firstHit = d;
        if (score < bestScore) bestScore = score, best = v;
        continue;  // targets are not passed through
      }
      for (const int* w = adj_.neighboursBegin(v); w != adj_.neighboursEnd(v); ++w) {
        if (!allowed(*w)) continue;
        const double nd = d + cost(v, *w);
        if (stamp_[*w] != current_ || nd < dist_[*w]) {
          set(*w, nd, v);
          heap.push({nd, *w});
        }
      }
    }
    std::vector<int> path;
    for (int v = best; v >= 0; v = prev_[v]) path.push_back(v);
    std::reverse(path.begin(), path.end());
    return path;
  }

 private:
  void set(int v, double d, int p) {
    stamp_[v] = current_;
    dist_[v] = d;
    prev_[v] = p;
  }
  const MeshAdjacency& adj_;
  std::vector<double> dist_;
  std::vector<int> prev_;
  std::vector<unsigned> stamp_;
  unsigned current_ = 0;
};

Polyline3 resample(const Polyline3& line, double spacing) {
  Polyline3 out;
  if (line.empty()) return out;
  out.push_back(line.front());
  double carried = 0;
  for (size_t i = 1; i < line.size(); ++i) {
    const Eigen::Vector3d a = line[i - 1], b = line[i];
    const double len = (b - a).norm();
    double s = spacing - carried;
    while (s < len) {
      out.push_back(a + (b - a) * (s / len));
      s += spacing;
    }
    carried = len - (s - spacing);
  }
  if ((out.back() - line.back()).norm() > 1e-9) out.push_back(line.back());
  return out;
}

// Removes the loops of a vertex walk (a vertex met again cuts what lies between).
std::vector<int> simplePath(const std::vector<int>& walk) {
  std::vector<int> out;
  std::unordered_map<int, size_t> at;
  for (int v : walk) {
    auto it = at.find(v);
    if (it != at.end()) {
      for (size_t k = it->second + 1; k < out.size(); ++k) at.erase(out[k]);
      out.resize(it->second + 1);
      continue;
    }
    at[v] = out.size();
    out.push_back(v);
  }
  return out;
}

bool isDisk(const TriangleMesh& mesh, const std::vector<int>& tris) {
  std::unordered_map<std::uint64_t, int> edgeUse;
  std::unordered_set<int> verts;
  for (int t : tris)
    for (int k = 0; k < 3; ++k) {
      verts.insert(mesh.triangles[t][k]);
      ++edgeUse[edgeKey(mesh.triangles[t][k], mesh.triangles[t][(k + 1) % 3])];
    }
  std::unordered_map<int, int> borderDegree;
  for (const auto& [key, use] : edgeUse)
    if (use == 1) ++borderDegree[edgeKeyFirst(key)], ++borderDegree[edgeKeySecond(key)];
  for (const auto& [v, degree] : borderDegree)
    if (degree != 2) return false;
  const long euler = static_cast<long>(verts.size()) - static_cast<long>(edgeUse.size()) + static_cast<long>(tris.size());
  return euler == 1 && !borderDegree.empty();
}

}  // namespace

namespace {

// Flood fill of triangles over edges that are not barriers, between triangles of one label.
class FaceFlood {
 public:
  explicit FaceFlood(const TriangleMesh& mesh) : mesh_(mesh) {
    other_.reserve(mesh.triangles.size() * 3);
    for (int t = 0; t < static_cast<int>(mesh.triangles.size()); ++t)
      for (int k = 0; k < 3; ++k) other_[directedEdgeKey(mesh.triangles[t][k], mesh.triangles[t][(k + 1) % 3])] = t;
  }
  // Faces among `seeds` (all triangles when null); faceOf must be sized #T and -1 where unassigned.
  int run(const std::vector<int>& labels, const std::vector<std::vector<int>>& chains, const std::vector<int>* seeds,
          std::vector<int>& faceOf) const {
    std::unordered_set<std::uint64_t> barrier;
    for (const auto& chain : chains)
      for (size_t i = 0; i + 1 < chain.size(); ++i) barrier.insert(edgeKey(chain[i], chain[i + 1]));
    int faces = 0;
    std::vector<int> stack;
    const int n = seeds ? static_cast<int>(seeds->size()) : static_cast<int>(mesh_.triangles.size());
    for (int i = 0; i < n; ++i) {
      const int seed = seeds ? (*seeds)[i] : i;
      if (labels[seed] < 0 || faceOf[seed] >= 0) continue;
      faceOf[seed] = faces;
      stack = {seed};
      while (!stack.empty()) {
        const int t = stack.back();
        stack.pop_back();
        for (int k = 0; k < 3; ++k) {
          const int a = mesh_.triangles[t][k], b = mesh_.triangles[t][(k + 1) % 3];
          if (barrier.count(edgeKey(a, b))) continue;
          auto it = other_.find(directedEdgeKey(b, a));
          if (it == other_.end()) continue;
          const int u = it->second;
          if (faceOf[u] >= 0 || labels[u] != labels[t]) continue;
          faceOf[u] = faces;
          stack.push_back(u);
        }
      }
      ++faces;
    }
    return faces;
  }

 private:
  const TriangleMesh& mesh_;
  std::unordered_map<std::uint64_t, int> other_;
};

}  // namespace

int labelFaces(const TriangleMesh& mesh, const std::vector<int>& labels, const std::vector<std::vector<int>>& chains,
               std::vector<int>& faceOfTriangle) {
  faceOfTriangle.assign(mesh.triangles.size(), -1);
  return FaceFlood(mesh).run(labels, chains, nullptr, faceOfTriangle);
}

GyralFaces cutGyraIntoFaces(const LayoutMesh& layout, const GyralAnatomy& anatomy) {
  const TriangleMesh& mesh = layout.mesh();
  const auto& labels = layout.labels();
  const MeshAdjacency adj = buildMeshAdjacency(mesh);
  const int nv = static_cast<int>(mesh.vertices.size());
  // Per vertex: its gyrus if all its triangles are in one (interior), -1 on a border.
  std::vector<int> interiorGyrus(nv, -2);
  for (int v = 0; v < nv; ++v)
    for (int i = adj.triangleOffsets[v]; i < adj.triangleOffsets[v + 1]; ++i) {
      const int g = labels[adj.vertexTriangles[i]];
      interiorGyrus[v] = interiorGyrus[v] == -2 || interiorGyrus[v] == g ? g : -1;
    }
  std::vector<char> touchesGyrus;  // per vertex, for the gyrus being cut
  std::vector<std::vector<int>> gyrusTriangles(anatomy.gyri.size() + 1), gyrusInterior(anatomy.gyri.size() + 1);
  for (int t = 0; t < static_cast<int>(mesh.triangles.size()); ++t)
    if (labels[t] > 0 && labels[t] <= static_cast<int>(anatomy.gyri.size())) gyrusTriangles[labels[t]].push_back(t);
  for (int v = 0; v < nv; ++v)
    if (interiorGyrus[v] > 0 && interiorGyrus[v] <= static_cast<int>(anatomy.gyri.size()))
      gyrusInterior[interiorGyrus[v]].push_back(v);

  GyralFaces out;
  EdgePaths paths(mesh, adj);
  const FaceFlood flood(mesh);
  std::vector<int> faceOf(mesh.triangles.size(), -1);
  std::vector<char> onLine(nv, 0);

  for (const Gyrus& gyrus : anatomy.gyri) {
    const int g = gyrus.id;
    if (g <= 0 || g > static_cast<int>(anatomy.gyri.size()) || gyrusInterior[g].empty()) continue;
    const auto& interior = gyrusInterior[g];
    std::vector<const Polyline3*> lines;
    if (gyrus.symmetryWhite.size() >= 2) lines.push_back(&gyrus.symmetryWhite);
    for (const GyralRib& rib : gyrus.ribs)
      if (rib.white.size() >= 2) lines.push_back(&rib.white);
    std::vector<std::vector<int>> kept;
    size_t facesBefore = 1;
    for (const Polyline3* line : lines) {
      const Polyline3 samples = resample(*line, kSampleSpacingMm);
      std::vector<int> anchors;
      for (const Eigen::Vector3d& p : samples) {
        int best = -1;
        double bestD = std::numeric_limits<double>::infinity();
        for (int v : interior) {
          const double d = (mesh.vertices[v] - p).squaredNorm();
          if (d < bestD) bestD = d, best = v;
        }
        if (anchors.empty() || anchors.back() != best) anchors.push_back(best);
      }
      auto allowed = [&](int w) { return interiorGyrus[w] == g; };
      auto cost = [&](int a, int b) {
        const double len = (mesh.vertices[a] - mesh.vertices[b]).norm();
        return onLine[a] && onLine[b] ? 4 * len : len;  // cross other lines, do not run along them
      };
      std::vector<int> walk = {anchors.front()};
      bool ok = true;
      for (size_t i = 1; i < anchors.size() && ok; ++i) {
        const int target = anchors[i];
        auto stop = [&](int v, double d, double& score) {
          score = d;
          return v == target;
        };
        std::vector<int> piece = paths.search(walk.back(), allowed, cost, stop, 0.0);
        if (piece.empty()) ok = false;
        else walk.insert(walk.end(), piece.begin() + 1, piece.end());
      }
      std::vector<int> chain = ok ? simplePath(walk) : std::vector<int>{};
      if (chain.size() >= 2) {
        // Continue both ends to the border, along the line's end direction.
        for (int end = 0; end < 2 && ok; ++end) {
          if (end == 1) std::reverse(chain.begin(), chain.end());
          const int e = chain.front();
          const Eigen::Vector3d tip = mesh.vertices[e];
          Eigen::Vector3d dir = tip - mesh.vertices[chain[std::min<size_t>(chain.size() - 1, 4)]];
          if (dir.norm() > 0) dir.normalize();
          std::unordered_set<int> blocked(chain.begin() + 1, chain.end());
          auto stop = [&](int v, double d, double& score) {
            if (interiorGyrus[v] != -1) return false;
            // a border vertex of this gyrus (it has a triangle of g)
            bool ofG = false;
            for (int i = adj.triangleOffsets[v]; i < adj.triangleOffsets[v + 1] && !ofG; ++i)
              ofG = labels[adj.vertexTriangles[i]] == g;
            if (!ofG) return false;
            score = d - 0.5 * (mesh.vertices[v] - tip).dot(dir);
            return true;
          };
          auto allowedInterior = [&](int w) {
            if (blocked.count(w)) return false;
            if (interiorGyrus[w] == g) return true;
            if (interiorGyrus[w] != -1) return false;
            for (int i = adj.triangleOffsets[w]; i < adj.triangleOffsets[w + 1]; ++i)
              if (labels[adj.vertexTriangles[i]] == g) return true;
            return false;
          };
          std::vector<int> ext = paths.search(e, allowedInterior, cost, stop, 10.0);
          if (ext.size() < 2) ok = false;
          else {
            std::reverse(ext.begin(), ext.end());  // border ... e
            ext.pop_back();
            chain.insert(chain.begin(), ext.begin(), ext.end());
          }
        }
      } else ok = false;
      // Interior vertices only, except the two ends on the border.
      if (ok)
        for (size_t i = 1; i + 1 < chain.size() && ok; ++i) ok = interiorGyrus[chain[i]] == g;
      if (ok) {
        kept.push_back(chain);
        // Check only this gyrus's faces (the flood fill is over its triangles).
        for (int t : gyrusTriangles[g]) faceOf[t] = -1;
        flood.run(labels, kept, &gyrusTriangles[g], faceOf);
        std::unordered_map<int, std::vector<int>> byFace;
        for (int t : gyrusTriangles[g]) byFace[faceOf[t]].push_back(t);
        for (const auto& [f, tris] : byFace) ok = ok && isDisk(mesh, tris);
        if (byFace.size() <= facesBefore) ok = false;  // the line must separate
        if (!ok) kept.pop_back();
        else facesBefore = byFace.size();
      }
      if (ok) {
        for (int v : chain) onLine[v] = 1;
        ++out.linesKept;
      } else {
        ++out.linesDropped;
        out.droppedGyri.push_back(g);
      }
    }
    for (auto& c : kept) out.lineChains.push_back(std::move(c));
  }
  std::vector<int> faceLabels(mesh.triangles.size());
  for (size_t t = 0; t < labels.size(); ++t) faceLabels[t] = labels[t] > 0 ? labels[t] : -1;
  out.faceOfTriangle.assign(mesh.triangles.size(), -1);
  const int faces = flood.run(faceLabels, out.lineChains, nullptr, out.faceOfTriangle);
  out.gyrusOfFace.assign(faces, 0);
  for (size_t t = 0; t < labels.size(); ++t)
    if (out.faceOfTriangle[t] >= 0) out.gyrusOfFace[out.faceOfTriangle[t]] = labels[t];
  return out;
}

}  // namespace bf
