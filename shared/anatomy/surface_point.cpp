// Interpolation of per-vertex fields at points on mesh edges (surface_point.h).
#include "anatomy/surface_point.h"

namespace bf {

Eigen::Vector3d positionOf(const SurfacePoint& p, const std::vector<Eigen::Vector3d>& perVertex) {
  if (p.b < 0) return perVertex[p.a];
  return perVertex[p.a] + p.t * (perVertex[p.b] - perVertex[p.a]);
}

double valueOf(const SurfacePoint& p, const std::vector<double>& perVertex) {
  if (p.b < 0) return perVertex[p.a];
  return perVertex[p.a] + p.t * (perVertex[p.b] - perVertex[p.a]);
}

Polyline3 positionsOf(const std::vector<SurfacePoint>& line, const std::vector<Eigen::Vector3d>& perVertex) {
  Polyline3 out;
  out.reserve(line.size());
  for (const SurfacePoint& p : line) out.push_back(positionOf(p, perVertex));
  return out;
}

double polylineLength(const Polyline3& line) {
  double length = 0;
  for (size_t i = 1; i < line.size(); ++i) length += (line[i] - line[i - 1]).norm();
  return length;
}

}  // namespace bf
