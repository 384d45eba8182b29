// Marching squares with consistent saddle and tie rules (see marching_squares.h).
#include "contours/marching_squares.h"

#include <algorithm>

namespace bf {

std::vector<Contour> marchingSquares(const SampleGrid& grid, double iso) {
  std::vector<Contour> contours;
  const int nx = grid.nx, ny = grid.ny;
  if (nx < 2 || ny < 2) return contours;
  // Keep crossings off the samples themselves: the symbolic perturbation puts
  // an iso-valued sample infinitesimally inside, and clamping by this
  // fraction of a cell keeps crossings around one sample distinct in floating point.
  constexpr double kEdgeMargin = 1e-4;

  auto inside = [&](int i, int j) {
    if (i == 0 || j == 0 || i == nx - 1 || j == ny - 1) return false;
    return static_cast<double>(grid.at(i, j)) >= iso;
  };
  // Edge ids: horizontal edge (i,j)-(i+1,j) -> j*(nx-1)+i; vertical edge (i,j)-(i,j+1) -> hCount + j*nx+i.
  const size_t hCount = static_cast<size_t>(nx - 1) * ny;
  const size_t vCount = static_cast<size_t>(nx) * (ny - 1);
  auto hEdge = [&](int i, int j) { return static_cast<size_t>(j) * (nx - 1) + i; };
  auto vEdge = [&](int i, int j) { return hCount + static_cast<size_t>(j) * nx + i; };
  std::vector<int> next(hCount + vCount, -1);

  // Cell corners in counter-clockwise order c0=(i,j), c1=(i+1,j), c2=(i+1,j+1),
  // c3=(i,j+1); edge k joins corner k to corner k+1.  With the inside on the
  // left, a segment leaves through an edge whose counter-clockwise walk goes
  // inside->outside and ends on one whose walk goes outside->inside.
  for (int j = 0; j + 1 < ny; ++j) {
    for (int i = 0; i + 1 < nx; ++i) {
      const bool in[4] = {inside(i, j), inside(i + 1, j), inside(i + 1, j + 1), inside(i, j + 1)};
      const int count = in[0] + in[1] + in[2] + in[3];
      if (count == 0 || count == 4) continue;
      const size_t edge[4] = {hEdge(i, j), vEdge(i + 1, j), hEdge(i, j + 1), vEdge(i, j)};
      auto link = [&](int from, int to) { next[edge[from]] = static_cast<int>(edge[to]); };
      if (count == 2 && in[0] == in[2]) {
        const double centre =
            0.25 * (static_cast<double>(grid.at(i, j)) + grid.at(i + 1, j) + grid.at(i + 1, j + 1) + grid.at(i, j + 1));
        const bool centreInside = centre >= iso;
        // Inside->outside edges are those k with in[k] && !in[k+1].
        for (int k = 0; k < 4; ++k) {
          if (!(in[k] && !in[(k + 1) % 4])) continue;
          link(k, centreInside ? (k + 1) % 4 : (k + 3) % 4);
        }
        continue;
      }
      int from = -1, to = -1;
      for (int k = 0; k < 4; ++k) {
        if (in[k] && !in[(k + 1) % 4]) from = k;
        if (!in[k] && in[(k + 1) % 4]) to = k;
      }
      link(from, to);
    }
  }

  auto crossing = [&](size_t e) {
    int i0, j0, i1, j1;
    if (e < hCount) {
      j0 = static_cast<int>(e / (nx - 1));
      i0 = static_cast<int>(e % (nx - 1));
      i1 = i0 + 1, j1 = j0;
    } else {
      size_t v = e - hCount;
      j0 = static_cast<int>(v / nx);
      i0 = static_cast<int>(v % nx);
      i1 = i0, j1 = j0 + 1;
    }
    // Interpolate from the inside end so the clamp is symmetric for both cells.
    if (!inside(i0, j0)) std::swap(i0, i1), std::swap(j0, j1);
    const double a = inside(i0, j0) ? grid.at(i0, j0) : iso;
    const double b = grid.at(i1, j1);
    double t = (a - b) != 0.0 ? (a - iso) / (a - b) : 0.5;
    t = std::clamp(t, kEdgeMargin, 1.0 - kEdgeMargin);
    return Eigen::Vector2d(grid.u0 + grid.step * (i0 + t * (i1 - i0)), grid.v0 + grid.step * (j0 + t * (j1 - j0)));
  };

  std::vector<char> visited(next.size(), 0);
  for (size_t e = 0; e < next.size(); ++e) {
    if (next[e] < 0 || visited[e]) continue;
    Contour c;
    size_t cur = e;
    while (!visited[cur]) {
      visited[cur] = 1;
      c.push_back(crossing(cur));
      cur = static_cast<size_t>(next[cur]);
    }
    contours.push_back(std::move(c));
  }
  return contours;
}

}  // namespace bf
