// Sulcal depth: the distance from a point inside the convex hull of the brain
// to the hull's boundary (Van Essen 2005's "depth below the cerebral hull";
// FreeSurfer's sulc measures the same fold depth by inflation).  For a point
// inside a convex polytope that distance is exactly the smallest distance to
// the planes of its facets, so no mesh distance query is needed.  Crowns of
// gyri are near 0; fundi are the deepest lines of the folds, which the gyral
// watershed follows.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace bf {

// A facet plane of the hull: normal · x <= offset inside, |normal| = 1.
struct HullPlane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double offset = 0;
};

// Depth of each point below the hull (mm): min over planes of offset - normal · p; negative outside.
// Exact, and fast for millions of points and thousands of planes: points are bucketed in cubes of
// `bucketMm`, and each bucket evaluates only the planes that can be nearest to some point in it.
std::vector<double> depthBelowHull(const std::vector<Eigen::Vector3d>& points, const std::vector<HullPlane>& hull,
                                   double bucketMm = 4.0);

}  // namespace bf
