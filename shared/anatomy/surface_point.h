// A point on the surface given by the mesh edge it lies on, so that any
// per-vertex field (positions of the white surface, the columns' ends on the
// pial, a metric) can be read at it by linear interpolation.  The anatomy
// stage traces its lines (lines of symmetry, ribs) on the white surface in
// this form and maps them to the pial surface through the columns.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "anatomy/gyral_anatomy.h"

namespace bf {

// a + t (b - a) on the edge (a, b), t in [0, 1]; b = -1 for vertex a itself.
struct SurfacePoint {
  int a = -1, b = -1;
  double t = 0;
};

// The field interpolated at `p`; `perVertex` is indexed like the mesh's vertices.
Eigen::Vector3d positionOf(const SurfacePoint& p, const std::vector<Eigen::Vector3d>& perVertex);
double valueOf(const SurfacePoint& p, const std::vector<double>& perVertex);
Polyline3 positionsOf(const std::vector<SurfacePoint>& line, const std::vector<Eigen::Vector3d>& perVertex);

// Length of a polyline, mm.
double polylineLength(const Polyline3& line);

}  // namespace bf
