// A disk of the layout mesh mapped one-to-one onto a regular convex polygon
// (Floater 2003, mean value coordinates; Tutte's theorem with positive
// weights and a convex border), its n corners at the polygon's vertices and
// each side at arc length.  The layout draws its cuts as straight segments
// in this map (thesis V-C: templates of a gyrus divided in parameter space).
#pragma once

#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "core/result.h"
#include "surfaces/triangle_mesh.h"

namespace bf {

// `triangles`: the disk's triangles in `mesh`; `border`: its border loop in the triangles' orientation;
// `cornerAt`: positions in `border` of the n >= 2 corners (increasing).  Corner k goes to
// (cos 2 pi k / n, sin 2 pi k / n) (n = 2: the two ends of a diameter, the sides bulging to half
// circles).  Fills uv for every vertex of the disk.
Status parameterizeOnPolygon(const TriangleMesh& mesh, const std::vector<int>& triangles, const std::vector<int>& border,
                             const std::vector<int>& cornerAt, std::unordered_map<int, Eigen::Vector2d>& uv);

}  // namespace bf
