// The convex hull of a point set as facet planes (CGAL's convex_hull_3,
// quickhull on exact predicates), for the sulcal depth of the anatomy stage
// (anatomy/sulcal_depth.h).  No CGAL type crosses this header.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "anatomy/sulcal_depth.h"
#include "core/result.h"

namespace bf {

// Fails when the points are fewer than 4 or all coplanar (no solid hull).
Result<std::vector<HullPlane>> convexHullPlanes(const std::vector<Eigen::Vector3d>& points);

}  // namespace bf
