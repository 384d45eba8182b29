// Convex hull facet planes through CGAL; see convex_hull.h.
#include "anatomy/convex_hull.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_3.h>

#include <exception>

#include <Eigen/Geometry>

namespace bf {

Result<std::vector<HullPlane>> convexHullPlanes(const std::vector<Eigen::Vector3d>& points) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Point = K::Point_3;
  using Mesh = CGAL::Surface_mesh<Point>;
  if (points.size() < 4) return Result<std::vector<HullPlane>>::fail("convex hull: fewer than 4 points");
  std::vector<Point> cgalPoints;
  cgalPoints.reserve(points.size());
  for (const auto& p : points) cgalPoints.emplace_back(p.x(), p.y(), p.z());
  Mesh hull;
  try {
    CGAL::convex_hull_3(cgalPoints.begin(), cgalPoints.end(), hull);
  } catch (const std::exception& e) {
    return Result<std::vector<HullPlane>>::fail(std::string("convex hull: ") + e.what());
  }
  std::vector<HullPlane> planes;
  for (auto f : hull.faces()) {
    Eigen::Vector3d v[3];
    int i = 0;
    for (auto h : CGAL::halfedges_around_face(hull.halfedge(f), hull)) {
      if (i == 3) break;
      const Point& p = hull.point(hull.target(h));
      v[i++] = Eigen::Vector3d(p.x(), p.y(), p.z());
    }
    if (i < 3) continue;
    Eigen::Vector3d n = (v[1] - v[0]).cross(v[2] - v[0]);
    const double len = n.norm();
    if (!(len > 0)) continue;  // a sliver of collinear hull vertices carries no plane
    n /= len;
    planes.push_back({n, n.dot(v[0])});
  }
  if (planes.size() < 4) return Result<std::vector<HullPlane>>::fail("convex hull: the points are coplanar");
  return planes;
}

}  // namespace bf
