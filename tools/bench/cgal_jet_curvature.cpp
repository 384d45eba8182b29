// CGAL peer for tools/bench/curvature.py (built by the script with g++ against
// Debian's header-only libcgal-dev; not part of the product build):
//   cgal_jet_curvature MESH.obj RINGS DEGREE RUNS OUT.bin [MIN_POINTS]
// Per vertex: CGAL::Monge_via_jet_fitting (Cazals & Pouget 2005) of degree
// DEGREE (Monge degree 2) to the vertex and its RINGS-ring neighbours (grown
// ring by ring until DEGREE's minimum, 6 points for 2 and 15 for 4, or MIN_POINTS, is reached).
// The jet's normal has no fixed orientation: it is turned to agree with the
// area-weighted face normal, and the curvatures reported against the outward
// normal with BrainForest's sign (convex positive).  Prints the median seconds
// of RUNS (neighbourhoods included, adjacency built once outside); writes
// k1 k2 d1x d1y d1z per vertex (float64).
#include <CGAL/Monge_via_jet_fitting.h>
#include <CGAL/Simple_cartesian.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

typedef CGAL::Simple_cartesian<double> K;
typedef CGAL::Monge_via_jet_fitting<K> Fitting;
typedef K::Point_3 Point;
typedef K::Vector_3 Vector;

int main(int argc, char** argv) {
  if (argc != 6 && argc != 7) {
    std::fprintf(stderr, "usage: cgal_jet_curvature MESH.obj RINGS DEGREE RUNS OUT.bin [MIN_POINTS]\n");
    return 2;
  }
  const int rings = std::stoi(argv[2]), degree = std::stoi(argv[3]), runs = std::stoi(argv[4]);
  std::vector<Point> pts;
  std::vector<std::array<int, 3>> tris;
  std::ifstream in(argv[1]);
  for (std::string line; std::getline(in, line);) {
    std::istringstream ls(line);
    std::string tag;
    ls >> tag;
    if (tag == "v") {
      double x, y, z;
      ls >> x >> y >> z;
      pts.emplace_back(x, y, z);
    } else if (tag == "f") {
      int a, b, c;
      ls >> a >> b >> c;
      tris.push_back({a - 1, b - 1, c - 1});
    }
  }
  const int n = static_cast<int>(pts.size());
  std::vector<std::vector<int>> nb(n);
  std::vector<Vector> normal(n, Vector(0, 0, 0));
  for (const auto& t : tris) {
    const Vector c = CGAL::cross_product(pts[t[1]] - pts[t[0]], pts[t[2]] - pts[t[0]]);
    for (int k = 0; k < 3; ++k) {
      normal[t[k]] = normal[t[k]] + c;
      nb[t[k]].push_back(t[(k + 1) % 3]);
      nb[t[k]].push_back(t[(k + 2) % 3]);
    }
  }
  for (auto& l : nb) {
    std::sort(l.begin(), l.end());
    l.erase(std::unique(l.begin(), l.end()), l.end());
  }
  // MIN_POINTS (with the vertex) overrides the degree's own minimum: the bench
  // gives degree 2 the 15 points of ours' automatic fit for an equal comparison.
  const size_t minPoints = argc == 7 ? std::stoul(argv[6]) : degree == 2 ? 6 : degree == 3 ? 10 : 15;
  std::vector<double> out(5 * n, 0.0);
  std::vector<double> seconds;
  std::vector<int> stamp(n, -1), ring;
  std::vector<Point> local;
  for (int r = 0; r < runs; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int v = 0; v < n; ++v) {
      ring.assign(1, v);
      stamp[v] = r * n + v;
      size_t begin = 0;
      for (int k = 0; k < rings + 4; ++k) {
        if (k >= rings && ring.size() >= minPoints) break;
        const size_t end = ring.size();
        for (size_t i = begin; i < end; ++i)
          for (int w : nb[ring[i]])
            if (stamp[w] != r * n + v) {
              stamp[w] = r * n + v;
              ring.push_back(w);
            }
        if (ring.size() == end) break;
        begin = end;
      }
      if (ring.size() < minPoints) continue;
      local.clear();
      for (int w : ring) local.push_back(pts[w]);
      Fitting fit;
      Fitting::Monge_form m = fit(local.begin(), local.end(), degree, 2);
      // CGAL's principal curvatures are measured against its normal n with k > 0 where the
      // surface bends towards n; ours against the outward normal with k > 0 bending away.
      double k1 = m.principal_curvatures(0), k2 = m.principal_curvatures(1);
      Vector d1 = m.maximal_principal_direction();
      const bool alongOutward = m.normal_direction() * normal[v] > 0;
      double a = alongOutward ? -k1 : k1, b = alongOutward ? -k2 : k2;
      Vector da = d1, db = m.minimal_principal_direction();
      if (a < b) std::swap(a, b), std::swap(da, db);
      out[5 * v] = a, out[5 * v + 1] = b;
      out[5 * v + 2] = da.x(), out[5 * v + 3] = da.y(), out[5 * v + 4] = da.z();
    }
    seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(seconds.begin(), seconds.end());
  std::ofstream(argv[5], std::ios::binary).write(reinterpret_cast<const char*>(out.data()), out.size() * sizeof(double));
  std::printf("{\"median_s\": %.6f, \"vertices\": %d}\n", seconds[seconds.size() / 2], n);
  return 0;
}
